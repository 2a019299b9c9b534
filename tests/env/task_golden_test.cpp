// Golden tests of task folders: every folder tests/golden/tasks/NAME/ must
// fail `revolvec task check` with exactly the diagnostics in NAME.err (as
// the command prints them, without colour), and the folders that ship
// (the built-in tasks' sources, examples/tasks/*) must check clean. A
// folder named RVxxxx_... is the golden test of that code (the unit tests
// require one for every code). REVOLVEC_UPDATE_GOLDEN=1 rewrites the .err
// files.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "envs/registry.h"
#include "envs/task/task_file.h"
#include "tests/support/doc_section.h"

namespace rv::envs {
namespace {

namespace fs = std::filesystem;

fs::path source_root() { return REVOLVEC_SOURCE_DIR; }

std::vector<fs::path> folders_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// What `revolvec task check tasks/NAME` prints from tests/golden, with the
// absolute path MuJoCo's messages carry made relative.
std::string check_output(const fs::path& folder, bool& ok) {
  fs::path cwd = fs::current_path();
  fs::current_path(source_root() / "tests/golden");
  std::string rel = "tasks/" + folder.filename().string();
  Diagnostics diags;
  ok = check_task_folder(rel, diags);
  std::string out = render_task_diagnostics(diags, rel);
  fs::current_path(cwd);
  std::string abs = (source_root() / "tests/golden").lexically_normal().string() + "/";
  for (std::size_t at; (at = out.find(abs)) != std::string::npos;) out.erase(at, abs.size());
  return out;
}

TEST_CASE("golden: every folder of tests/golden/tasks fails with its .err") {
  std::vector<fs::path> folders = folders_in(source_root() / "tests/golden/tasks");
  CHECK(folders.size() >= 14);
  for (const fs::path& f : folders) {
    CAPTURE(f.filename().string());
    bool ok = true;
    std::string actual = check_output(f, ok);
    CHECK_FALSE(ok);
    CHECK(actual.find("error[") != std::string::npos);
    fs::path err = f.string() + ".err";
    if (std::getenv("REVOLVEC_UPDATE_GOLDEN")) {
      std::ofstream(err, std::ios::binary) << actual;
      continue;
    }
    REQUIRE_MESSAGE(fs::exists(err), "missing " << err.string());
    std::string expected = read_text(err);
    CHECK_MESSAGE(expected == actual, "--- expected\n" << expected << "--- actual\n" << actual);
  }
}

TEST_CASE("golden: the task folders that ship check clean") {
  std::vector<fs::path> folders = folders_in(source_root() / "examples/tasks");
  for (const auto& t : builtin_tasks()) folders.push_back(source_root() / "envs" / t->name());
  for (const fs::path& f : folders) {
    CAPTURE(f.string());
    Diagnostics diags;
    bool ok = check_task_folder(f.string(), diags);
    CHECK_MESSAGE(ok, render_task_diagnostics(diags, f.string()));
    CHECK(diags.empty());
  }
}

TEST_CASE("docs/tasks.md lists every task.toml key with its default") {
  rv::test::check_doc_section(fs::path(REVOLVEC_SOURCE_DIR) / "docs" / "tasks.md", "task-keys",
                              task_file_table().markdown(TaskSpec{}));
}

}  // namespace
}  // namespace rv::envs
