#include "evolution/feedback/feedback_provider.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "envs/core/trajectory.h"
#include "envs/registry.h"
#include "envs/render/trajectory_video.h"
#include "evolution/algorithm/sampling.h"
#include "envs/task/training_result.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/feedback/stats_text.h"

namespace rv::evo {

namespace {

std::vector<Individual> trained(RunDb& db, int g) {
  std::vector<Individual> out;
  for (Individual& i : db.generation(g)) {
    if (i.status == Status::Trained) out.push_back(std::move(i));
  }
  return out;
}

std::string stats_of(const Individual& i) {
  envs::ResultCheck r = envs::parse_training_result(i.result, i.train_dir);
  return r.result ? r.result->component_stats : "";
}

// Copies a closed round's ratings into the individuals; the generation's
// trained individuals become `rated`.
void apply_ratings(RunDb& db, int g) {
  db.db().transaction([&] {
    for (const HumanRating& r : round_ratings(db, g)) {
      std::optional<Individual> i = db.find(r.individual);
      if (!i) continue;
      i->fitness = r.fitness;
      i->feedback = r.feedback;
      if (i->generation == g && i->status == Status::Trained) i->status = Status::Rated;
      db.update(*i);
    }
    for (Individual& i : trained(db, g)) {  // trained but absent from the ratings
      i.fitness = 1500.0;
      i.feedback = "No human judgement.";
      i.status = Status::Rated;
      db.update(i);
    }
  });
}

StatsTextOptions stats_options_of(const PromptsSection& p) { return {p.max_checkpoints, p.still_threshold}; }

class AutoFeedback : public FeedbackProvider {
 public:
  AutoFeedback(std::string definition, StatsTextOptions options)
      : definition_(std::move(definition)), options_(options) {}
  bool rate(RunDb& db, int g) override {
    db.db().transaction([&] {
      for (Individual& i : trained(db, g)) {
        i.fitness = i.raw_fitness;
        i.feedback = auto_feedback_text(*i.raw_fitness, definition_, stats_of(i), options_);
        i.status = Status::Rated;
        db.update(i);
      }
    });
    return true;
  }

 private:
  std::string definition_;
  StatsTextOptions options_;
};

// The aspect scores a training measured (result.json "aspects"), by label.
std::map<std::string, double> aspect_scores(const Individual& i) {
  envs::ResultCheck r = envs::parse_training_result(i.result, i.train_dir);
  return r.result ? r.result->aspects : std::map<std::string, double>{};
}

class SimulatedFeedback : public FeedbackProvider {
 public:
  SimulatedFeedback(const RunConfig& c, std::vector<std::string> aspects)
      : seed_(c.run.seed), noise_(c.feedback.noise), tie_weight_(c.feedback.tie_weight),
        aspect_noise_(c.feedback.aspect_noise), comparisons_(c.feedback.comparisons), rating_(c.feedback.rating),
        aspects_(std::move(aspects)) {}

  bool rate(RunDb& db, int g) override {
    std::vector<Individual> children = trained(db, g);
    std::vector<Individual> pool = children;
    for (Individual& i : db.all()) {
      if (i.generation < g && i.status == Status::Rated && i.raw_fitness) pool.push_back(std::move(i));
    }
    std::vector<int64_t> ids;
    for (const Individual& c : children) ids.push_back(c.id);
    if (!feedback_round(db, g)) open_round(db, g, ids);
    if (feedback_round(db, g)->status == "open") {
      db.db().transaction([&] {
        for (const Individual& c : children) judge(db, c, pool, g);
        close_round_rated(db, g, rating_);
      });
    }
    apply_ratings(db, g);
    return true;
  }

 private:
  // Comparisons of one new individual against drawn opponents.
  void judge(RunDb& db, const Individual& c, const std::vector<Individual>& pool, int g) {
    std::vector<const Individual*> others;
    for (const Individual& o : pool) {
      if (o.id != c.id) others.push_back(&o);
    }
    if (others.empty()) return;
    for (int k = 0; k < comparisons_; ++k) {
      Rng rng = stream(seed_, g, c.slot, k, Purpose::Feedback);
      const Individual& o = *others[rng.below(others.size())];
      Comparison cmp;
      cmp.round = g;
      cmp.left = c.id;
      cmp.right = o.id;
      cmp.outcome = simulated_outcome(*c.raw_fitness, *o.raw_fitness, noise_, tie_weight_, rng);
      double p_left = 1.0 / (1.0 + std::exp(-(*c.raw_fitness - *o.raw_fitness) / noise_));
      tick(rng, c, p_left, cmp.left_satisfactory, cmp.left_needs_work);
      tick(rng, o, 1 - p_left, cmp.right_satisfactory, cmp.right_needs_work);
      cmp.evaluator = "simulated";
      cmp.submission = fmt::format("simulated:{}:{}:{}", g, c.id, k);
      submit_comparison(db, cmp);
    }
  }

