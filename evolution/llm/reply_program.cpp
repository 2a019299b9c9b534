#include "evolution/llm/reply_program.h"

#include <fmt/format.h>

#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"

namespace rv::evo {

namespace {

struct Fence {
  std::string info, body;
};

std::vector<Fence> fences(const std::string& text) {
  std::vector<Fence> out;
  std::size_t at = 0;
  while ((at = text.find("```", at)) != std::string::npos) {
    std::size_t eol = text.find('\n', at);
    if (eol == std::string::npos) break;
    std::size_t end = text.find("```", eol);
    if (end == std::string::npos) break;
    std::string info = text.substr(at + 3, eol - at - 3);
    while (!info.empty() && (info.back() == ' ' || info.back() == '\r')) info.pop_back();
    out.push_back({info, text.substr(eol + 1, end - eol - 1)});
    at = end + 3;
  }
  return out;
}

}  // namespace

std::optional<std::string> extract_program(const std::string& reply) {
  std::vector<Fence> all = fences(reply);
  for (const Fence& f : all) {
    if (f.info == "rv") return f.body;
  }
  for (const Fence& f : all) {
    std::size_t first = f.body.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && f.body.compare(first, 7, "reward ") == 0) return f.body;
  }
  return std::nullopt;
}

ReplyVerdict judge_reply(const std::string& reply, const std::string& env) {
  std::optional<std::string> program = extract_program(reply);
  if (!program) {
    return {false, "", "Your reply contained no program: give it in one fenced block that starts with ```rv "
                       "and ends with ```."};
  }
  FrontendResult r = check_text("reply.rv", *program, envs::builtin_schemas());
  if (!r.ok()) {
    return {false, *program,
            "The front end reported these problems (JSON):\n" +
                render_json(r.diags.sorted(), r.source ? &*r.source : nullptr, "reply.rv")};
  }
  if (r.checked->env != env) {
    return {false, *program, fmt::format("The program is written for `{}`, but the task is `{}`: write "
                                         "`reward NAME for {}(...)` with the variables listed above.",
                                         r.checked->env, env, env)};
  }
  return {true, syntax::print_program(*r.syntax), ""};
}

}  // namespace rv::evo
