// The feedback server over HTTP (in-process, 127.0.0.1, a free port):
// tokens, malformed requests, media paths, body limits, the pages, and 20
// evaluators judging at once.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <httplib.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "evolution/feedback/feedback_api.h"
#include "evolution/feedback/feedback_server.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/run/run_dir.h"
#include "feedback_support.h"

using namespace rv::evo;
using namespace rv::evo::test;
using nlohmann::json;

namespace {

// A server on its own thread for the length of a test.
struct Running {
  explicit Running(const std::string& dir) : server(dir) {
    port = server.bind("127.0.0.1", 0);
    thread = std::thread([this] { server.listen(); });
  }
  ~Running() {
    server.stop();
    thread.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(30, 0);
    return c;
  }
  FeedbackServer server;
  int port = 0;
  std::thread thread;
};

httplib::Headers bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }

json body_of(const httplib::Result& r) { return json::parse(r->body); }

std::string judgement(int64_t assignment, const std::string& submission, const std::string& outcome = "left") {
  return json{{"assignment", assignment}, {"submission", submission}, {"outcome", outcome},
              {"left", {{"satisfactory", {"keeps the pole upright"}}, {"needs_improvement", json::array()}}},
              {"right", {{"needs_improvement", {"gentle, smooth pushes"}}}}}
      .dump();
}

// A fresh evaluator's token for the run in `dir` (the database is closed
// again before the server opens it).
std::string invite_one(const std::string& dir) {
  RunDb db = RunDb::open(RunDir(dir).db_path());
  return invite_evaluators(db, 1)[0].token;
}

}  // namespace

TEST_CASE("server: no token or a wrong one is 403, everywhere") {
  TestRun run = make_test_run("server_tokens", 3, 2);
  std::string judge = invite_one(run.dir);
  Running s(run.dir);
  std::string admin = s.server.api().admin().token;
  httplib::Client c = s.client();
  CHECK(c.Get("/api/pair")->status == 403);
  CHECK(c.Get("/api/pair", bearer("0123456789abcdef0123456789abcdef"))->status == 403);
  CHECK(c.Post("/api/judgement", judgement(1, "a"), "application/json")->status == 403);
  CHECK(c.Get("/judge")->status == 403);
  CHECK(c.Get("/judge?token=nope")->status == 403);
  CHECK(c.Get("/admin?token=" + judge)->status == 403);  // a judge is not the admin
  CHECK(c.Get("/api/admin/status", bearer(judge))->status == 403);
  CHECK(c.Post("/api/admin/close", bearer(judge), "", "application/json")->status == 403);
  CHECK(c.Get(fmt::format("/media/{}/video_0.webm", run.ids[0]))->status == 403);
  CHECK(c.Get("/judge?token=" + judge)->status == 200);
  CHECK(c.Get("/admin?token=" + admin)->status == 200);
  CHECK(c.Get("/api/pair?token=" + judge)->status == 200);
  CHECK(c.Get("/api/admin/status", bearer(admin))->status == 200);
}

TEST_CASE("server: malformed JSON, wrong types and unknown ids are 400; nothing is stored") {
  TestRun run = make_test_run("server_bad", 3, 2);
  std::string token = invite_one(run.dir);
  Running s(run.dir);
  httplib::Client c = s.client();
  int64_t a = body_of(c.Get("/api/pair", bearer(token)))["assignment"].get<int64_t>();
  for (const std::string& bad :
       {std::string("{not json"), std::string("[1, 2]"), std::string(""), std::string("{\"assignment\": \"1\"}"),
        json{{"assignment", a}, {"outcome", "left"}}.dump(), json{{"assignment", a}, {"submission", "s"}}.dump(),
        json{{"assignment", a}, {"submission", "s"}, {"outcome", "up"}}.dump(), judgement(a + 1000, "s"),
        json{{"assignment", a}, {"submission", "s"}, {"outcome", "tie"}, {"left", {{"satisfactory", {"flying"}}}}}.dump(),
        json{{"assignment", a}, {"submission", "s"}, {"outcome", "tie"}, {"left", "good"}}.dump()}) {
    auto r = c.Post("/api/judgement", bearer(token), bad, "application/json");
    CHECK_MESSAGE(r->status == 400, bad);
    CHECK(body_of(r).contains("error"));
  }
  RunDb db = RunDb::open(RunDir(run.dir).db_path());
  CHECK(comparisons(db).empty());
  auto ok = c.Post("/api/judgement", bearer(token), judgement(a, "s"), "application/json");
  CHECK(ok->status == 200);
  CHECK(body_of(ok)["duplicate"] == false);
  CHECK(body_of(c.Post("/api/judgement", bearer(token), judgement(a, "s"), "application/json"))["duplicate"] == true);
  CHECK(c.Post("/api/judgement", bearer(token), judgement(a, "t", "tie"), "application/json")->status == 409);
  CHECK(comparisons(db).size() == 1);
}

