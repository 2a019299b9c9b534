// `revolvec evolve` with the LLM operator against a local fake server, one
// run per way a real endpoint goes wrong: a wrong key (401), a model the
// key may not use (403), a model that does not exist (404), an unreachable
// host, a refused parameter, a reply cut off at the token limit, a reply
// that only echoes its parent, a program the run already has, a server
// without `usage`, a Retry-After date, and a connection closed mid-reply.
// Each checks the exit code, the message, the database rows and that no
// training started for a wasted proposal. Then the proposals of a
// generation in parallel, a run's cost in `runs show`, Eureka's loop, and
// `llm ping` against each recorded server shape.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <thread>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "fake_llm_server.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string program(const std::string& name, const std::string& body = "exp(-abs(pole_angle) / angle_temp)") {
  return "reward " + name + " for pendulum(pole_angle: float, cart_position: float) {\n"
         "    let angle_temp = 0.1\n    component upright = " + body + "\n"
         "    component centre = -abs(cart_position)\n}\n";
}
std::string fenced(const std::string& p) { return "Reasoning first.\n```rv\n" + p + "```\n"; }

// A different program for every k, so no reply repeats another.
std::string good(int k) { return fenced(program("p" + std::to_string(k), fmt::format("exp(-abs(pole_angle) / {}.5)", k))); }

std::vector<ScriptStep> goods(int from, int n) {
  std::vector<ScriptStep> out;
  for (int k = from; k < from + n; ++k) out.push_back(reply(good(k)));
  return out;
}

std::string config_text(const std::string& url, int generations, int individuals, const std::string& more = "") {
  std::string trainer;
  for (const std::string& a : fake_trainer_command()) trainer += (trainer.empty() ? "" : ", ") + json(a).dump();
  return fmt::format(R"([run]
env = "pendulum"
seed = 3
generations = {}
individuals = {}
islands = 2
[operator]
kind = "llm"
[llm]
base_url = "{}"
model = "fake"
api_key_env = ""
retries = 2
backoff_seconds = 0.01
backoff_max_seconds = 0.05
timeout_seconds = 5
{}
[training]
command = [{}]
steps = 1000
slots = 2
timeout_seconds = 60
)", generations, individuals, url, more, trainer);
}

struct Run {
  std::string dir;
  CommandOutput out;
  std::vector<Individual> individuals;
  std::vector<LlmCallRecord> calls;
  std::vector<std::string> events;  // "kind: message"
  std::string adaptations;

  int count(Status s) const {
    int n = 0;
    for (const Individual& i : individuals) n += i.status == s;
    return n;
  }
  // Training directories on disk: one per trained proposal, none for the wasted ones.
  int trainings() const {
    int n = 0;
    for (const Individual& i : individuals) {
      bool trained = fs::exists(RunDir(dir).training_dir(i.id, 1));
      if (i.status == Status::Invalid) CHECK_MESSAGE(!trained, "invalid individual " << i.id << " was trained");
      n += trained;
    }
    return n;
  }
};

std::vector<LlmCallRecord> all_calls(RunDb& db) {
  std::vector<LlmCallRecord> out;
  Statement s = db.db().prepare("SELECT DISTINCT generation, slot, attempt FROM llm_calls ORDER BY id");
  while (s.step()) {
    for (LlmCallRecord& c : db.llm_calls(static_cast<int>(s.integer(0)), static_cast<int>(s.integer(1)),
                                         static_cast<int>(s.integer(2)))) {
      out.push_back(std::move(c));
    }
  }
  return out;
}

