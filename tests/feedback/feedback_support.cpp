#include "feedback_support.h"

#include <filesystem>
#include <fstream>

#include "envs/registry.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/run/run_dir.h"

namespace rv::evo::test {

namespace fs = std::filesystem;

std::vector<std::string> pendulum_aspects() { return envs::find_builtin("pendulum")->info().aspects; }

namespace {

std::vector<int64_t> add_trained(RunDb& db, const std::string& dir, int g, int n) {
  std::vector<int64_t> ids;
  for (int k = 0; k < n; ++k) {
    Individual i;
    i.generation = g;
    i.slot = k;
    i.status = Status::Trained;
    i.program = "reward r for pendulum\n";
    i.raw_fitness = 0.1 * k;
    i.result = "{}";
    int64_t id = db.insert(i);
    ids.push_back(id);
    fs::create_directories(RunDir(dir).individual_dir(id));
    std::ofstream(RunDir(dir).individual_dir(id) + "/video_0.webm") << "not really a video " << id;
  }
  return ids;
}

}  // namespace

TestRun make_test_run(const std::string& name, int individuals, int min_comparisons, RatingMethod rating) {
  RunConfig c;
  c.run.task = "pendulum";
  c.feedback.mode = FeedbackMode::Human;
  c.feedback.comparisons = min_comparisons;
  c.feedback.rating = rating;
  TestRun r{temp_dir(name), {}};
  RunDb db = RunDb::create(RunDir(r.dir).db_path(), config_to_toml(c));
  r.ids = add_trained(db, r.dir, 0, individuals);
  open_round(db, 0, r.ids);
  return r;
}

std::vector<int64_t> next_test_generation(RunDb& db, const std::string& dir, int g, int individuals) {
  for (Individual& i : db.all()) {
    if (i.status == Status::Trained) {
      i.status = Status::Rated;
      db.update(i);
    }
  }
  std::vector<int64_t> ids = add_trained(db, dir, g, individuals);
  open_round(db, g, ids);
  return ids;
}

}  // namespace rv::evo::test
