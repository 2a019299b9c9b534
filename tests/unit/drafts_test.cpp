// The draft-set measure (tests/data/drafts/README.md): Python-flavoured
// first drafts of rewards for the built-in tasks, every mistake annotated
// on its line, each with the program it meant (NAME.fixed.rv). Two numbers
// come out of one `check` of every draft:
//   - the share of annotated mistakes with a diagnostic on their line
//     (goal: at least 90%);
//   - the suggestions (machine-applicable replacements) that, applied to
//     their line of the intended program, make it check but compute
//     something else (goal: none).
// docs/language.md ("Diagnostics for first drafts") reports both.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "compiler/frontend.h"
#include "compiler/support/random.h"
#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"

namespace rv {
namespace {

namespace fs = std::filesystem;

struct Mistake {
  uint32_t line;
  std::set<std::string> habits;
  std::string correction;
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::string trim(const std::string& s) {
  std::size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<Mistake> mistakes_of(const std::vector<std::string>& lines) {
  static const std::regex annotation(R"(#\s*MISTAKE\[([a-z,-]+)\]:\s*(.*)$)");
  std::vector<Mistake> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    if (!std::regex_search(lines[i], m, annotation)) continue;
    Mistake k{static_cast<uint32_t>(i + 1), {}, trim(m[2])};
    std::stringstream habits(m[1]);
    for (std::string h; std::getline(habits, h, ',');) k.habits.insert(h);
    out.push_back(std::move(k));
  }
  return out;
}

// The total of `p` on random variable values (bools 0 or 1).
std::vector<double> totals(const checked::Program& p, const Schema& schema) {
  rv::Rng rng(3);
  auto u = [&rng]() { return rng.uniform(-2.0, 2.0); };
  Interpreter interp(p);
  std::vector<double> out, slots(p.slot_count), values(interp.output_count());
  for (int k = 0; k < 200; ++k) {
    for (double& x : slots) x = u();
    for (const SchemaVariable& v : schema.variables) {
      if (!v.type.is_numeric()) slots[v.slot] = u() > 0 ? 1.0 : 0.0;
    }
    interp.evaluate(slots, values);
    out.push_back(values[0]);
  }
  return out;
}

bool same_totals(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])) || std::fabs(a[i] - b[i]) < 1e-9)) return false;
  }
  return true;
}

// Applies a single-line suggestion to its line (the annotation dropped).
std::string applied(const std::string& line, const Diagnostic& d) {
  std::string code = line.substr(0, line.find('#'));
  std::size_t from = d.span.column - 1, to = d.span.end_column - 1;  // ASCII drafts: columns are bytes
  return code.substr(0, from) + *d.replacement + code.substr(std::min(to, code.size()));
}

// The diagnostics that answer each habit (by code prefix): a mistake counts
// as found only when its line has one of them, so one diagnostic cannot
// stand for two different mistakes of a line.
const std::map<std::string, std::vector<std::string>>& habit_codes() {
  static const std::map<std::string, std::vector<std::string>> m = {
      {"python-assignment", {"RV0106"}},          {"reserved-name", {"RV0113"}},
      {"accumulate", {"RV0114"}},                 {"return-tuple", {"RV0107"}},
      {"return-dict", {"RV0107"}},                {"batch-slice", {"RV0111"}},
      {"keyword-argument", {"RV0112"}},           {"library-prefix", {"RV1007", "RV1008", "RV0109"}},
      {"python-conditional", {"RV0108"}},         {"colon-block", {"RV0101"}},
      {"c-operators", {"RV0105"}},                {"no-equivalent", {"RV1007", "RV0109"}},
      {"unknown-variable", {"RV1005", "RV0109", "RV1002"}}, {"type-error", {"RV2"}},
      {"python-bool", {}},  // `True` and `False` are read as `true` and `false`: nothing to find
  };
  return m;
}

