// Golden tests: tests/golden/fail/NAME.rv must produce exactly NAME.err
// (the text `revolvec check` prints, without colour), tests/golden/pass/*.rv
// and examples/**/*.rv must check with no diagnostics, and
// tests/golden/schema/NAME.toml must produce NAME.err. A NAME.opts file next
// to a program sets options: `schema = "..."`, `env = "..."`,
// `max_bytes = N`, `path = "..."` (check that path instead, e.g. a missing
// file). Set REVOLVEC_UPDATE_GOLDEN=1 to rewrite the .err files.
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "compiler/diagnostics/codes.h"
#include "compiler/diagnostics/render.h"
#include "envs/schemas.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> read_opts(const fs::path& program) {
  std::map<std::string, std::string> opts;
  fs::path p = program;
  p.replace_extension(".opts");
  if (!fs::exists(p)) return opts;
  std::istringstream in(read_file(p));
  for (std::string line; std::getline(in, line);) {
    auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t\""));
      s.erase(s.find_last_not_of(" \t\"") + 1);
      return s;
    };
    opts[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return opts;
}

std::string run_golden(const fs::path& program, bool& clean) {
  std::map<std::string, std::string> opts = read_opts(program);
  std::string rel = fs::relative(program, golden_dir()).string();
  if (opts.count("path")) rel = opts["path"];
  FrontendOptions options;
  if (opts.count("max_bytes")) options.limits.max_bytes = std::stoul(opts["max_bytes"]);
  if (opts.count("env")) options.env_override = opts["env"];
  std::optional<Schema> schema;
  if (opts.count("schema")) {
    Diagnostics d;
    SourceFile f(opts["schema"], read_file(golden_dir() / opts["schema"]));
    schema = parse_schema(f, d);
    REQUIRE(schema);
    options.schema_override = &*schema;
  }
  fs::path cwd = fs::current_path();
  fs::current_path(golden_dir());
  FrontendResult r = check_file(rel, envs::builtin_schemas(), options);
  fs::current_path(cwd);
  clean = r.diags.empty();
  return render_text(r.diags.sorted(), r.source ? &*r.source : nullptr, rel);
}

void compare_or_update(const fs::path& expected_path, const std::string& actual) {
  if (std::getenv("REVOLVEC_UPDATE_GOLDEN")) {
    std::ofstream(expected_path, std::ios::binary) << actual;
    return;
  }
  REQUIRE_MESSAGE(fs::exists(expected_path), "missing " << expected_path.string());
  std::string expected = read_file(expected_path);
  CHECK_MESSAGE(expected == actual, expected_path.filename().string() << "\n--- expected\n"
                                                                      << expected << "--- actual\n"
                                                                      << actual);
}

std::vector<fs::path> fail_programs() {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(golden_dir() / "fail")) {
    if (entry.path().extension() == ".rv" || entry.path().extension() == ".opts") {
      fs::path p = entry.path();
      p.replace_extension(".rv");
      if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST_CASE("golden: fail/*.rv produce their .err") {
  std::vector<fs::path> programs = fail_programs();
  CHECK(programs.size() > 60);
  for (const fs::path& p : programs) {
    CAPTURE(p.filename().string());
    bool clean = false;
    std::string actual = run_golden(p, clean);
    CHECK_MESSAGE(!clean, "expected diagnostics from " << p.filename().string());
    fs::path err = p;
    compare_or_update(err.replace_extension(".err"), actual);
  }
}

TEST_CASE("golden: pass/*.rv and examples check with no diagnostics") {
  std::vector<fs::path> programs = valid_programs();
  CHECK(programs.size() >= 14);
  for (const fs::path& p : programs) {
    bool clean = false;
    std::string actual = run_golden(p, clean);
    CHECK_MESSAGE(clean, p.string() << "\n" << actual);
  }
}

TEST_CASE("golden: schema/*.toml produce their .err") {
  for (const fs::path& p : files_with_extension(golden_dir() / "schema", ".toml")) {
    CAPTURE(p.filename().string());
    std::string rel = fs::relative(p, golden_dir()).string();
    SourceFile file(rel, read_file(p));
    Diagnostics diags;
    CHECK_FALSE(parse_schema(file, diags));
    fs::path err = p;
    compare_or_update(err.replace_extension(".err"), render_text(diags.sorted(), &file, rel));
  }
}

TEST_CASE("every diagnostic code has a golden test") {
  std::set<std::string> tested;
  std::regex code("^(RV[0-9]{4})_");
  for (const auto& dir : {"fail", "schema", "tasks"}) {
    for (const auto& entry : fs::directory_iterator(golden_dir() / dir)) {
      std::smatch m;
      std::string name = entry.path().filename().string();
      if (std::regex_search(name, m, code)) tested.insert(m[1]);
    }
  }
  for (const CodeInfo& info : all_codes()) {
    CHECK_MESSAGE(tested.count(std::string(info.code)), "no golden test for " << info.code);
  }
}

TEST_CASE("every code the compiler emits is in the code table") {
  std::regex code("\"(RV[0-9]{4})\"");
  std::set<std::string> emitted;
  for (const char* dir : {"compiler", "envs", "cli"}) {
    for (const auto& p : files_with_extension(source_dir() / dir, ".cpp")) {
      if (p.filename() == "codes.cpp") continue;
      std::string text = read_file(p);
      for (std::sregex_iterator it(text.begin(), text.end(), code), end; it != end; ++it) {
        emitted.insert((*it)[1]);
      }
    }
  }
  CHECK(emitted.size() > 40);
  for (const std::string& c : emitted) CHECK_MESSAGE(find_code(c), c << " is not in the table");
}

}  // namespace
}  // namespace rv::test
