// Component-level crossover of two reward programs (the offline operator's
// crossover step): the child is the first parent with some components
// replaced by, or added from, the second, each brought over with the lets
// it reads (renamed when the first parent defines the same name otherwise)
// and the inputs it needs; components only the first parent has may be
// dropped (reads of them become 0.0). The result is not checked here.
#pragma once

#include <optional>
#include <string>

#include "compiler/syntax/ast.h"
#include "evolution/algorithm/sampling.h"

namespace rv::evo {

struct CrossoverDone {
  std::string note;  // e.g. "from parent 2: speed_reward (replaced), smoothness (added)"
};

std::optional<CrossoverDone> crossover_programs(syntax::Program& a, const syntax::Program& b, Rng& rng);

}  // namespace rv::evo
