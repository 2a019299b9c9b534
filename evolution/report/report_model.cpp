#include "evolution/report/report_model.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>

#include "compiler/diff/program_diff.h"
#include "compiler/frontend.h"
#include "envs/schemas.h"
#include "evolution/feedback/bradley_terry.h"
#include "evolution/feedback/elo.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/report/individual_files.h"
#include "evolution/run/config.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

namespace {

namespace fs = std::filesystem;

RunDb open_run(const std::string& run_dir) {
  if (!fs::is_directory(run_dir)) throw ReportError(fmt::format("{} is not a directory", run_dir));
  RunDir dir(run_dir);
  if (!fs::exists(dir.db_path())) {
    throw ReportError(fmt::format("{} is not a run directory: it has no run.db", run_dir));
  }
  try {
    return RunDb::open(dir.db_path());
  } catch (const std::exception& e) {
    throw ReportError(fmt::format("cannot read the run {}: {}", run_dir, e.what()));
  }
}

// True when some process holds an flock on `path`: /proc/locks lists every
// lock with its file's device and inode. Reading it takes no lock, so a
// report never gets in the way of the loop.
bool flock_held(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  std::string id = fmt::format("{:02x}:{:02x}:{}", major(st.st_dev), minor(st.st_dev), st.st_ino);
  std::ifstream locks("/proc/locks");
  for (std::string line; std::getline(locks, line);) {
    if (line.find("FLOCK") == std::string::npos) continue;
    std::istringstream fields(line);
    for (std::string f; fields >> f;) {
      if (f == id) return true;
    }
  }
  return false;
}

// "running" while a process holds RUN/lock (the loop), else "finished" once
// the last generation is done (or the fitness threshold was reached in the
// last one that ran), else "stopped".
std::string run_state(const std::string& run_dir, RunDb& db, const RunConfig& c, std::optional<double> best) {
  if (flock_held((fs::path(run_dir) / "lock").string())) return "running";
  std::optional<Phase> last = db.phase(c.run.generations - 1);
  if (last && *last == Phase::Done) return "finished";
  std::optional<Phase> latest = db.phase(db.last_generation());
  bool threshold = best && *best >= c.run.fitness_threshold;
  return threshold && latest && *latest == Phase::Done ? "finished" : "stopped";
}

std::string diff_text(const Individual& parent, const Individual& child) {
  FrontendOptions o;
  o.check = false;
  FrontendResult a = check_text(fmt::format("#{}", parent.id), parent.program, envs::builtin_schemas(), o);
  FrontendResult b = check_text(fmt::format("#{}", child.id), child.program, envs::builtin_schemas(), o);
  if (!a.syntax || !b.syntax) return "";
  DiffRenderOptions r{false, fmt::format("#{} ({})", parent.id, parent.op), fmt::format("#{} ({})", child.id, child.op)};
  return render_diff_text(diff_programs(*a.syntax, *b.syntax), r);
}

void add_diffs(const std::map<int64_t, const Individual*>& by_id, ReportIndividual& r) {
  for (int64_t p : r.ind.parents) {
    auto it = by_id.find(p);
    if (it == by_id.end()) {
      r.gaps.push_back(fmt::format("its parent #{} is not in the run", p));
      continue;
    }
    std::string text = r.ind.status == Status::Invalid ? "" : diff_text(*it->second, r.ind);
    if (text.empty()) r.gaps.push_back(fmt::format("no diff against #{}: a program does not parse", p));
    else r.diffs.push_back({p, std::move(text)});
  }
}

const char* judged(Outcome o, bool left) {
  if (o == Outcome::Tie) return "tie";
  return (o == Outcome::LeftWins) == left ? "won" : "lost";
}

void add_judgements(const std::vector<Comparison>& all, std::map<int64_t, std::size_t>& index,
                    std::vector<ReportIndividual>& out) {
  for (const Comparison& c : all) {
    if (index.count(c.left)) out[index[c.left]].judgements.push_back({c.round, c.right, judged(c.outcome, true), c.evaluator});
    if (index.count(c.right)) out[index[c.right]].judgements.push_back({c.round, c.left, judged(c.outcome, false), c.evaluator});
  }
}

FitnessRow summarise(int g, const std::vector<const ReportIndividual*>& members, const FitnessRow* before) {
  FitnessRow row;
  row.generation = g;
  double sum = 0;
  int n = 0;
  for (const ReportIndividual* m : members) {
    row.cumulative_steps += m->steps;
    if (!m->ind.fitness) continue;
    row.best = row.best ? std::max(*row.best, *m->ind.fitness) : *m->ind.fitness;
    sum += *m->ind.fitness;
    ++n;
  }
  if (n > 0) row.mean = sum / n;
  row.best_so_far = row.best;
  if (before) {
    row.cumulative_steps += before->cumulative_steps;
    if (before->best_so_far && (!row.best_so_far || *before->best_so_far > *row.best_so_far)) {
      row.best_so_far = before->best_so_far;
    }
  }
  return row;
}

GenerationReport generation_report(RunDb& db, int g, const std::vector<ReportIndividual>& all,
                                   const GenerationReport* before) {
  GenerationReport gr;
  gr.generation = g;
  std::optional<Phase> p = db.phase(g);
  gr.phase = p ? phase_name(*p) : "";
  std::vector<const ReportIndividual*> members;
  std::map<int, std::vector<const ReportIndividual*>> by_island;
  for (const ReportIndividual& r : all) {
    if (r.ind.generation != g) continue;
    members.push_back(&r);
    by_island[r.ind.island].push_back(&r);
    gr.trained += r.ind.status == Status::Trained || r.ind.status == Status::Rated;
    gr.failed += r.ind.status == Status::Failed;
    gr.invalid += r.ind.status == Status::Invalid;
    gr.rates.add(r.ind);
  }
  gr.overall = summarise(g, members, before ? &before->overall : nullptr);
  std::set<int> islands;
  for (const auto& [island, m] : by_island) islands.insert(island);
  if (before) {
    for (const auto& [island, row] : before->islands) islands.insert(island);
  }
  for (int island : islands) {
    const FitnessRow* prev = nullptr;
    if (before && before->islands.count(island)) prev = &before->islands.at(island);
    gr.islands[island] = summarise(g, by_island[island], prev);
  }
  return gr;
}

// Ratings after each closed round, over the comparisons up to it.
std::vector<RatingRound> rating_rounds(RunDb& db, const std::vector<Comparison>& all, RatingMethod method) {
  std::vector<RatingRound> rounds;
  std::set<int> numbers;
  for (const Comparison& c : all) numbers.insert(c.round);
  for (int round : numbers) {
    std::optional<FeedbackRound> fr = feedback_round(db, round);
    if (!fr || fr->status != "closed") continue;
    std::vector<Match> matches;
    for (const Comparison& c : all) {
      if (c.round <= round) matches.push_back({c.left, c.right, c.outcome});
    }
    RatingRound r{round, {}, {}};
    if (method == RatingMethod::BradleyTerry) {
      for (const auto& [id, bt] : bradley_terry(matches)) {
        r.rating[id] = bt.rating;
        r.interval[id] = {bt.lower, bt.upper};
      }
    } else {
      r.rating = elo_ratings(matches);
    }
    rounds.push_back(std::move(r));
  }
  return rounds;
}

ReportOverview overview(const std::string& run_dir, RunDb& db, const RunConfig& c, const RunReport& r) {
  ReportOverview o;
  o.run = run_dir;
  o.task = c.run.task;
  o.strategy = strategy_name(c.run.strategy);
  o.op = operator_name(c.op);
  o.feedback = feedback_name(c.feedback.mode);
  o.rating = c.feedback.mode == FeedbackMode::Auto ? "" : rating_name(c.feedback.rating);
  o.generations = c.run.generations;
  o.individuals = c.run.individuals;
  o.islands = c.run.islands;
  o.seed = c.run.seed;
  o.steps_per_training = c.training.steps;
  for (const ReportIndividual& i : r.individuals) {
    o.trainings += i.ind.training_attempts;
    o.environment_steps += i.steps;
    o.trained += i.ind.status == Status::Trained || i.ind.status == Status::Rated;
    o.failed += i.ind.status == Status::Failed;
    o.invalid += i.ind.status == Status::Invalid;
    o.wall_seconds += i.wall_seconds;
  }
  for (const Evaluation& e : db.evaluations()) {
    o.trainings += e.attempts;
    o.evaluation_trainings += e.attempts;
    if (e.status == EvalStatus::Trained) o.environment_steps += c.training.steps;
  }
  if (std::optional<Individual> best = run_best(db)) {
    o.best = best->id;
    o.best_fitness = best->fitness;
    o.best_raw_fitness = best->raw_fitness;
  }
  std::optional<Individual> lucky = in_run_best(db);
  o.state = run_state(run_dir, db, c, lucky ? lucky->fitness : std::nullopt);
  for (const GenerationReport& g : r.generations) o.rates += g.rates;
  LlmUsage u = total_usage(db.llm_usage());
  o.llm_calls = u.calls;
  o.llm_failed = u.failed;
  o.llm_tokens = u.prompt_tokens + u.completion_tokens;
  o.llm_cost = u.cost;
  return o;
}

std::vector<ReportIndividual> individuals(const std::string& run_dir, RunDb& db) {
  std::vector<Individual> stored = db.all();
  std::map<int64_t, const Individual*> by_id;
  for (const Individual& i : stored) by_id[i.id] = &i;
  std::vector<ReportIndividual> out;
  std::map<int64_t, std::size_t> index;
  for (const Individual& i : stored) {
    ReportIndividual r;
    r.ind = i;
    add_diffs(by_id, r);
    read_individual_files(run_dir, r);
    index[i.id] = out.size();
    out.push_back(std::move(r));
  }
  add_judgements(comparisons(db), index, out);
  return out;
}

}  // namespace

