#include "evolution/llm/llm_ledger.h"

#include <fmt/format.h>

#include <memory>

namespace rv::evo {

LlmLedger::LlmLedger(const LlmSection& options, RunDb& db) : o_(options), db_(db) {
  LlmUsage u = total_usage(db_.llm_usage());
  used_ = {u.calls, u.prompt_tokens + u.completion_tokens, u.cost};
}

double LlmLedger::cost(int64_t prompt, int64_t completion) const {
  return (static_cast<double>(prompt) * o_.price_per_million_input +
          static_cast<double>(completion) * o_.price_per_million_output) / 1e6;
}

LlmTotals LlmLedger::totals() const {
  std::lock_guard lock(mutex_);
  return used_;
}

std::optional<std::string> LlmLedger::reserve(int64_t prompt, int64_t room, LlmTotals& r) {
  std::lock_guard lock(mutex_);
  LlmTotals worst{1, prompt + room, cost(prompt, room)};
  if (used_.calls + reserved_.calls + 1 > o_.max_calls) {
    return fmt::format("the run made {} LLM calls, its cap llm.max_calls is {}", used_.calls, o_.max_calls);
  }
  if (used_.tokens + reserved_.tokens + worst.tokens > o_.max_total_tokens) {
    return fmt::format("the run used {} LLM tokens and the next request may take {} more; its cap "
                       "llm.max_total_tokens is {}", used_.tokens, worst.tokens, o_.max_total_tokens);
  }
  if (used_.cost + reserved_.cost + worst.cost > o_.max_cost) {
    return fmt::format("the run's LLM calls cost {:.4f} and the next request may cost up to {:.4f}; its cap "
                       "llm.max_cost is {:.4f}", used_.cost, worst.cost, o_.max_cost);
  }
  reserved_.calls += worst.calls;
  reserved_.tokens += worst.tokens;
  reserved_.cost += worst.cost;
  r = worst;
  return std::nullopt;
}

void LlmLedger::record(const CallContext& ctx, const ChatAttempt& a, const LlmTotals& r,
                       const std::function<void(const LlmCallRecord&)>& also) {
  LlmCallRecord c{ctx.generation, ctx.slot, ctx.attempt, ctx.purpose, a.request, a.response, a.http_status,
                  a.prompt_tokens, a.completion_tokens, a.latency_ms, a.retry, a.error, a.finish_reason,
                  a.estimated, cost(a.prompt_tokens, a.completion_tokens)};
  db_.add_llm_call(c);
  {
    std::lock_guard lock(mutex_);
    reserved_.calls -= r.calls;
    reserved_.tokens -= r.tokens;
    reserved_.cost -= r.cost;
    used_.calls += 1;
    used_.tokens += c.prompt_tokens + c.completion_tokens;
    used_.cost += c.cost;
  }
  if (also) also(c);
}

AttemptHooks LlmLedger::hooks(const CallContext& context, std::function<void(const LlmCallRecord&)> also) {
  auto pending = std::make_shared<LlmTotals>();
  AttemptHooks h;
  h.reserve = [this, pending](int64_t prompt, int64_t room) { return reserve(prompt, room, *pending); };
  h.record = [this, pending, &context, also = std::move(also)](const ChatAttempt& a) {
    record(context, a, *pending, also);
    *pending = {};
  };
  return h;
}

}  // namespace rv::evo
