// The data `revolvec report` is built from (evolution/report/): a small run
// of the fake trainer read back through the run store, its JSON, the
// lineage graph, the page's self-containment, and each kind of bad input
// (not a run, an older or newer schema, a missing training folder, a video
// that is not there, a rated mode with nothing rated).
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "evolution/report/compare_model.h"
#include "evolution/report/lineage_graph.h"
#include "evolution/report/report_json.h"
#include "evolution/report/report_model.h"
#include "evolution/report/report_page.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "tests/evolution/support.h"

using namespace rv::evo;
using namespace rv::evo::test;
namespace fs = std::filesystem;

namespace {

// One auto-mode run of 3 generations of 4, made once for the cases that only read it.
const std::string& auto_run() {
  static const std::string dir = [] {
    std::string d = temp_dir("report_auto");
    RunConfig c = fake_run_config("loop", 3, 4);
    c.run.islands = 2;
    REQUIRE(evolve(c, d) == LoopEnd::Finished);
    return d;
  }();
  return dir;
}

bool contains(const std::vector<std::string>& gaps, const std::string& part) {
  for (const std::string& g : gaps) {
    if (g.find(part) != std::string::npos) return true;
  }
  return false;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("report model: generations, best so far, steps and the best individual of a run") {
  RunReport r = read_report(auto_run());
  REQUIRE(r.generations.size() == 3);
  REQUIRE(r.individuals.size() == 12);
  CHECK(r.overview.state == "finished");
  CHECK(r.overview.task == "loop");
  CHECK(r.overview.op == "offline");
  CHECK(r.overview.feedback == "auto");
  CHECK(r.overview.trained == 12);
  CHECK(r.overview.environment_steps == 12 * 1000);
  CHECK(r.gaps.empty());
  CHECK(r.ratings.empty());
  double best = -1e300;
  for (const ReportIndividual& i : r.individuals) {
    if (i.ind.fitness && *i.ind.fitness > best) best = *i.ind.fitness;
  }
  REQUIRE(r.overview.best_fitness);
  CHECK(*r.overview.best_fitness == best);
  std::optional<double> before;
  int64_t steps = 0;
  for (const GenerationReport& g : r.generations) {
    REQUIRE(g.overall.best_so_far);
    CHECK(g.overall.best <= g.overall.best_so_far);
    if (before) CHECK(*g.overall.best_so_far >= *before);
    before = g.overall.best_so_far;
    steps += 4 * 1000;
    CHECK(g.overall.cumulative_steps == steps);
    CHECK(g.phase == "done");
    CHECK(!g.islands.empty());
  }
  CHECK(*r.generations.back().overall.best_so_far == best);
}

TEST_CASE("report model: fitness seeds and the final re-evaluation, counted and shown, the best named by it") {
  std::string d = temp_dir("report_seeds");
  RunConfig c = fake_run_config("loop", 2, 3);
  c.training.command.push_back("--seed-noise");
  c.training.command.push_back("0.2");
  c.training.seeds_per_individual = 2;
  c.run.final_top_k = 2;
  c.run.final_evaluation_seeds = 3;
  REQUIRE(evolve(c, d) == LoopEnd::Finished);
  RunReport r = read_report(d);
  CHECK(r.overview.evaluation_trainings == 6 + 2 * 3);  // one further seed each, then 2 x 3 fresh
  CHECK(r.overview.trainings == 6 + 6 + 6);
  CHECK(r.overview.environment_steps == 18 * 1000);
  for (const ReportIndividual& i : r.individuals) CHECK(i.seed_fitness.size() == 2);
  REQUIRE(r.final_evaluation);
  CHECK(r.final_evaluation->complete);
  REQUIRE(r.overview.best);
  CHECK(*r.overview.best == r.final_evaluation->best);  // as `runs best` names it
  nlohmann::json j = to_json(r);
  CHECK(j["final_evaluation"]["individuals"].size() == 2);
  CHECK(j["individuals"][0]["seed_fitness"].size() == 2);
}

TEST_CASE("report model: each individual carries its diffs, statistics and curve") {
  RunReport r = read_report(auto_run());
  for (const ReportIndividual& i : r.individuals) {
    CAPTURE(i.ind.id);
    CHECK(i.diffs.size() == i.ind.parents.size());
    for (const ParentDiff& d : i.diffs) CHECK(d.text.find(fmt::format("--- #{} (", d.parent)) == 0);
    CHECK(!i.stat_steps.empty());
    CHECK(!i.stat_means.empty());
    for (const Series& s : i.stat_means) CHECK(s.values.size() == i.stat_steps.size());
    CHECK(!i.curve_steps.empty());
    CHECK(i.steps == 1000);
    CHECK(i.gaps.empty());
  }
}

TEST_CASE("report JSON and page: numbers as the model has them, one offline file") {
  RunReport r = read_report(auto_run());
  nlohmann::json j = to_json(r);
  CHECK(j["generations"].size() == 3);
  CHECK(j["individuals"].size() == 12);
  CHECK(j["overview"]["best"] == *r.overview.best);
  CHECK(j["individuals"][0]["program"] == r.individuals[0].ind.program);
  CHECK(script_safe_json("{\"a\": \"</script>\"}") == "{\"a\": \"\\u003c/script>\"}");
  LineageSvg svg = lineage_svg(r);
  PageOptions o{"", "", svg.svg, svg.error};
  std::string page = report_page(r, o);
  CHECK(page.find("<script src") == std::string::npos);
  CHECK(page.find("<link") == std::string::npos);
  CHECK(page.find("uPlot") != std::string::npos);
  std::size_t data = page.find("id=\"report-data\">");
  REQUIRE(data != std::string::npos);
  std::string json_text = page.substr(data + 17, page.find("</script>", data) - data - 17);
  CHECK(nlohmann::json::parse(json_text)["overview"]["best"] == *r.overview.best);
  if (svg.error.empty()) CHECK(page.find("#individual-" + std::to_string(*r.overview.best)) != std::string::npos);
}

TEST_CASE("lineage: a node per individual linking to its section, an edge per parent") {
  RunReport r = read_report(auto_run());
  std::string dot = lineage_dot(r);
  std::size_t edges = 0;
  for (const ReportIndividual& i : r.individuals) {
    CHECK(dot.find(fmt::format("URL=\"#individual-{}\"", i.ind.id)) != std::string::npos);
    edges += i.ind.parents.size();
  }
  std::size_t arrows = 0;
  for (std::size_t at = 0; (at = dot.find(" -> n", at)) != std::string::npos; ++at) ++arrows;
  CHECK(arrows == edges);
  CHECK(dot.find("g0 -> g1 [style=invis]") != std::string::npos);  // one row per generation
}

TEST_CASE("report bad input: not a directory, not a run, a newer schema") {
  CHECK_THROWS_WITH_AS(read_report("/nonexistent/run"), doctest::Contains("is not a directory"), ReportError);
  std::string empty = temp_dir("report_not_a_run");
  CHECK_THROWS_WITH_AS(read_report(empty), doctest::Contains("not a run directory"), ReportError);
  std::string newer = temp_dir("report_newer");
  {
    RunDb db = RunDb::create(newer + "/run.db", config_to_toml(fake_run_config()));
    db.set_meta("schema_version", "99");
  }
  CHECK_THROWS_WITH_AS(read_report(newer), doctest::Contains("schema version `99`"), ReportError);
}

TEST_CASE("report bad input: a schema 1 run is read (brought up to date by the store)") {
  std::string dir = temp_dir("report_v1");
  {
    Database old = Database::open(dir + "/run.db", true);
    old.exec(read(fs::path(REVOLVEC_SOURCE_DIR) / "tests" / "data" / "run_db_v1.sql"));
  }
  RunReport r = read_report(dir);
  REQUIRE(!r.individuals.empty());
  CHECK(r.individuals[0].ind.op == "llm:init");
}

TEST_CASE("report bad input: a missing training folder and a missing video are gaps") {
  std::string dir = temp_dir("report_gaps");
  fs::copy(auto_run(), dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::vector<Individual> all = db.all();
  // The stored paths point into the original run; point them here.
  for (Individual& i : all) {
    i.train_dir = dir + i.train_dir.substr(auto_run().size());
    db.update(i);
  }
  fs::remove_all(all[1].train_dir);
  nlohmann::json result = nlohmann::json::parse(all[2].result);
  result["videos"] = {"video_9.webm"};
  all[2].result = result.dump();
  db.update(all[2]);
  RunReport r = read_report(dir);
  CHECK(contains(r.individuals[1].gaps, "training folder"));
  CHECK(contains(r.individuals[1].gaps, "is missing"));
  REQUIRE(r.individuals[2].videos.size() == 1);
  CHECK(!r.individuals[2].videos[0].exists);
  CHECK(contains(r.individuals[2].gaps, "video_9.webm is not on disk"));
  CHECK(r.individuals[0].gaps.empty());
}

TEST_CASE("report bad input: a human run with nothing rated says so; a held lock is a live run") {
  std::string dir = temp_dir("report_unrated");
  RunConfig c = fake_run_config();
  c.feedback.mode = FeedbackMode::Human;
  RunDb db = RunDb::create(dir + "/run.db", config_to_toml(c));
  Individual i;
  i.op = "init:expert";
  i.program = "reward r for loop(distance: float) {\n    total = distance\n}\n";
  i.status = Status::Trained;
  db.insert(i);
  RunReport r = read_report(dir);
  CHECK(r.ratings.empty());
  CHECK(contains(r.gaps, "no individual has been rated yet"));
  CHECK(r.overview.state == "stopped");
  CHECK(!r.overview.best);
  RunDir held(dir);
  held.lock();  // as the loop holds it while it evolves the run
  CHECK(read_report(dir).overview.state == "running");
}

TEST_CASE("report model: a simulated run has ratings after each round") {
  std::string dir = temp_dir("report_simulated");
  RunConfig c = fake_run_config("loop", 2, 3);
  c.run.islands = 1;
  c.feedback.mode = FeedbackMode::Simulated;
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunReport r = read_report(dir);
  REQUIRE(r.ratings.size() == 2);
  CHECK(r.ratings[0].rating.size() >= 3);
  CHECK(r.ratings[1].rating.size() >= r.ratings[0].rating.size());
  CHECK(r.gaps.empty());
  int judged = 0;
  for (const ReportIndividual& i : r.individuals) judged += !i.judgements.empty();
  CHECK(judged == 6);
}

TEST_CASE("comparison: runs grouped by method, a band over seeds, the final table") {
  RunReport a = read_report(auto_run());
  RunReport b = a, other = a;
  b.overview.seed = 8;
  for (GenerationReport& g : b.generations) *g.overall.best_so_far += 0.5;
  *b.overview.best_fitness += 0.5;
  other.overview.strategy = "eureka";
  RunComparison c = compare_runs({a, b, other});
  REQUIRE(c.methods.size() == 2);
  CHECK(c.methods[0].method == "revolve · offline · auto");
  CHECK(c.methods[0].runs == std::vector<std::size_t>{0, 1});
  REQUIRE(c.methods[0].mean.size() == 3);
  for (std::size_t g = 0; g < 3; ++g) {
    double x = *a.generations[g].overall.best_so_far;
    CHECK(*c.methods[0].low[g] == doctest::Approx(x));
    CHECK(*c.methods[0].high[g] == doctest::Approx(x + 0.5));
    CHECK(*c.methods[0].mean[g] == doctest::Approx(x + 0.25));
  }
  CHECK(*c.methods[0].final_mean == doctest::Approx(*a.overview.best_fitness + 0.25));
  CHECK(*c.methods[0].final_sd > 0);
  CHECK(*c.methods[1].final_sd == 0);
  CHECK(c.gaps.empty());
  other.overview.task = "pendulum";
  CHECK(contains(compare_runs({a, other}).gaps, "2 different tasks"));
  std::string page = compare_page(c);
  CHECK(page.find("<script src") == std::string::npos);
  CHECK(page.find("revolve · offline · auto") != std::string::npos);
}

TEST_CASE("comparison: the band against cumulative environment steps") {
  RunReport a = read_report(auto_run());
  RunReport b = a;
  b.overview.seed = 8;
  for (GenerationReport& g : b.generations) {
    *g.overall.best_so_far += 0.5;
    g.overall.cumulative_steps *= 2;  // b trains twice as long per generation
  }
  const std::vector<GenerationReport>& ga = a.generations;
  REQUIRE(ga.size() == 3);
  REQUIRE(ga[0].overall.cumulative_steps > 0);
  RunComparison c = compare_runs({a, b});
  REQUIRE(c.methods.size() == 1);
  REQUIRE(std::is_sorted(c.steps.begin(), c.steps.end()));
  REQUIRE(std::adjacent_find(c.steps.begin(), c.steps.end()) == c.steps.end());
  for (const RunReport* r : {&a, &b}) {
    for (const GenerationReport& g : r->generations) {
      CHECK(std::find(c.steps.begin(), c.steps.end(), g.overall.cumulative_steps) != c.steps.end());
    }
  }
  const SeedBand& band = c.methods[0].by_steps;
  REQUIRE(band.mean.size() == c.steps.size());
  // At a's first generation only a has ended one; at b's last only b is still there.
  CHECK(c.steps.front() == ga[0].overall.cumulative_steps);
  CHECK(*band.mean.front() == doctest::Approx(*ga[0].overall.best_so_far));
  CHECK(*band.low.front() == *band.high.front());
  CHECK(c.steps.back() == 2 * ga[2].overall.cumulative_steps);
  CHECK(*band.mean.back() == doctest::Approx(*ga[2].overall.best_so_far + 0.5));
  // At a's last step count both count: a at its last generation, b at the last it had ended by then.
  auto at = std::find(c.steps.begin(), c.steps.end(), ga[2].overall.cumulative_steps) - c.steps.begin();
  std::size_t b_gen = 0;
  while (b_gen + 1 < 3 && b.generations[b_gen + 1].overall.cumulative_steps <= ga[2].overall.cumulative_steps) ++b_gen;
  double x = *ga[2].overall.best_so_far, y = *b.generations[b_gen].overall.best_so_far;
  CHECK(*band.low[at] == doctest::Approx(std::min(x, y)));
  CHECK(*band.high[at] == doctest::Approx(std::max(x, y)));
  CHECK(*band.mean[at] == doctest::Approx((x + y) / 2));
  nlohmann::json j = to_json(c);
  CHECK(j["steps"].size() == c.steps.size());
  CHECK(j["methods"][0]["by_steps"]["mean"].size() == c.steps.size());
}

TEST_CASE("report model: Bradley-Terry ratings carry their intervals") {
  std::string dir = temp_dir("report_bradley_terry");
  RunConfig c = fake_run_config("loop", 1, 3);
  c.run.islands = 1;
  c.feedback.mode = FeedbackMode::Simulated;
  c.feedback.rating = RatingMethod::BradleyTerry;
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunReport r = read_report(dir);
  CHECK(r.overview.rating == "bradley-terry");
  REQUIRE(r.ratings.size() == 1);
  REQUIRE(r.ratings[0].interval.size() == r.ratings[0].rating.size());
  for (const auto& [id, rating] : r.ratings[0].rating) {
    CHECK(r.ratings[0].interval[id].first <= rating);
    CHECK(rating <= r.ratings[0].interval[id].second);
  }
}

TEST_CASE("report model: compile rates, invalid and failed individuals per generation") {
  std::string dir = temp_dir("report_llm_rates");
  RunConfig c = fake_run_config();
  c.op = OperatorKind::Llm;
  c.llm = fake_llm("http://127.0.0.1:9");
  RunDb db = RunDb::create(dir + "/run.db", config_to_toml(c));
  int slot = 0;
  auto add = [&](Status s, std::optional<bool> first_try, std::optional<double> fitness) {
    Individual i;
    i.slot = slot++;
    i.op = "llm:init";
    i.status = s;
    i.compiled_first_try = first_try;
    i.fitness = fitness;
    i.program = s == Status::Invalid ? "reward broken" : "reward r for loop(distance: float) {\n    total = distance\n}\n";
    db.insert(i);
  };
  add(Status::Rated, true, 0.5);
  add(Status::Rated, false, 0.7);  // checked after a repair
  add(Status::Invalid, false, std::nullopt);
  add(Status::Failed, true, std::nullopt);
  db.set_phase(0, Phase::Done);
  RunReport r = read_report(dir);
  REQUIRE(r.generations.size() == 1);
  const GenerationReport& g = r.generations[0];
  CHECK(g.rates.proposals == 4);
  CHECK(g.rates.first_try == 2);
  CHECK(g.rates.after_repair == 3);
  CHECK(g.invalid == 1);
  CHECK(g.failed == 1);
  CHECK(g.trained == 2);
  CHECK(*g.overall.best == 0.7);
  CHECK(*g.overall.mean == doctest::Approx(0.6));
  CHECK(r.overview.rates.proposals == 4);
  CHECK(*r.overview.best == 2);
  CHECK(r.individuals[2].diffs.empty());
}
