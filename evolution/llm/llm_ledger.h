// The run's account of its LLM use, shared by every proposal of a
// generation (they may run at once). Before each HTTP attempt it decides
// whether the caps allow it, reserving the attempt's worst case (one call,
// its prompt and its whole room for the reply, at the configured prices),
// so that requests in flight can never together overshoot `max_calls`,
// `max_total_tokens` or `max_cost`; when the attempt ends it records it in
// the run database with its real token counts and cost, and frees the
// reservation. A resumed run starts from what the database holds.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "evolution/llm/chat_client.h"
#include "evolution/run/config.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

// Where a call belongs: the proposal (generation, slot, attempt) and what
// it asks ("init", "mutation", "repair 1", ...). The operator changes
// `purpose` between the requests of one conversation.
struct CallContext {
  int generation = 0, slot = 0, attempt = 0;
  std::string purpose;
};

struct LlmTotals {
  int64_t calls = 0, tokens = 0;
  double cost = 0;
};

class LlmLedger {
 public:
  LlmLedger(const LlmSection& options, RunDb& db);

  // Hooks for one conversation's requests, recording under `context` (read
  // at each attempt; it must outlive the requests). `also` sees every
  // record too (the proposal's own tally).
  AttemptHooks hooks(const CallContext& context, std::function<void(const LlmCallRecord&)> also = {});

  // The cost of `prompt` and `completion` tokens at the configured prices.
  double cost(int64_t prompt, int64_t completion) const;
  LlmTotals totals() const;

 private:
  std::optional<std::string> reserve(int64_t prompt, int64_t room, LlmTotals& reservation);
  void record(const CallContext& context, const ChatAttempt& attempt, const LlmTotals& reservation,
              const std::function<void(const LlmCallRecord&)>& also);

  LlmSection o_;
  RunDb& db_;
  mutable std::mutex mutex_;
  LlmTotals used_, reserved_;
};

}  // namespace rv::evo
