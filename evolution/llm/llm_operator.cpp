#include "evolution/llm/llm_operator.h"

#include <fmt/format.h>

#include "evolution/llm/prompt_library.h"
#include "evolution/llm/reply_program.h"

namespace rv::evo {

LlmOperator::LlmOperator(const RunConfig& config, RunDb& db, std::string api_key)
    : c_(config), db_(db), key_(std::move(api_key)) {}

bool LlmOperator::over_budget(std::string& why) const {
  int64_t calls = db_.llm_call_count(), tokens = db_.llm_token_count();
  if (calls >= c_.llm.max_calls) {
    why = fmt::format("the run made {} LLM calls, its cap llm.max_calls is {}", calls, c_.llm.max_calls);
    return true;
  }
  if (tokens >= c_.llm.max_total_tokens) {
    why = fmt::format("the run used {} LLM tokens, its cap llm.max_total_tokens is {}", tokens, c_.llm.max_total_tokens);
    return true;
  }
  return false;
}

Proposal LlmOperator::propose(const OperatorRequest& r) {
  Proposal p;
  p.op = fmt::format("llm:{}", operation_name(r.kind));
  std::string purpose = operation_name(r.kind);
  ChatClient client(c_.llm, key_, [&](const ChatAttempt& a) {
    db_.add_llm_call({r.generation, r.slot, r.attempt, purpose, a.request, a.response, a.http_status,
                      a.prompt_tokens, a.completion_tokens, a.latency_ms, a.retry, a.error});
    ++p.llm_calls;
    p.llm_tokens += a.prompt_tokens + a.completion_tokens;
  });
  std::vector<ChatMessage> messages{{"system", system_prompt(c_.run.env, c_.feedback.mode)},
                                    {"user", operation_prompt(r, c_.feedback.mode)}};
  std::string last_problem;
  for (int round = 0; round <= c_.llm.repair_rounds; ++round) {
    std::string why;
    if (over_budget(why)) {
      p.budget_exhausted = true;
      p.diagnostics = why;
      return p;
    }
    purpose = round == 0 ? operation_name(r.kind) : fmt::format("repair {}", round);
    ChatReply reply = client.complete(messages);
    if (!reply.ok) {
      p.diagnostics = fmt::format("the LLM request failed after {} attempt(s): {}", reply.attempts, reply.error);
      return p;
    }
    ReplyVerdict v = judge_reply(reply.content, c_.run.env);
    if (round == 0) p.compiled_first_try = v.ok;
    if (v.ok) {
      p.ok = true;
      p.program = v.program;
      p.note = round == 0 ? "checked on the first reply" : fmt::format("checked after {} repair round(s)", round);
      return p;
    }
    last_problem = v.problem;
    if (round == c_.llm.repair_rounds) break;
    ++p.repair_rounds;
    messages.push_back({"assistant", reply.content});
    messages.push_back({"user", repair_prompt(v.problem)});
  }
  p.diagnostics = fmt::format("no program that checks after {} repair round(s); last problem: {}", p.repair_rounds,
                              last_problem);
  return p;
}

}  // namespace rv::evo
