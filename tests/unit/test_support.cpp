#include "tests/unit/test_support.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "envs/schemas.h"

namespace rv::test {

std::filesystem::path source_dir() { return REVOLVEC_SOURCE_DIR; }
std::filesystem::path golden_dir() { return source_dir() / "tests" / "golden"; }

std::vector<std::filesystem::path> files_with_extension(const std::filesystem::path& dir,
                                                        const std::string& ext) {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() == ext) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::filesystem::path> valid_programs() {
  std::vector<std::filesystem::path> out;
  for (const auto& p : files_with_extension(source_dir() / "examples", ".rv")) {
    // invalid/ shows errors; a task folder's programs are for its own schema
    // (tests/env/task_golden_test.cpp checks those folders whole)
    bool task_folder = std::filesystem::exists(p.parent_path() / "task.toml");
    if (p.parent_path().filename() != "invalid" && !task_folder) out.push_back(p);
  }
  for (const auto& p : files_with_extension(golden_dir() / "pass", ".rv")) out.push_back(p);
  return out;
}

FrontendResult check(const std::string& text, const FrontendOptions& options) {
  return check_text("test.rv", text, envs::builtin_schemas(), options);
}

std::vector<std::string> codes(const FrontendResult& r) {
  std::vector<std::string> out;
  for (const Diagnostic& d : r.diags.sorted()) out.push_back(d.code);
  return out;
}

}  // namespace rv::test
