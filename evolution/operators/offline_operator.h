// The embedded default operator: typed genetic programming on the syntax
// tree, no network and no key. Seeded by the request, so a run with it is
// deterministic.
//
// - Initialisation: slot 0 is the environment's expert reward as shipped;
//   a `random_init_fraction` of the other slots are fresh programs from the
//   random program generator (compiler/generate/), kept small; the rest are
//   the expert reward after one to three mutations.
// - Mutation changes one component (or the constants it reads), one of:
//   perturb-constant (a literal or a temperature `let` times a log-normal
//   factor), swap-transform (exp / sigmoid / tanh / softplus for another),
//   add-term (a weighted term over an input, with its own temperature),
//   drop-term (one operand of a sum, or a whole component), rescale (the
//   component times a factor).
// - Crossover takes the first parent and replaces or adds components from
//   the second (with the lets they read, renamed on a clash, and the inputs
//   they need), and may drop components the second lacks.
// Every child is printed, checked by the front end and rejected (then drawn
// again) if it fails or equals its parent; the operator gives up only after
// many draws, and then says so.
#pragma once

#include "compiler/schema/schema.h"
#include "envs/registry.h"
#include "evolution/operators/operator.h"
#include "evolution/run/config.h"

namespace rv::evo {

class OfflineOperator : public Operator {
 public:
  // `task`: a built-in task's name or a task folder's path.
  OfflineOperator(const std::string& task, OfflineSection options);
  std::string name() const override { return "offline"; }
  Proposal propose(const OperatorRequest& request) override;

 private:
  Proposal initialise(const OperatorRequest& request);
  Proposal mutate(const OperatorRequest& request);
  Proposal crossover(const OperatorRequest& request);

  std::shared_ptr<const envs::Task> task_;
  const Schema* schema_;
  OfflineSection options_;
};

}  // namespace rv::evo
