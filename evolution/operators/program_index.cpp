#include "evolution/operators/program_index.h"

#include "compiler/frontend.h"
#include "compiler/syntax/program_key.h"

namespace rv::evo {

std::optional<std::string> program_key_of(const std::string& text) {
  FrontendOptions o;
  o.check = false;
  FrontendResult r = check_text("program.rv", text, SchemaLibrary{}, o);
  if (!r.ok() || !r.syntax) return std::nullopt;
  return syntax::program_key(std::move(*r.syntax));
}

void ProgramIndex::add(const std::string& key, int64_t individual) {
  std::lock_guard lock(mutex_);
  int64_t& owner = owners_[key];
  if (owner == 0) owner = individual;
}

std::optional<int64_t> ProgramIndex::claim(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto [it, inserted] = owners_.try_emplace(key, 0);
  if (inserted) return std::nullopt;
  return it->second;
}

std::optional<int64_t> ProgramIndex::find(const std::string& key) const {
  std::lock_guard lock(mutex_);
  auto it = owners_.find(key);
  if (it == owners_.end()) return std::nullopt;
  return it->second;
}

std::size_t ProgramIndex::size() const {
  std::lock_guard lock(mutex_);
  return owners_.size();
}

}  // namespace rv::evo
