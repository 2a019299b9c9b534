// The programs a run already has, by program key (compiler/syntax/
// program_key.h), so that no operator hands back a program the run has
// trained or is about to train: an LLM that echoes its parent, or proposes
// what another island already holds, would cost a whole training and teach
// nothing. The loop fills it from the run database before a generation's
// proposals; operators `claim` a key when they accept a program (the
// proposals of a generation may run at once, so claiming is atomic).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace rv::evo {

// The program key of a program's text (nullopt when it does not parse).
std::optional<std::string> program_key_of(const std::string& text);

class ProgramIndex {
 public:
  // An individual of the run with this key.
  void add(const std::string& key, int64_t individual);
  // Takes `key` for a new proposal: nullopt when nobody has it (it is
  // taken now), else who has it: an individual's id, or 0 for another
  // proposal of this generation that is not stored yet.
  std::optional<int64_t> claim(const std::string& key);
  std::optional<int64_t> find(const std::string& key) const;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, int64_t> owners_;
};

}  // namespace rv::evo