RunReport read_report(const std::string& run_dir) {
  RunDb db = open_run(run_dir);
  RunConfig c;
  try {
    c = parse_config(db.meta("config"), run_dir + "/run.db (meta config)");
  } catch (const std::exception& e) {
    throw ReportError(fmt::format("the run {} has a configuration this revolvec cannot read: {}", run_dir, e.what()));
  }
  RunReport r;
  r.individuals = individuals(run_dir, db);
  for (int g = 0; g <= db.last_generation(); ++g) {
    r.generations.push_back(generation_report(db, g, r.individuals, g > 0 ? &r.generations.back() : nullptr));
  }
  r.overview = overview(run_dir, db, c, r);
  r.final_evaluation = final_evaluation(db);
  for (ReportIndividual& i : r.individuals) i.seed_fitness = seed_fitness(db, i.ind);
  if (c.feedback.mode != FeedbackMode::Auto) {
    std::vector<Comparison> all = comparisons(db);
    r.ratings = rating_rounds(db, all, c.feedback.rating);
    if (r.ratings.empty()) {
      r.gaps.push_back(fmt::format("no individual has been rated yet: {} feedback has closed no round{}",
                                   feedback_name(c.feedback.mode), all.empty() ? " and recorded no comparison" : ""));
    }
  }
  if (r.individuals.empty()) r.gaps.push_back("the run has no individuals yet");
  return r;
}

}  // namespace rv::evo