bool found(const std::string& habit, const std::set<std::string>& codes_on_line) {
  auto it = habit_codes().find(habit);
  REQUIRE_MESSAGE(it != habit_codes().end(), std::string("unknown habit " + habit));
  if (it->second.empty()) return true;
  for (const std::string& c : codes_on_line) {
    for (const std::string& prefix : it->second) {
      if (c.rfind(prefix, 0) == 0) return true;
    }
  }
  return false;
}

struct Tally {
  int mistakes = 0, covered = 0, misleading = 0, suggestions = 0;
  std::vector<std::string> uncovered, misled;
};

void measure(const fs::path& draft, Tally& t) {
  std::string text = read(draft), name = draft.filename().string();
  fs::path fixed_path = draft;
  fixed_path.replace_extension(".fixed.rv");
  std::vector<std::string> lines = lines_of(text), fixed_lines = lines_of(read(fixed_path));
  FrontendResult r = check_text(name, text, envs::builtin_schemas());
  FrontendResult intended = check_text(fixed_path.filename().string(), read(fixed_path), envs::builtin_schemas());
  REQUIRE_MESSAGE(intended.ok(), std::string(fixed_path.string() + " must check"));
  const Schema& schema = *envs::builtin_schemas().find(intended.checked->env);
  std::vector<double> want = totals(*intended.checked, schema);
  std::map<uint32_t, std::set<std::string>> codes;
  for (const Diagnostic& d : r.diags.unsorted()) codes[d.span.line].insert(d.code);
  for (const Mistake& m : mistakes_of(lines)) {
    for (const std::string& habit : m.habits) {
      ++t.mistakes;
      if (found(habit, codes[m.line])) {
        ++t.covered;
      } else {
        t.uncovered.push_back(name + ":" + std::to_string(m.line) + " [" + habit + "]: " + trim(lines[m.line - 1]));
      }
    }
  }
  for (const Diagnostic& d : r.diags.unsorted()) {
    if (!d.replacement || d.span.line == 0 || d.span.line != d.span.end_line) continue;
    ++t.suggestions;
    std::string line = lines[d.span.line - 1];
    std::vector<Mistake> ms = mistakes_of({line});
    std::string target = ms.empty() ? trim(line) : ms[0].correction;
    auto at = std::find_if(fixed_lines.begin(), fixed_lines.end(), [&](const std::string& l) { return trim(l) == target; });
    if (at == fixed_lines.end()) continue;  // a correction spanning several statements: not comparable line for line
    std::vector<std::string> candidate = fixed_lines;
    candidate[static_cast<std::size_t>(at - fixed_lines.begin())] = applied(line, d);
    std::string joined;
    for (const std::string& l : candidate) joined += l + "\n";
    FrontendResult c = check_text(name, joined, envs::builtin_schemas());
    if (c.ok() && !same_totals(totals(*c.checked, schema), want)) {
      ++t.misleading;
      t.misled.push_back(name + ":" + std::to_string(d.span.line) + ": `" + *d.replacement + "` (" + d.message + ")");
    }
  }
}

TEST_CASE("drafts: Python habits get a diagnostic on their line, and no suggestion changes a program's meaning") {
  fs::path dir = fs::path(REVOLVEC_SOURCE_DIR) / "tests" / "data" / "drafts";
  Tally t;
  int drafts = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    std::string n = e.path().filename().string();
    if (e.path().extension() != ".rv" || n.find(".fixed.") != std::string::npos) continue;
    CAPTURE(n);
    measure(e.path(), t);
    ++drafts;
  }
  double share = t.mistakes ? static_cast<double>(t.covered) / t.mistakes : 0;
  MESSAGE(drafts << " drafts, " << t.mistakes << " annotated mistakes: " << t.covered << " found on their line ("
                 << share * 100 << "%); " << t.suggestions << " suggestions, " << t.misleading << " change the meaning");
  for (const std::string& u : t.uncovered) MESSAGE("no diagnostic: " << u);
  for (const std::string& m : t.misled) MESSAGE("misleading: " << m);
  CHECK(drafts >= 10);
  CHECK(share >= 0.90);
  CHECK(t.misleading == 0);
}

}  // namespace
}  // namespace rv
