// Finding the program in an LLM reply and judging it: the first fenced
// block tagged `rv` (or, failing that, the first fenced block whose text
// starts with `reward`), checked by the front end against the run's
// environment. The verdict carries what the repair request tells the model:
// the front end's JSON diagnostics, or what was missing.
#pragma once

#include <optional>
#include <string>

namespace rv::evo {

struct ReplyVerdict {
  bool ok = false;
  std::string program;  // canonical text when ok; the extracted text otherwise ("" when none)
  std::string problem;  // for the repair prompt when !ok
};

std::optional<std::string> extract_program(const std::string& reply);
ReplyVerdict judge_reply(const std::string& reply, const std::string& env);

}  // namespace rv::evo
