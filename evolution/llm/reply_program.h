// Finding the program in an LLM reply and judging it.
//
// Candidates are the fenced blocks tagged `rv`, and any other fenced block
// (```python, ```rust, untagged) whose text starts with `reward`, since
// models mislabel fences. A block that is a copy of a program the prompt
// showed (a parent, compared by program key: formatting, comments and the
// name do not count) is the model quoting its input, not its answer. Of the
// rest, the last one that checks is the answer; when none checks, the last
// one's diagnostics go back to the model. A reply the endpoint cut off at
// its token limit (finish reason `length`, or a fence left open) with no
// complete program says so, so that the repair asks for a shorter answer
// and the next request gets more room.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rv::evo {

enum class ReplyKind { Ok, NoProgram, Truncated, Rejected, Copy };

struct ReplyVerdict {
  ReplyKind kind = ReplyKind::NoProgram;
  bool ok() const { return kind == ReplyKind::Ok; }
  std::string program;  // canonical text when ok; the chosen block's text otherwise ("" when none)
  std::string key;      // the program key when ok (syntax/program_key.h)
  std::string problem;  // for the repair prompt when not ok
};

struct ReplyContext {
  std::string task;                          // the task the program must be written for (its reference)
  std::vector<std::string> prompt_programs;  // the programs the prompt showed
  std::string finish_reason;                 // the endpoint's, for this reply
  int64_t room = 0;                          // the token limit it was asked with
};

std::vector<std::string> candidate_programs(const std::string& reply);
ReplyVerdict judge_reply(const std::string& reply, const ReplyContext& context);

}  // namespace rv::evo
