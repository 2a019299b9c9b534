// A whole run in `human` mode: the loop (fake trainer, LLM operator against
// the fake LLM server) renders videos and opens a round per generation;
// scripted evaluators judge through the feedback server's HTTP API; the
// admin closes each round once every individual has its comparisons. The
// run finishes, fitness comes from the judgements, and the next
// generation's LLM prompts carry the judges' feedback.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "evolution/feedback/feedback_api.h"
#include "evolution/feedback/feedback_server.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/run/run_dir.h"
#include "feedback_support.h"
#include "tests/evolution/fake_llm_server.h"

using namespace rv::evo;
using namespace rv::evo::test;
using nlohmann::json;

namespace {

std::string program(int k) {
  return fmt::format("```rv\nreward keep_up_{} for pendulum(pole_angle: float, cart_position: float) {{\n"
                     "    let angle_temp = 0.{}\n    component upright = exp(-abs(pole_angle) / angle_temp)\n"
                     "    component centred = -0.0{} * abs(cart_position)\n}}\n```\n",
                     k, k + 1, k + 1);
}

httplib::Headers bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }

// One scripted evaluator's step: judge the pair on offer (the lower id wins,
// with an aspect ticked on each side). False when nothing was on offer.
bool judge_one(httplib::Client& c, const std::string& token, int& judged) {
  auto pair = c.Get("/api/pair", bearer(token));
  REQUIRE(pair);
  REQUIRE(pair->status == 200);
  json p = json::parse(pair->body);
  if (p["assignment"].is_null()) return false;
  auto video = c.Get(p["left"]["videos"][0].get<std::string>());
  CHECK(video->status == 200);
  CHECK(video->body.size() > 1000);  // a real rendered webm
  bool left_wins = p["left"]["id"].get<int64_t>() < p["right"]["id"].get<int64_t>();
  json good = {{"satisfactory", {"keeps the pole upright"}}}, bad = {{"needs_improvement", {"gentle, smooth pushes"}}};
  json body{{"assignment", p["assignment"]}, {"submission", fmt::format("{}-{}", token, judged)},
            {"outcome", left_wins ? "left" : "right"}};
  body["left"] = left_wins ? good : bad;
  body["right"] = left_wins ? bad : good;
  auto r = c.Post("/api/judgement", bearer(token), body.dump(), "application/json");
  CHECK(r->status == 200);
  ++judged;
  return true;
}

// Two generations of three, LLM operator against `llm`, human feedback
// with two comparisons per individual.
RunConfig human_config(const FakeLlmServer& llm) {
  RunConfig c = fake_llm_run_config(llm.base_url(), "pendulum", 2, 3);
  c.feedback.mode = FeedbackMode::Human;
  c.feedback.comparisons = 2;
  return c;
}

struct Judging {
  int judged = 0;  // judgements posted
  int closed = 0;  // rounds the admin closed
};

// The evaluators judge whatever is on offer; when nothing is, the admin
// closes the open round once it is complete. Until the loop is `done`, or
// bounded: 5 minutes at least, more with slow answers.
Judging judge_until_done(httplib::Client& client, const std::vector<Evaluator>& evs, const std::string& admin,
                         const std::atomic<bool>& done) {
  Judging j;
  for (int step = 0; step < 6000 && !done; ++step) {
    bool any = false;
    for (const Evaluator& e : evs) any = judge_one(client, e.token, j.judged) || any;
    if (any) continue;
    json st = json::parse(client.Get("/api/admin/status", bearer(admin))->body);
    if (!st["open_round"].is_null() && st["open_round"]["complete"].get<bool>()) {
      CHECK(client.Post("/api/admin/close", bearer(admin), "", "application/json")->status == 200);
      ++j.closed;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return j;
}

}  // namespace

TEST_CASE("human run: scripted evaluators judge every round through the API; the feedback reaches the LLM") {
  std::vector<ScriptStep> script;
  for (int k = 0; k < 8; ++k) script.push_back(reply(program(k)));
  FakeLlmServer llm(script);
  RunConfig c = human_config(llm);
  std::string dir = temp_dir("human_run");
  std::atomic<bool> done{false}, stop{false};
  LoopEnd end = LoopEnd::Stopped;
  std::thread loop([&] {
    end = evolve(c, dir, &stop);
    done = true;
  });
  for (int i = 0; i < 2000 && !std::filesystem::exists(RunDir(dir).db_path()); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  FeedbackServer server(dir);
  int port = server.bind("127.0.0.1", 0);
  std::thread serving([&] { server.listen(); });
  std::vector<Evaluator> evs;
  {
    RunDb db = RunDb::open(RunDir(dir).db_path());
    evs = invite_evaluators(db, 2);
  }
  std::string admin = server.api().admin().token;
  httplib::Client client("127.0.0.1", port);
  Judging judging = judge_until_done(client, evs, admin, done);
  stop = !done;  // gave up: end the loop instead of waiting for it forever
  loop.join();
  server.stop();
  serving.join();
  CHECK(end == LoopEnd::Finished);
  CHECK(judging.closed == 2);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::vector<Comparison> all = comparisons(db);
  CHECK(static_cast<int>(all.size()) == judging.judged);
  std::vector<Individual> g0 = db.generation(0);
  REQUIRE(g0.size() == 3);
  CHECK(*g0[0].fitness > *g0[2].fitness);  // the scripted judges prefer lower ids
  CHECK(g0[0].feedback.find("Satisfactory: keeps the pole upright") != std::string::npos);
  bool across = false;  // generation 1 met generation 0
  for (const Comparison& x : all) across = across || (x.round == 1 && (x.left <= g0[2].id || x.right <= g0[2].id));
  CHECK(across);
  std::vector<std::string> requests = llm.requests();
  REQUIRE(requests.size() >= 6);
  std::string later = json::parse(requests.back())["messages"].back()["content"].get<std::string>();
  CHECK(later.find("What the judges said: People compared videos") != std::string::npos);
  CHECK(later.find("keeps the pole upright") != std::string::npos);
}
