#include "evolution/llm/reply_program.h"

#include <fmt/format.h>

#include <algorithm>

#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/syntax/printer.h"
#include "compiler/syntax/program_key.h"
#include "envs/registry.h"
#include "evolution/operators/program_index.h"

namespace rv::evo {

namespace {

struct Fence {
  std::string info, body;
  bool closed = true;
};

std::vector<Fence> fences(const std::string& text) {
  std::vector<Fence> out;
  std::size_t at = 0;
  while ((at = text.find("```", at)) != std::string::npos) {
    std::size_t eol = text.find('\n', at);
    if (eol == std::string::npos) break;
    std::string info = text.substr(at + 3, eol - at - 3);
    while (!info.empty() && (info.back() == ' ' || info.back() == '\r')) info.pop_back();
    std::size_t end = text.find("```", eol);
    if (end == std::string::npos) {
      out.push_back({info, text.substr(eol + 1), false});
      break;
    }
    out.push_back({info, text.substr(eol + 1, end - eol - 1)});
    at = end + 3;
  }
  return out;
}

bool starts_with_reward(const std::string& body) {
  std::size_t first = body.find_first_not_of(" \t\r\n");
  return first != std::string::npos && body.compare(first, 7, "reward ") == 0;
}

bool open_program_fence(const std::string& reply) {
  std::vector<Fence> all = fences(reply);
  return !all.empty() && !all.back().closed && (all.back().info == "rv" || starts_with_reward(all.back().body));
}

struct Checked {
  bool ok = false;
  std::string canonical, key, problem;
};

Checked check_candidate(const std::string& text, const std::string& task_reference) {
  std::shared_ptr<const envs::Task> task = envs::load_task(task_reference);
  const std::string& env = task->name();
  FrontendResult r = check_text("reply.rv", text, task->schemas());
  Checked c;
  if (!r.ok()) {
    c.problem = "The front end reported these problems (JSON):\n" +
                render_json(r.diags.sorted(), r.source ? &*r.source : nullptr, "reply.rv");
    return c;
  }
  if (r.checked->env != env) {
    c.problem = fmt::format("The program is written for `{}`, but the task is `{}`: write `reward NAME for {}(...)` "
                            "with the variables listed above.", r.checked->env, env, env);
    return c;
  }
  c.ok = true;
  c.canonical = syntax::print_program(*r.syntax);
  c.key = syntax::program_key(std::move(*r.syntax));
  return c;
}

}  // namespace

std::vector<std::string> candidate_programs(const std::string& reply) {
  std::vector<std::string> out;
  for (const Fence& f : fences(reply)) {
    if (f.closed && (f.info == "rv" || starts_with_reward(f.body))) out.push_back(f.body);
  }
  return out;
}

ReplyVerdict judge_reply(const std::string& reply, const ReplyContext& ctx) {
  std::vector<std::string> copies;
  for (const std::string& p : ctx.prompt_programs) {
    if (auto k = program_key_of(p)) copies.push_back(*k);
  }
  ReplyVerdict v;
  bool saw_copy = false;
  for (const std::string& text : candidate_programs(reply)) {
    std::optional<std::string> key = program_key_of(text);
    if (key && std::find(copies.begin(), copies.end(), *key) != copies.end()) {
      saw_copy = true;
      continue;
    }
    Checked c = check_candidate(text, ctx.task);
    if (c.ok) {
      v = {ReplyKind::Ok, c.canonical, c.key, ""};
    } else if (!v.ok()) {
      v = {ReplyKind::Rejected, text, "", c.problem};
    }
  }
  if (v.kind != ReplyKind::NoProgram) return v;
  if (ctx.finish_reason == "length" || open_program_fence(reply)) {
    v.kind = ReplyKind::Truncated;
    v.problem = fmt::format("Your reply was cut off at the token limit ({} tokens) before the program was complete. "
                            "Keep the explanation short and give the whole program in one fenced ```rv block.",
                            ctx.room);
  } else if (saw_copy) {
    v.kind = ReplyKind::Copy;
    v.problem = "The only program in your reply is a copy of a program you were given (apart from formatting and "
                "comments). Change it as asked, and give the new program in one fenced ```rv block.";
  } else {
    v.problem = "Your reply contained no program: give it in one fenced block that starts with ```rv and ends with ```.";
  }
  return v;
}

}  // namespace rv::evo
