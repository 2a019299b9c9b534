#include "evolution/llm/llm_operator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "evolution/llm/prompt_library.h"
#include "evolution/llm/reply_program.h"

namespace rv::evo {

std::string endpoint_failure_text(const EndpointFailure& f) {
  std::string status = f.status ? fmt::format("answered HTTP {}", f.status) : "could not be used";
  return fmt::format("the LLM endpoint {} {}: {}{}", f.url, status, f.message, f.hint.empty() ? "" : "\n  (" + f.hint + ")");
}

LlmOperator::LlmOperator(const RunConfig& config, RunDb& db, std::string api_key)
    : c_(config), db_(db), client_(config.llm, std::move(api_key)), ledger_(config.llm, db) {
  RequestShape shape = client_.shape();
  apply_adaptations(shape, nlohmann::json::parse(db_.meta("llm_adaptations"), nullptr, false));
  client_.set_shape(shape);
  client_.on_adapt = [this](const std::string& change, const RequestShape& now) {
    db_.db().transaction([&] {
      db_.set_meta("llm_adaptations", adaptations_json(now).dump());
      db_.log(-1, 0, "llm-adapted", change);
    });
    std::fprintf(stderr, "evolve: warning: %s refused a parameter; %s for the rest of the run\n",
                 client_.url().c_str(), change.c_str());
  };
}

void LlmOperator::failed_request(Proposal& p, const ChatReply& reply) const {
  if (reply.failure == ChatFailure::Budget) {
    p.budget_exhausted = true;
    p.diagnostics = reply.error;
    return;
  }
  if (std::optional<EndpointFailure> f = client_.fatal()) {
    p.endpoint_failed = true;
    p.diagnostics = endpoint_failure_text(*f);
    return;
  }
  p.diagnostics = fmt::format("the LLM request failed after {} attempt(s): {}", reply.attempts, reply.error);
}

std::string LlmOperator::duplicate_problem(int64_t owner) const {
  std::string who = "another proposal of this generation";
  if (std::optional<Individual> i = owner ? db_.find(owner) : std::nullopt) {
    who = fmt::format("individual {} of this run (generation {}, {}{})", i->id, i->generation, status_name(i->status),
                      i->fitness ? fmt::format(", fitness {:.4g}", *i->fitness) : "");
  }
  return fmt::format("That program is the same as {}, apart from formatting, comments and its name, so training it "
                     "would teach nothing new. Write a different program, in one fenced ```rv block.", who);
}

Proposal LlmOperator::propose(const OperatorRequest& r) {
  Proposal p;
  p.op = fmt::format("llm:{}", operation_name(r.kind));
  CallContext ctx{r.generation, r.slot, r.attempt, operation_name(r.kind)};
  AttemptHooks hooks = ledger_.hooks(ctx, [&p](const LlmCallRecord& c) {
    ++p.llm_calls;
    p.llm_tokens += c.prompt_tokens + c.completion_tokens;
    p.llm_cost += c.cost;
  });
  std::vector<ChatMessage> messages = conversation(c_.run.task, r, c_.feedback.mode, c_.prompts);
  ReplyContext rc{c_.run.task, {}, "", client_.shape().max_tokens};
  for (const ParentInfo& parent : r.parents) rc.prompt_programs.push_back(parent.program);
  std::string last_problem;
  for (int round = 0; round <= c_.llm.repair_rounds; ++round) {
    ctx.purpose = round == 0 ? operation_name(r.kind) : fmt::format("repair {}", round);
    ChatReply reply = client_.complete(messages, rc.room, hooks);
    if (!reply.ok) return failed_request(p, reply), p;
    rc.finish_reason = reply.finish_reason;
    ReplyVerdict v = judge_reply(reply.content, rc);
    if (round == 0) p.compiled_first_try = v.ok();
    if (std::optional<int64_t> owner = v.ok() && r.known ? r.known->claim(v.key) : std::nullopt) {
      v.kind = ReplyKind::Rejected;
      v.problem = duplicate_problem(*owner);
      ++p.duplicates;
    }
    if (v.ok()) {
      p.ok = true;
      p.program = v.program;
      p.key = v.key;
      p.note = round == 0 ? "checked on the first reply" : fmt::format("checked after {} repair round(s)", round);
      return p;
    }
    if (v.kind == ReplyKind::Truncated) rc.room = std::min<int64_t>(rc.room * 2, c_.llm.max_tokens_cap);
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
