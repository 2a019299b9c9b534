// Simulated judges worth simulating: ties drawn with Davidson's model at
// the documented rates; each aspect ticked from that aspect's measured score,
// so the remarks about an aspect follow what the policy does about it; and
// those remarks reaching the LLM and changing the next program's component.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "evolution/feedback/feedback_provider.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "fake_llm_server.h"
#include "support.h"

using namespace rv::evo;
using rv::Rng;
using namespace rv::evo::test;
using nlohmann::json;

namespace {

// Two loop rewards that each care about one aspect only.
const char* kSmooth = "reward smooth for loop(action_list: float[4]) {\n    component steady = -std(action_list)\n}\n";
const char* kLane = "reward lane for loop(min_pos: float) {\n    component centred = -min_pos\n}\n";

// The component an aspect's remark asks for, as a fake model would add it.
const std::map<std::string, std::string> kFix{{"lane keeping", "    component lane_fix = -min_pos\n"},
                                              {"smooth steering", "    component steady_fix = -std(action_list)\n"},
                                              {"managing consistent speed", "    component speed_fix = -abs(speed - 9.75)\n"},
                                              {"corner handling", "    component corner_fix = -abs(angular_velocity_z)\n"}};

// The aspect a mutation prompt names first under "Needs improvement" (the
// most ticked), or "".
std::string worst_aspect(const std::string& prompt) {
  std::smatch m;
  static const std::regex needs(R"(Needs improvement: ([a-z ]+) \()");
  return std::regex_search(prompt, m, needs) ? m[1].str() : "";
}

// A model that reads the judges' remarks: initial requests get the two
// programs above; a mutation adds the component for the worst aspect.
ScriptStep remark_reader(const std::string& body, int& inits) {
  json messages = json::parse(body)["messages"];
  std::string prompt = messages.back()["content"].get<std::string>();
  if (prompt.find("Write a first reward program") != std::string::npos) {
    return reply(std::string("```rv\n") + (inits++ % 2 ? kLane : kSmooth) + "```");
  }
  std::string parent = prompt.find("reward smooth") != std::string::npos ? kSmooth : kLane;
  std::string fix = kFix.count(worst_aspect(prompt)) ? kFix.at(worst_aspect(prompt)) : "    component other = 0.0 * min_pos\n";
  std::string child = parent.substr(0, parent.rfind('}')) + fix + "}\n";
  child = std::regex_replace(child, std::regex(R"(for loop\(([^)]*)\))"),
                             "for loop(action_list: float[4], min_pos: float, speed: float, angular_velocity_z: float)");
  return reply("```rv\n" + child + "```");
}

RunConfig simulated_llm_config(const std::string& url, int generations, int comparisons) {
  RunConfig c = fake_llm_run_config(url, "loop", generations, 2);
  c.run.islands = 1;
  c.run.strategy = Strategy::MutationOnly;
  c.feedback.mode = FeedbackMode::Simulated;
  c.feedback.comparisons = comparisons;
  return c;
}

// How often each individual's aspect was ticked satisfactory, over all its comparisons.
std::map<int64_t, std::map<std::string, double>> satisfactory_share(RunDb& db) {
  std::map<int64_t, std::map<std::string, int>> good, total;
  for (const Comparison& c : comparisons(db)) {
    for (const auto& [id, ok, bad] : {std::tuple(c.left, c.left_satisfactory, c.left_needs_work),
                                      std::tuple(c.right, c.right_satisfactory, c.right_needs_work)}) {
      for (const std::string& a : ok) ++good[id][a], ++total[id][a];
      for (const std::string& a : bad) ++total[id][a];
    }
  }
  std::map<int64_t, std::map<std::string, double>> out;
  for (const auto& [id, per] : total) {
    for (const auto& [a, n] : per) out[id][a] = static_cast<double>(good[id][a]) / n;
  }
  return out;
}

}  // namespace

