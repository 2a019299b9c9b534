// Run configuration: defaults, every problem reported with its position,
// --set overrides, and the resolved TOML reading back the same.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "evolution/run/config.h"
#include "tests/support/doc_section.h"

using namespace rv::evo;

TEST_CASE("config: the paper's defaults and a round trip through the resolved TOML") {
  RunConfig c = parse_config("", "empty.toml");
  CHECK(c.run.generations == 7);
  CHECK(c.run.individuals == 16);
  CHECK(c.run.islands == 13);
  CHECK(c.run.mutation_probability == 0.5);
  CHECK(c.llm.repair_rounds == 2);
  c.run.task = "pendulum";
  c.training.command = {"a", "{program}"};
  c.feedback.mode = FeedbackMode::Simulated;
  RunConfig back = parse_config(config_to_toml(c), "resolved.toml");
  CHECK(config_to_toml(back) == config_to_toml(c));
  CHECK(back.training.command == std::vector<std::string>{"a", "{program}"});
  CHECK(std::isinf(back.run.fitness_threshold));
}

TEST_CASE("config: unknown keys, wrong types and ranges are errors with positions") {
  std::string text = "[run]\ngenerations = \"seven\"\nislnds = 3\nmutation_probability = 1.5\n[training]\nslots = 0\n[bogus]\n";
  try {
    parse_config(text, "bad.toml");
    FAIL("no error");
  } catch (const ConfigError& e) {
    std::string m = e.what();
    CHECK(m.find("bad.toml:2:15: `run.generations` must be an integer, got a string") != std::string::npos);
    CHECK(m.find("bad.toml:3:") != std::string::npos);
    CHECK(m.find("unknown key `run.islnds`") != std::string::npos);
    CHECK(m.find("did you mean `run.islands`?") != std::string::npos);
    CHECK(m.find("known keys in [run]: name, directory, task") != std::string::npos);
    CHECK(m.find("`run.mutation_probability` must be in [0, 1], got 1.5") != std::string::npos);
    CHECK(m.find("`training.slots` must be in [1, 4096], got 0") != std::string::npos);
    CHECK(m.find("unknown table `bogus`") != std::string::npos);
  }
  CHECK_THROWS_WITH_AS(parse_config("[run\n", "broken.toml"), doctest::Contains("broken.toml:1"), ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("[feedback]\nmode = \"people\"\n", "m.toml"),
                       doctest::Contains("`feedback.mode` must be one of auto, simulated, human"), ConfigError);
}

TEST_CASE("config: --set overrides with TOML values or bare strings, checked like the file") {
  RunConfig c = parse_config("[run]\nenv = \"loop\"\n", "c.toml",
                             {"run.generations=3", "feedback.mode=simulated", "training.command=['x', '{out}']",
                              "run.fitness_threshold=0.9"});
  CHECK(c.run.generations == 3);
  CHECK(c.feedback.mode == FeedbackMode::Simulated);
  CHECK(c.training.command == std::vector<std::string>{"x", "{out}"});
  CHECK(c.run.fitness_threshold == 0.9);
  CHECK_THROWS_WITH_AS(parse_config("", "c.toml", {"run.generation=3"}), doctest::Contains("unknown key `run.generation`"),
                       ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("", "c.toml", {"generations=3"}), doctest::Contains("unknown key `generations` (did you mean `run.generations`?"),
                       ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("", "c.toml", {"run.generations"}), doctest::Contains("expected key=value"),
                       ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("", "c.toml", {"run.islands=many"}), doctest::Contains("must be an integer"),
                       ConfigError);
}

TEST_CASE("config: docs/evolution.md lists every key with its default") {
  rv::test::check_doc_section(std::filesystem::path(REVOLVEC_SOURCE_DIR) / "docs" / "evolution.md", "run-config-keys",
                              run_config_table().markdown(RunConfig{}));
}
