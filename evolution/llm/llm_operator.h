// The LLM as mutation and crossover operator, zero-shot initialiser, and
// (for the `eureka` strategy) Eureka's reflection step.
//
// One conversation per proposal: the system prompt and the operation's
// prompt (prompt_library.h), then the reply. The reply's program is
// extracted and judged (reply_program.h); when it is rejected the problem
// goes back as a repair request, up to `repair_rounds` times:
//   - it does not check: the front end's JSON diagnostics;
//   - there is none, or only a copy of a program the prompt showed;
//   - the reply was cut off at the token limit: said so, and the next
//     request gets twice the room (up to `max_tokens_cap`);
//   - the run has it already (ProgramIndex): which individual has it, so
//     that no training is spent on it twice.
// A program that is still rejected is returned as a failed proposal with
// the last problem (the loop records it and never trains it).
//
// Every HTTP attempt is stored in the run database as it happens and
// checked against the run's caps first (llm_ledger.h). An endpoint that
// fails for good (chat_client.h) ends the proposal with `endpoint_failed`,
// so the loop stops the run with the endpoint's own message. Proposals may
// run `llm.concurrency` at a time.
#pragma once

#include "evolution/llm/chat_client.h"
#include "evolution/llm/llm_ledger.h"
#include "evolution/operators/operator.h"
#include "evolution/run/config.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

class LlmOperator : public Operator {
 public:
  LlmOperator(const RunConfig& config, RunDb& db, std::string api_key);
  std::string name() const override { return "llm"; }
  Proposal propose(const OperatorRequest& request) override;
  int concurrency() const override { return c_.llm.concurrency; }
  void set_interrupt(const std::atomic<bool>* flag) override { client_.set_interrupt(flag); }

 private:
  void failed_request(Proposal& p, const ChatReply& reply) const;
  std::string duplicate_problem(int64_t owner) const;

  const RunConfig& c_;
  RunDb& db_;
  ChatClient client_;
  LlmLedger ledger_;
};

// The message that stops a run whose endpoint fails for good.
std::string endpoint_failure_text(const EndpointFailure& f);

}  // namespace rv::evo
