// Typed mutations of one component of a reward program (the offline
// operator's mutation step; see offline_operator.h for the list). Each
// edits the syntax tree in place and describes what it did; none checks the
// result (the offline operator does, and draws again on failure).
#pragma once

#include <optional>
#include <string>

#include "compiler/schema/schema.h"
#include "compiler/syntax/ast.h"
#include "evolution/algorithm/sampling.h"

namespace rv::evo {

struct MutationDone {
  std::string kind;  // "perturb-constant", "swap-transform", "add-term", "drop-term", "rescale"
  std::string note;  // e.g. "speed_reward: speed_temp 0.5 -> 0.71"
};

// Applies one randomly chosen mutation to `p`; nullopt when the chosen kind
// does not apply to the chosen component (the caller draws again).
std::optional<MutationDone> mutate_program(syntax::Program& p, const Schema& schema, Rng& rng,
                                           double constant_sigma);

// The component names of `p` (top level and inside `if` blocks), in order.
std::vector<std::string> component_names(const syntax::Program& p);

}  // namespace rv::evo
