// The LLM as mutation and crossover operator (and zero-shot initialiser).
//
// One conversation per proposal: the system prompt, the operation's prompt
// (init, mutation or crossover, in the variant for the feedback mode), the
// reply. The reply's program is extracted and checked; when it fails, the
// problem (the front end's JSON diagnostics, or a missing code block) goes
// back as a repair request, up to `repair_rounds` times. A program that
// still fails is returned as a failed proposal with its diagnostics (the
// loop records it and never trains it). Every HTTP attempt is stored in the
// run database as it happens; the run's call and token caps are checked
// before each request.
#pragma once

#include "evolution/llm/chat_client.h"
#include "evolution/operators/operator.h"
#include "evolution/run/config.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

class LlmOperator : public Operator {
 public:
  LlmOperator(const RunConfig& config, RunDb& db, std::string api_key);
  std::string name() const override { return "llm"; }
  Proposal propose(const OperatorRequest& request) override;

 private:
  bool over_budget(std::string& why) const;

  const RunConfig& c_;
  RunDb& db_;
  std::string key_;
};

}  // namespace rv::evo
