// Program diffs: the component summary (added, removed, changed, affected
// through a changed constant), formatting-only changes, and the JSON form.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "compiler/diff/program_diff.h"
#include "compiler/parse/parse.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

syntax::Program parse_or_fail(const std::string& text) {
  Diagnostics diags;
  SourceFile f("t.rv", text);
  std::optional<syntax::Program> p = parse_program(f, diags);
  REQUIRE(p);
  return std::move(*p);
}

const ComponentChange& find(const ProgramDiff& d, const std::string& name) {
  for (const ComponentChange& c : d.components) {
    if (c.name == name) return c;
  }
  FAIL("no component " << name);
  return d.components.front();
}

TEST_CASE("the paper's mutation changes exactly one component") {
  std::filesystem::path dir = source_dir() / "examples" / "paper";
  syntax::Program a = parse_or_fail(read_file(dir / "box14_revolve_auto_driving.rv"));
  syntax::Program b = parse_or_fail(read_file(dir / "box12_mutation_of_box14.rv"));
  ProgramDiff d = diff_programs(a, b);
  int changed = 0;
  for (const ComponentChange& c : d.components) changed += c.kind != ChangeKind::Unchanged;
  CHECK(changed == 1);
  CHECK(find(d, "smooth_driving_bonus").kind == ChangeKind::Changed);
  CHECK(find(d, "smooth_driving_bonus").new_text.find("** 2") != std::string::npos);
  CHECK(d.total == ChangeKind::Unchanged);
  CHECK_FALSE(d.identical());
}

TEST_CASE("added, removed and affected components; changed constants") {
  syntax::Program a = parse_or_fail(
      "reward r for driving(speed: float, min_pos: float) {\n"
      "    let temp = 0.5\n"
      "    let scaled = speed / temp\n"
      "    component fast = sigmoid(scaled)\n"
      "    component old = -min_pos\n"
      "}\n");
  syntax::Program b = parse_or_fail(
      "reward r for driving(speed: float, min_pos: float, distance: float) {\n"
      "    let temp = 0.25\n"
      "    let scaled = speed / temp\n"
      "    component fast = sigmoid(scaled)\n"
      "    component new = distance / 20.0\n"
      "}\n");
  ProgramDiff d = diff_programs(a, b);
  CHECK(find(d, "fast").kind == ChangeKind::Affected);
  CHECK(find(d, "fast").via == std::vector<std::string>{"temp"});
  CHECK(find(d, "new").kind == ChangeKind::Added);
  CHECK(find(d, "old").kind == ChangeKind::Removed);
  REQUIRE(d.lets.size() == 1);
  CHECK(d.lets[0].name == "temp");
  CHECK(d.lets[0].constant);
  CHECK(d.lets[0].old_text == "0.5");
  CHECK(d.lets[0].new_text == "0.25");
  REQUIRE(d.inputs.size() == 1);
  CHECK(d.inputs[0].name == "distance");

  nlohmann::json j = nlohmann::json::parse(render_diff_json(d, {}));
  CHECK(j["identical"] == false);
  CHECK(j["lets"][0]["new"] == "0.25");
  CHECK(j["unified"].get<std::string>().find("-    let temp = 0.5") != std::string::npos);
}

TEST_CASE("formatting differences are not changes") {
  syntax::Program a = parse_or_fail("reward r for driving(speed: float) {\n    component c = (speed * 2.0) + 1.0\n}\n");
  syntax::Program b = parse_or_fail("reward r for driving( speed : float ) { component c = speed*2.0+1.0 }");
  ProgramDiff d = diff_programs(a, b);
  CHECK(d.identical());
  CHECK(render_diff_text(d, {}).find("no changes") != std::string::npos);
}

TEST_CASE("components defined on branches compare as one conditional") {
  syntax::Program a = parse_or_fail(
      "reward r for driving(collision: bool) {\n    if collision {\n        component p = -1.0\n"
      "    } else {\n        component p = 0.0\n    }\n}\n");
  syntax::Program b = parse_or_fail(
      "reward r for driving(collision: bool) {\n    if collision {\n        component p = -10.0\n"
      "    } else {\n        component p = 0.0\n    }\n}\n");
  ProgramDiff d = diff_programs(a, b);
  CHECK(find(d, "p").kind == ChangeKind::Changed);
  CHECK(find(d, "p").old_text == "if collision then -1.0 else 0.0");
  CHECK(find(d, "p").new_text == "if collision then -10.0 else 0.0");
}

}  // namespace
}  // namespace rv::test
