// Warnings about programs that are valid but probably not what was meant.
//
// These are the reward-design rules the paper's prompts ask the LLM to follow,
// checked mechanically so the repair loop can point at them: a transform whose
// scale is a bare literal instead of a named temperature (RV3001), an input
// that is never read (RV3002), a component that cannot vary (RV3003), a
// component an explicit `total` ignores (RV3004), and a `let` nobody reads
// (RV3005). Runs only on programs that checked without errors.
#pragma once

#include "compiler/checked/checked.h"
#include "compiler/diagnostics/diagnostic.h"

namespace rv {

void lint_program(const checked::Program& program, Diagnostics& diags);

}  // namespace rv