TEST_CASE("simulated judges: ties at Davidson's rates, and a clear winner almost always wins") {
  Rng rng(42);
  int n = 40000;
  std::map<Outcome, int> equal, none, clear;
  for (int k = 0; k < n; ++k) {
    ++equal[simulated_outcome(0.5, 0.5, 0.1, 0.5, rng)];
    ++none[simulated_outcome(0.5, 0.5, 0.1, 0.0, rng)];
    ++clear[simulated_outcome(0.9, 0.3, 0.1, 0.5, rng)];
  }
  CHECK(equal[Outcome::Tie] / double(n) == doctest::Approx(0.5 / 2.5).epsilon(0.05));
  CHECK(equal[Outcome::LeftWins] / double(n) == doctest::Approx(0.4).epsilon(0.05));
  CHECK(none[Outcome::Tie] == 0);
  CHECK(clear[Outcome::LeftWins] / double(n) > 0.95);
  CHECK(simulated_outcome(1e6, -1e6, 0.1, 0.5, rng) == Outcome::LeftWins);  // no overflow
}

TEST_CASE("simulated judges: the remarks about an aspect follow that aspect's measure") {
  FakeLlmServer server([inits = 0](const std::string& body) mutable { return remark_reader(body, inits); });
  RunConfig c = simulated_llm_config(server.base_url(), 1, 20);
  std::string dir = temp_dir("simulated_aspects");
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::map<std::string, int64_t> id;
  for (const Individual& i : db.all()) {
    json aspects = json::parse(i.result)["aspects"];
    REQUIRE(aspects.size() == 4);
    id[i.program.find("reward smooth") != std::string::npos ? "smooth" : "lane"] = i.id;
  }
  REQUIRE(id.size() == 2);
  auto score = [&](const std::string& who, const char* aspect) {
    return json::parse(db.find(id[who])->result)["aspects"][aspect].get<double>();
  };
  CHECK(score("smooth", "smooth steering") > score("lane", "smooth steering"));
  CHECK(score("lane", "lane keeping") > score("smooth", "lane keeping"));
  // Each aspect is ticked with probability logistic((score - 0.5) / aspect_noise)
  // of its measured score; over 40-odd judgements the share stays within
  // three standard deviations of that probability, whatever the trainings measured.
  auto share = satisfactory_share(db);
  for (const char* who : {"smooth", "lane"}) {
    for (const char* aspect : {"smooth steering", "lane keeping"}) {
      double p = 1.0 / (1.0 + std::exp(-(score(who, aspect) - 0.5) / c.feedback.aspect_noise));
      INFO(who, " ", aspect, " measured ", score(who, aspect));
      CHECK(std::abs(share[id[who]][aspect] - p) < 3 * std::sqrt(p * (1 - p) / 40) + 0.05);
    }
  }
  std::string smooth_feedback = db.find(id["smooth"])->feedback;
  std::string satisfactory = smooth_feedback.substr(smooth_feedback.find("Satisfactory:"));
  CHECK(satisfactory.substr(0, satisfactory.find('\n')).find("smooth steering") != std::string::npos);
}

TEST_CASE("simulated judges: their remarks reach the LLM and change the next program's component") {
  FakeLlmServer server([inits = 0](const std::string& body) mutable { return remark_reader(body, inits); });
  RunConfig c = simulated_llm_config(server.base_url(), 2, 20);
  std::string dir = temp_dir("simulated_remarks");
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  int children = 0;
  for (const Individual& child : db.generation(1)) {
    // A later child of the same parent may repeat the first (and is asked
    // again with another message): the first reply is the one that reads the remarks.
    if (child.status == Status::Invalid || child.operator_note != "checked on the first reply") continue;
    ++children;
    REQUIRE(child.parents.size() == 1);
    Individual parent = *db.find(child.parents[0]);
    std::string worst = worst_aspect(parent.feedback);
    CAPTURE(parent.feedback);
    REQUIRE(kFix.count(worst));
    // The mutation prompt carried this parent's remarks, and the child
    // gained the component for the aspect they rate worst.
    std::string fix = kFix.at(worst);
    CHECK_MESSAGE(child.program.find(fix.substr(4, fix.find('=') - 4)) != std::string::npos,
                  child.program << child.diagnostics << child.operator_note);
  }
  CHECK(children >= 1);
}