TEST_CASE("server: media paths outside the videos are 404; the videos are served") {
  TestRun run = make_test_run("server_media", 2, 1);
  std::string token = invite_one(run.dir);
  Running s(run.dir);
  httplib::Client c = s.client();
  std::string id = std::to_string(run.ids[0]);
  auto ok = c.Get("/media/" + id + "/video_0.webm", bearer(token));
  CHECK(ok->status == 200);
  CHECK(ok->body.find("not really a video") == 0);
  CHECK(ok->get_header_value("Content-Type") == "video/webm");
  httplib::Headers range = bearer(token);
  range.emplace("Range", "bytes=4-9");  // what a <video> element asks for when it seeks
  auto part = c.Get("/media/" + id + "/video_0.webm", range);
  CHECK(part->status == 206);
  CHECK(part->body == "really");
  for (const std::string& path : std::vector<std::string>{"/media/../run.db", "/media/" + id + "/../../run.db", "/media/" + id + "/%2e%2e%2f%2e%2e%2frun.db",
        "/media/..%2f..%2frun.db/video_0.webm", "/media/" + id + "/program.rv", "/media/" + id + "/video_7.webm",
        "/media/99999/video_0.webm", "/media/" + id + "/video_0.webm/..", "/static/../run.db", "/media/%2e%2e/run.db",
        "/static/judge.html", "/nothing"}) {
    CHECK_MESSAGE(c.Get(path, bearer(token))->status == 404, path);
  }
  CHECK(c.Get("/static/judge.js")->status == 200);
  CHECK(c.Get("/static/style.css")->get_header_value("Content-Type").find("text/css") == 0);
}

TEST_CASE("server: a body over 64 KiB is 413") {
  TestRun run = make_test_run("server_big", 2, 1);
  std::string token = invite_one(run.dir);
  Running s(run.dir);
  httplib::Client c = s.client();
  std::string big = "{\"submission\": \"" + std::string(100 * 1024, 'x') + "\"}";
  auto r = c.Post("/api/judgement", bearer(token), big, "application/json");
  REQUIRE(r);
  CHECK(r->status == 413);
  RunDb db = RunDb::open(RunDir(run.dir).db_path());
  CHECK(comparisons(db).empty());
}