Run evolve_cli(const std::string& name, const std::string& config, const std::vector<std::string>& extra = {}) {
  Run r;
  r.dir = temp_dir("llm_run_" + name);
  std::string path = r.dir + "/config.toml.in";
  std::ofstream(path) << config;
  std::vector<std::string> argv{revolvec_binary(), "evolve", path, "--run-dir", r.dir + "/run", "--plain"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  r.out = run_command(argv);
  r.dir += "/run";
  if (!fs::exists(RunDir(r.dir).db_path())) return r;
  RunDb db = RunDb::open(RunDir(r.dir).db_path());
  r.individuals = db.all();
  r.calls = all_calls(db);
  Statement e = db.db().prepare("SELECT kind, message FROM events ORDER BY id");
  while (e.step()) r.events.push_back(e.text(0) + ": " + e.text(1));
  r.adaptations = db.meta("llm_adaptations");
  return r;
}

std::string temp_dir_path(const std::string& name) { return (fs::path(TEST_TMP_DIR) / name).string(); }

std::vector<Individual> individuals_of(const std::string& dir) { return RunDb::open(RunDir(dir).db_path()).all(); }

bool has_event(const Run& r, const std::string& prefix) {
  for (const std::string& e : r.events) {
    if (e.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("llm run: a wrong key, a model without access, or an unknown model stop the run at once") {
  struct Case {
    std::string fixture, key;
    int status;
    std::string says, hint;
  };
  for (const Case& k : {Case{"openai", "401", 401, "Incorrect API key provided", "does not accept the key"},
                        Case{"openai", "403", 403, "does not have access to model", "may not use this model"},
                        Case{"ollama", "404", 404, "not found, try pulling it first", "check llm.model"}}) {
    CAPTURE(k.status);
    FakeLlmServer server({fixture_error(load_fixture(k.fixture), k.key, k.status)});
    Run r = evolve_cli("fatal_" + k.key, config_text(server.base_url(), 2, 4));
    CHECK(r.out.exit_code == 4);
    CHECK(r.out.output.find(fmt::format("the LLM endpoint {}/chat/completions answered HTTP {}", server.base_url(),
                                        k.status)) != std::string::npos);
    CHECK(r.out.output.find(k.says) != std::string::npos);
    CHECK(r.out.output.find(k.hint) != std::string::npos);
    CHECK(r.out.output.find("--resume") != std::string::npos);
    CHECK(r.out.output.find("finished") == std::string::npos);
    CHECK(server.requests().size() == 1);  // one call, not 36
    CHECK(r.individuals.empty());          // nothing recorded against the slot: a resume proposes it afresh
    REQUIRE(r.calls.size() == 1);
    CHECK(r.calls[0].http_status == k.status);
    CHECK(has_event(r, "llm-failed: the LLM endpoint"));
    CHECK(r.trainings() == 0);
  }
}

TEST_CASE("llm run: after the fix, the stopped run resumes and finishes") {
  FakeLlmServer bad({fixture_error(load_fixture("openai"), "401", 401)});
  Run r = evolve_cli("resume_after_401", config_text(bad.base_url(), 1, 2));
  REQUIRE(r.out.exit_code == 4);
  FakeLlmServer fixed(goods(0, 2));
  CommandOutput again = run_command({revolvec_binary(), "evolve", "--resume", r.dir, "--plain", "--set",
                                     "llm.base_url=" + fixed.base_url()});
  CHECK_MESSAGE(again.exit_code == 0, again.output);
  RunDb db = RunDb::open(RunDir(r.dir).db_path());
  CHECK(db.all().size() == 2);
  for (const Individual& i : db.all()) CHECK(i.attempt == 0);
}

TEST_CASE("llm run: an unreachable host stops the run after the retries") {
  Run r = evolve_cli("unreachable", config_text("http://127.0.0.1:9/v1", 2, 4));
  CHECK(r.out.exit_code == 4);
  CHECK(r.out.output.find("cannot reach the endpoint") != std::string::npos);
  CHECK(r.out.output.find("check llm.base_url") != std::string::npos);
  CHECK(r.calls.size() == 3);  // the first request and its two retries
  CHECK(r.individuals.empty());
}

TEST_CASE("llm run: a refused parameter is left out, warned about, and kept for the run") {
  std::vector<ScriptStep> script{fixture_error(load_fixture("openai"), "400_temperature", 400)};
  for (ScriptStep& s : goods(0, 2)) script.push_back(s);
  FakeLlmServer server(script);
  Run r = evolve_cli("adapted", config_text(server.base_url(), 1, 2, "temperature = 0.7"));
  CHECK_MESSAGE(r.out.exit_code == 0, r.out.output);
  CHECK(r.out.output.find("warning: " + server.base_url() + "/chat/completions refused a parameter; left out "
                          "`temperature` for the rest of the run") != std::string::npos);
  CHECK(json::parse(r.adaptations)["dropped"] == json::array({"temperature"}));
  CHECK(has_event(r, "llm-adapted: left out `temperature`"));
  std::vector<std::string> req = server.requests();
  REQUIRE(req.size() == 3);
  CHECK(json::parse(req[0]).contains("temperature"));
  CHECK(!json::parse(req[1]).contains("temperature"));
  CHECK(!json::parse(req[2]).contains("temperature"));
  CHECK(r.count(Status::Rated) == 2);
  CHECK(r.trainings() == 2);
}

TEST_CASE("llm run: a reply cut off at the token limit is repaired with more room, not trained") {
  std::vector<ScriptStep> script{reply("Let me first explain everything in great detail. ```rv\nreward p for", "length")};
  for (ScriptStep& s : goods(0, 2)) script.push_back(s);
  FakeLlmServer server(script);
  Run r = evolve_cli("truncated", config_text(server.base_url(), 1, 2, "max_tokens = 500"));
  CHECK_MESSAGE(r.out.exit_code == 0, r.out.output);
  REQUIRE(r.individuals.size() == 2);
  CHECK(r.individuals[0].repair_rounds == 1);
  CHECK(r.calls[0].finish_reason == "length");
  CHECK(json::parse(server.requests()[1])["max_tokens"] == 1000);
  CHECK(r.trainings() == 2);
}

TEST_CASE("llm run: a child that only echoes its parent is never trained") {
  std::vector<ScriptStep> script = goods(0, 1);  // generation 0: one individual
  for (int k = 0; k < 3; ++k) script.push_back(reply("Unchanged:\n```rv\n# same\n" + program("p0", "exp(-abs(pole_angle) / 0.5)") + "```"));
  for (ScriptStep& s : goods(1, 1)) script.push_back(s);
  FakeLlmServer server(script);
  Run r = evolve_cli("echo", config_text(server.base_url(), 2, 1, "repair_rounds = 2"));
  CHECK_MESSAGE(r.out.exit_code == 0, r.out.output);
  REQUIRE(r.individuals.size() == 3);
  CHECK(r.individuals[1].status == Status::Invalid);
  CHECK(r.individuals[1].diagnostics.find("a copy of a program you were given") != std::string::npos);
  CHECK(r.individuals[2].op == "llm:mutation");
  CHECK(r.individuals[2].status == Status::Rated);
  CHECK(r.trainings() == 2);
}

TEST_CASE("llm run: a program the run already has is asked for again and counted in runs show") {
  FakeLlmServer server([](const std::string& body) {
    std::string last = json::parse(body)["messages"].back()["content"].get<std::string>();
    return reply(last.find("is the same as individual") != std::string::npos ? good(2) : good(1));
  });
  Run r = evolve_cli("duplicate", config_text(server.base_url(), 1, 2));
  CHECK_MESSAGE(r.out.exit_code == 0, r.out.output);
  REQUIRE(r.individuals.size() == 2);
  CHECK(r.individuals[0].duplicates == 0);
  CHECK(r.individuals[1].duplicates == 1);
  CHECK(r.individuals[1].program != r.individuals[0].program);
  CHECK(r.trainings() == 2);
  CommandOutput show = run_command({revolvec_binary(), "runs", "show", r.dir});
  CHECK(show.output.find("1 reply repeated a program of the run") != std::string::npos);
}

TEST_CASE("llm run: a server without usage, a Retry-After date and a connection closed mid-reply") {
  json ollama = load_fixture("ollama");
  std::vector<ScriptStep> script;
  ScriptStep limited = http_error(429);
  std::time_t t = std::time(nullptr) + 1;
  char date[64];
  std::strftime(date, sizeof date, "%a, %d %b %Y %H:%M:%S GMT", std::gmtime(&t));
  limited.headers = {{"Retry-After", date}};
  script.push_back(limited);
  ScriptStep cut = fixture_reply(ollama, good(0), "stop", "completion_without_usage");
  cut.cut_after = 60;
  script.push_back(cut);
  for (int k = 0; k < 2; ++k) script.push_back(fixture_reply(ollama, good(k), "stop", "completion_without_usage"));
  FakeLlmServer server(script);
  Run r = evolve_cli("flaky_server", config_text(server.base_url(), 1, 2, "price_per_million_input = 1.0"));
  CHECK_MESSAGE(r.out.exit_code == 0, r.out.output);
  REQUIRE(r.calls.size() == 4);
  CHECK(r.calls[0].http_status == 429);
  CHECK(r.calls[1].http_status == 0);
  CHECK(r.calls[1].error.find("closed before the whole reply arrived") != std::string::npos);
  CHECK(r.calls[2].estimated);
  CHECK(r.calls[2].prompt_tokens > 100);
  CHECK(r.calls[3].estimated);
  CHECK(r.trainings() == 2);
  CommandOutput show = run_command({revolvec_binary(), "runs", "show", r.dir});
  CHECK(show.output.find("estimated") != std::string::npos);
}

TEST_CASE("llm run: a generation's proposals are requested in parallel, the call cap still exact") {
  std::vector<ScriptStep> script = goods(0, 6);
  for (ScriptStep& s : script) s.delay_ms = 300;
  FakeLlmServer server(script);
  Run r = evolve_cli("parallel", config_text(server.base_url(), 1, 6, "concurrency = 3"));
  CHECK_MESSAGE(r.out.exit_code == 0, r.out.output);
  CHECK(server.max_in_flight() >= 2);
  CHECK(server.max_in_flight() <= 3);
  CHECK(r.count(Status::Rated) == 6);
  FakeLlmServer capped(goods(10, 6));
  Run c = evolve_cli("parallel_cap", config_text(capped.base_url(), 1, 6, "concurrency = 4\nmax_calls = 3"));
  CHECK(c.out.exit_code == 3);
  CHECK(c.calls.size() == 3);
  CHECK(capped.requests().size() == 3);
  CHECK(c.out.output.find("llm.max_calls is 3") != std::string::npos);
}

TEST_CASE("llm run: the cost of every call, per generation and per run, in runs show") {
  FakeLlmServer server(goods(0, 4));
  Run r = evolve_cli("cost", config_text(server.base_url(), 2, 2,
                                         "price_per_million_input = 2.5\nprice_per_million_output = 10.0"));
  REQUIRE_MESSAGE(r.out.exit_code == 0, r.out.output);
  double one = (100 * 2.5 + 20 * 10.0) / 1e6;
  for (const LlmCallRecord& c : r.calls) CHECK(c.cost == doctest::Approx(one));
  for (const Individual& i : r.individuals) CHECK(i.llm_cost == doctest::Approx(one));
  CommandOutput show = run_command({revolvec_binary(), "runs", "show", r.dir});
  CHECK(show.output.find(fmt::format("{:.6f}", 2 * one)) != std::string::npos);  // a generation
  CHECK(show.output.find(fmt::format("{:.6f}", 4 * one)) != std::string::npos);  // the run
  CommandOutput calls = run_command({revolvec_binary(), "runs", "calls", r.dir});
  CHECK(calls.exit_code == 0);
  CHECK(calls.output.find(fmt::format("{:.6f}", one)) != std::string::npos);
  CommandOutput as_json = run_command({revolvec_binary(), "runs", "show", r.dir, "--json"});
  CHECK(json::parse(as_json.output)["llm"]["cost"].get<double>() == doctest::Approx(4 * one));
}

TEST_CASE("llm run: eureka samples whole programs by reflection on the best, not REvolve's mutation") {
  FakeLlmServer server(goods(0, 6));
  Run r = evolve_cli("eureka", config_text(server.base_url(), 3, 2) + "\n[feedback]\nmode = \"auto\"\n",
                     {"--set", "run.strategy=eureka"});
  REQUIRE_MESSAGE(r.out.exit_code == 0, r.out.output);
  std::vector<std::string> req = server.requests();
  REQUIRE(req.size() == 6);
  for (std::size_t k = 2; k < req.size(); ++k) {
    json messages = json::parse(req[k])["messages"];
    REQUIRE(messages.size() == 4);
    CHECK(messages[2]["role"] == "assistant");
    CHECK(messages[3]["content"].get<std::string>().find("the whole new program") != std::string::npos);
    CHECK(messages[3]["content"].get<std::string>().find("changing one component") == std::string::npos);
  }
  for (const Individual& i : r.individuals) {
    if (i.generation > 0) CHECK(i.op == "llm:reflection");
  }
}

TEST_CASE("llm ping: each recorded server shape is reported, and a wrong key says what to fix") {
  struct Case {
    std::string fixture, which, kind, usage;
  };
  for (const Case& k : {Case{"openai", "completion", "OpenAI-style hosted API", "from the server's usage"},
                        Case{"vllm", "completion", "vLLM", "from the server's usage"},
                        Case{"llamacpp", "completion", "llama.cpp", "from the server's usage"},
                        Case{"ollama", "completion", "Ollama", "from the server's usage"},
                        Case{"ollama", "completion_without_usage", "Ollama", "estimated"}}) {
    CAPTURE(k.fixture);
    FakeLlmServer server({fixture_reply(load_fixture(k.fixture), "ready", "stop", k.which)});
    CommandOutput out = run_command({revolvec_binary(), "llm", "ping", "--set", "llm.base_url=" + server.base_url(),
                                     "--set", "llm.model=qwen2.5-coder:14b", "--set", "llm.api_key_env="});
    CHECK_MESSAGE(out.exit_code == 0, out.output);
    CHECK(out.output.find("ok: this endpoint and configuration work") != std::string::npos);
    CHECK(out.output.find("looks like " + (k.kind == "OpenAI-style hosted API" ? "an " + k.kind : k.kind)) !=
          std::string::npos);
    CHECK(out.output.find(k.usage) != std::string::npos);
    CHECK(out.output.find("reply: \"ready\"") != std::string::npos);
    CHECK(out.output.find("family other") != std::string::npos);
  }
  FakeLlmServer wrong({fixture_error(load_fixture("openai"), "401", 401)});
  CommandOutput out = run_command({revolvec_binary(), "llm", "ping", "--set", "llm.base_url=" + wrong.base_url(),
                                   "--set", "llm.model=gpt-4o", "--set", "llm.api_key_env=MY_KEY"},
                                  {"MY_KEY=sk-wrong"});
  CHECK(out.exit_code == 1);
  CHECK(out.output.find("HTTP 401") != std::string::npos);
  CHECK(out.output.find("check $MY_KEY") != std::string::npos);
  CHECK(out.output.find("family openai-chat") != std::string::npos);
  CommandOutput no_model = run_command({revolvec_binary(), "llm", "ping"});
  CHECK(no_model.exit_code == 2);
  CHECK(no_model.output.find("llm.model is not set") != std::string::npos);
}

TEST_CASE("llm run: Ctrl-C abandons a request in flight instead of waiting for a slow model") {
  FakeLlmServer server({never(8000), never(8000)});
  RunConfig c = fake_llm_run_config(server.base_url(), "pendulum", 1, 2);
  c.llm.timeout_seconds = 30;
  c.llm.concurrency = 2;
  std::atomic<bool> stop{false};
  std::thread press([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
  });
  auto start = std::chrono::steady_clock::now();
  LoopEnd end = evolve(c, temp_dir("llm_interrupt"), &stop);
  double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  press.join();
  CHECK(end == LoopEnd::Stopped);
  CHECK(took < 3.0);
  CHECK(individuals_of(temp_dir_path("llm_interrupt")).empty());
}