  // Each aspect of one side, ticked satisfactory with probability
  // logistic((score - 0.5) / aspect_noise) from the aspect's measured score;
  // a training that measured no aspects (an external trainer) falls back to
  // the side's chance of winning.
  void tick(Rng& rng, const Individual& side, double p_win, std::vector<std::string>& good,
            std::vector<std::string>& bad) {
    std::map<std::string, double> scores = aspect_scores(side);
    for (const std::string& a : aspects_) {
      auto it = scores.find(a);
      double p = it == scores.end() ? p_win : 1.0 / (1.0 + std::exp(-(it->second - 0.5) / aspect_noise_));
      (rng.uniform() < p ? good : bad).push_back(a);
    }
  }

  uint64_t seed_;
  double noise_, tie_weight_, aspect_noise_;
  int comparisons_;
  RatingMethod rating_;
  std::vector<std::string> aspects_;
};

class HumanFeedback : public FeedbackProvider {
 public:
  HumanFeedback(std::string run_dir, bool videos) : run_dir_(std::move(run_dir)), videos_(videos) {}

  bool rate(RunDb& db, int g) override {
    std::optional<FeedbackRound> round = feedback_round(db, g);
    if (!round) {
      std::vector<int64_t> ids;
      for (const Individual& i : trained(db, g)) {
        if (videos_) render(i);
        ids.push_back(i.id);
      }
      open_round(db, g, ids);
      round = feedback_round(db, g);
    }
    if (round->status != "closed") {
      waiting_ = fmt::format("feedback round {} ({} individuals): waiting for the judges to close it "
                             "(revolvec feedback serve {})", g, round->individuals.size(), run_dir_);
      return false;
    }
    waiting_.clear();
    apply_ratings(db, g);
    return true;
  }
  std::string waiting_for() const override { return waiting_; }

 private:
  // The judging page's videos of `i`: a trainer's own ready-made videos as
  // they are, else revolvec's drawings of its evaluation trajectories.
  void render(const Individual& i) {
    envs::ResultCheck r = envs::parse_training_result(i.result, i.train_dir);
    if (!r.result) return;
    std::filesystem::path dir = std::filesystem::path(run_dir_) / "individuals" / std::to_string(i.id);
    int k = 0;
    for (const std::string& video : r.result->videos) {
      std::filesystem::path out = dir / fmt::format("video_{}.webm", k++);
      std::error_code ec;
      if (!std::filesystem::exists(out)) std::filesystem::copy_file(video, out, ec);
      if (ec) fmt::print(stderr, "evolve: cannot copy {} for individual {}: {}\n", video, i.id, ec.message());
    }
    if (!r.result->videos.empty()) return;
    for (const std::string& traj : r.result->trajectories) {
      std::filesystem::path out = dir / fmt::format("video_{}.webm", k++);
      if (std::filesystem::exists(out)) continue;
      try {
        envs::render::render_video(envs::load_trajectory(traj), out.string(), {});
      } catch (const std::exception& e) {
        fmt::print(stderr, "evolve: cannot render {} for individual {}: {}\n", traj, i.id, e.what());
      }
    }
  }

  std::string run_dir_;
  bool videos_;
  std::string waiting_;
};

}  // namespace

Outcome simulated_outcome(double fa, double fb, double noise, double nu, Rng& rng) {
  double d = (fa - fb) / noise;  // in differences, so that large fitness values cannot overflow
  double a = 1.0 / (1.0 + std::exp(-d) + nu * std::exp(-d / 2));
  double b = 1.0 / (1.0 + std::exp(d) + nu * std::exp(d / 2));
  double u = rng.uniform();
  return u < a ? Outcome::LeftWins : u < a + b ? Outcome::RightWins : Outcome::Tie;
}

std::unique_ptr<FeedbackProvider> make_feedback(const RunConfig& c, const std::string& run_dir) {
  std::shared_ptr<const envs::Task> task = envs::load_task(c.run.task);
  // The stored feedback reads like the prompts: the formula only when they state it.
  std::string definition = c.prompts.show_fitness_definition ? task->info().fitness : "";
  switch (c.feedback.mode) {
    case FeedbackMode::Auto: return std::make_unique<AutoFeedback>(definition, stats_options_of(c.prompts));
    case FeedbackMode::Simulated: return std::make_unique<SimulatedFeedback>(c, task->info().aspects);
    case FeedbackMode::Human: return std::make_unique<HumanFeedback>(run_dir, c.feedback.render_videos);
  }
  return nullptr;
}

}  // namespace rv::evo