TEST_CASE("server: 20 evaluators x 50 judgements at once, each stored exactly once (every form sent twice)") {
  constexpr int kEvaluators = 20, kEach = 50;
  TestRun run = make_test_run("server_concurrent", 11, 1000);  // 55 pairs: enough for 50 distinct each
  std::vector<Evaluator> evs;
  {
    RunDb db = RunDb::open(RunDir(run.dir).db_path());
    evs = invite_evaluators(db, kEvaluators);
  }
  Running s(run.dir);
  std::atomic<int> stored{0}, duplicates{0}, failures{0};
  std::vector<std::thread> threads;
  for (const Evaluator& e : evs) {
    threads.emplace_back([&, e] {
      httplib::Client c = s.client();
      for (int k = 0; k < kEach; ++k) {
        auto pair = c.Get("/api/pair", bearer(e.token));
        if (!pair || pair->status != 200 || body_of(pair)["assignment"].is_null()) {
          ++failures;
          return;
        }
        std::string form = judgement(body_of(pair)["assignment"].get<int64_t>(), "form-" + std::to_string(k),
                                     k % 3 == 0 ? "left" : k % 3 == 1 ? "right" : "tie");
        for (int twice = 0; twice < 2; ++twice) {
          auto r = c.Post("/api/judgement", bearer(e.token), form, "application/json");
          if (!r || r->status != 200) ++failures;
          else (body_of(r)["duplicate"].get<bool>() ? duplicates : stored) += 1;
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  CHECK(failures == 0);
  CHECK(stored == kEvaluators * kEach);
  CHECK(duplicates == kEvaluators * kEach);
  RunDb db = RunDb::open(RunDir(run.dir).db_path());
  std::vector<Comparison> all = comparisons(db);
  CHECK(all.size() == kEvaluators * kEach);
  std::set<std::string> forms;
  std::map<std::string, std::set<std::pair<int64_t, int64_t>>> pairs;
  for (const Comparison& c : all) {
    forms.insert(c.submission);
    CHECK(pairs[c.evaluator].insert({std::min(c.left, c.right), std::max(c.left, c.right)}).second);
  }
  CHECK(forms.size() == all.size());
}

TEST_CASE("server: the admin closes the round with the run's rating method") {
  TestRun run = make_test_run("server_close", 3, 1, RatingMethod::BradleyTerry);
  std::string token = invite_one(run.dir);
  Running s(run.dir);
  std::string admin = s.server.api().admin().token;
  httplib::Client c = s.client();
  for (int k = 0; k < 2; ++k) {
    int64_t a = body_of(c.Get("/api/pair", bearer(token)))["assignment"].get<int64_t>();
    CHECK(c.Post("/api/judgement", bearer(token), judgement(a, "f" + std::to_string(k)), "application/json")->status == 200);
  }
  json st = body_of(c.Get("/api/admin/status", bearer(admin)));
  CHECK(st["open_round"]["generation"] == 0);
  CHECK(st["rating"] == "bradley-terry");
  CHECK(st["ratings"].size() == 3);
  auto closed = c.Post("/api/admin/close", bearer(admin), "", "application/json");
  CHECK(closed->status == 200);
  CHECK(c.Post("/api/admin/close", bearer(admin), "", "application/json")->status == 409);
  RunDb db = RunDb::open(RunDir(run.dir).db_path());
  CHECK(feedback_round(db, 0)->status == "closed");
  CHECK(round_ratings(db, 0).size() == 3);
  CHECK(body_of(c.Get("/api/pair", bearer(token)))["assignment"].is_null());
}

TEST_CASE("server: a restarted server shows the same pair again and has lost no judgement") {
  TestRun run = make_test_run("server_restart", 4, 2);
  std::string token = invite_one(run.dir);
  int64_t pending = 0, a = 0;
  {
    Running s(run.dir);
    httplib::Client c = s.client();
    a = body_of(c.Get("/api/pair", bearer(token)))["assignment"].get<int64_t>();
    CHECK(c.Post("/api/judgement", bearer(token), judgement(a, "before"), "application/json")->status == 200);
    pending = body_of(c.Get("/api/pair", bearer(token)))["assignment"].get<int64_t>();
  }
  Running again(run.dir);
  httplib::Client c = again.client();
  CHECK(body_of(c.Get("/api/pair", bearer(token)))["assignment"].get<int64_t>() == pending);
  CHECK(body_of(c.Post("/api/judgement", bearer(token), judgement(a, "before"), "application/json"))["duplicate"] == true);
  CHECK(c.Post("/api/judgement", bearer(token), judgement(pending, "after"), "application/json")->status == 200);
  RunDb db = RunDb::open(RunDir(run.dir).db_path());
  CHECK(comparisons(db).size() == 2);
}
