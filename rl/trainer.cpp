#include "rl/trainer.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>

#include "envs/core/trajectory.h"
#include "envs/registry.h"
#include "envs/task/fitness_meter.h"
#include "envs/task/training_result.h"
#include "rl/agent.h"
#include "rl/relabel.h"
#include "rl/warm_start.h"
#include "runtime/reward_evaluator.h"

namespace rv::rl {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

json number(double x) { return std::isfinite(x) ? json(x) : json(); }

double mean_of(const std::deque<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string() + " (disk full?)");
  }
  fs::rename(tmp, path);
}

// Where a training step's time goes (seconds, this process only).
struct Timing {
  double act = 0, env = 0, reward = 0, learn = 0;
};

// What the loop tracks besides the learner, all of it checkpointed.
struct Progress {
  uint64_t step = 0, episodes = 0;
  uint64_t float_overflows = 0;  // finite totals beyond float range (see learner_reward)
  double wall_before = 0;  // seconds spent before a resume
  std::size_t curve_rows = 0;
  std::vector<double> fitness, program_returns, env_returns, lengths;  // per training episode
};

class Run {
 public:
  Run(const checked::Program& p, const std::string& text, const TrainConfig& c, const fs::path& out,
      const std::function<void(const TrainProgress&)>& report)
      : program_(p), text_(text), cfg_(c), out_(out), report_(report),
        task_(envs::load_task(c.env.empty() ? p.env : c.env)), env_name_(task_->name()), env_(task_->make_env()),
        reward_(compile_reward(p, {OptLevel::O2})), evaluator_(reward_, c.nonfinite, c.stats_every),
        meter_(std::make_unique<envs::FitnessMeter>(task_->spec(), task_->programs())), rng_(c.seed) {
    if (program_.slot_count != env_->variable_count()) {
      throw std::runtime_error("the program reads " + std::to_string(program_.slot_count) +
                               " variable slots but `" + env_name_ + "` has " +
                               std::to_string(env_->variable_count()));
    }
    set_torch_threads(c.threads);
    agent_ = make_agent(env_->action_space(), env_->observation_size(), c.sac, c.dqn, c.seed);
    if (c.warm_start.mode == WarmStart::None && !c.warm_from.empty()) {
      throw std::runtime_error("--warm-from needs warm_start.mode = replay or replay+weights");
    }
    if (c.warm_start.mode != WarmStart::None && c.warm_from.empty()) {
      throw std::runtime_error(std::string("warm_start.mode = ") + warm_start_name(c.warm_start.mode) +
                               " needs the parent's training directory (--warm-from DIR)");
    }
    if (c.warm_start.keep_bytes > 0) {
      std::size_t bytes = TransitionLog::bytes_per_transition(env_->observation_size(),
                                                              env_->action_space().action_size(), program_.slot_count);
      std::size_t room = std::min<std::size_t>(c.warm_start.keep_bytes / bytes, agent_->replay_capacity());
      if (room > 0) log_.emplace(room, env_->observation_size(), env_->action_space().action_size(), program_.slot_count);
    }
    obs_.resize(env_->observation_size());
    next_obs_.resize(obs_.size());
    action_.resize(env_->action_space().action_size());
  }

  TrainOutcome execute();

 private:
  const checked::Program& program_;
  const std::string& text_;
  TrainConfig cfg_;
  fs::path out_;
  std::function<void(const TrainProgress&)> report_;
  std::shared_ptr<const envs::Task> task_;
  std::string env_name_;
  std::unique_ptr<envs::Env> env_;
  CompiledReward reward_;
  RewardEvaluator evaluator_;
  std::unique_ptr<envs::FitnessMeter> meter_;
  std::unique_ptr<Agent> agent_;
  Rng rng_;
  std::optional<TransitionLog> log_;  // what children inherit (warm_start.keep_bytes > 0)
  json warm_ = json();  // how this training was warm-started (null: cold)
  Progress p_;
  std::vector<float> obs_, next_obs_;
  std::vector<double> action_;
  double episode_program_ = 0, episode_env_ = 0;
  int episode_length_ = 0;
  uint64_t last_checkpoint_ = 0;
  uint64_t start_step_ = 0;  // the step this process started (or resumed) at
  std::ofstream curve_;
  Clock::time_point started_ = Clock::now();
  double blas_gflops_ = 0;
  std::vector<std::string> warnings_;
  Timing timing_;

  uint64_t episode_seed(uint64_t k) const { return cfg_.seed * 1000003ull + k; }
  uint64_t eval_seed(uint64_t k) const { return cfg_.seed * 1000003ull + 1000000000ull + k; }
  double seconds() const {
    return p_.wall_before + std::chrono::duration<double>(Clock::now() - started_).count();
  }
  std::string fingerprint() const {
    std::string parents;
    for (const std::string& d : cfg_.warm_from) parents += "warm_from = " + d + "\n";
    return checked::dump(program_) + describe_config(cfg_) + parents;
  }

  static void to_float(std::span<const double> in, std::vector<float>& out) {
    for (std::size_t k = 0; k < in.size(); ++k) out[k] = static_cast<float>(in[k]);
  }

  void begin_episode() {
    env_->reset(episode_seed(p_.episodes));
    meter_->begin_episode();
    to_float(env_->observation(), obs_);
    episode_program_ = episode_env_ = 0;
    episode_length_ = 0;
  }

  float learner_reward(double total);
  void step_once();
  void warm_begin();
  void keep_for_children();
  void end_episode();
  void log_row();
  void open_curve(bool resumed);
  bool try_resume();
  void save_checkpoint();
  json evaluate();
  envs::TrainingResult result(const std::string& status, const std::string& error, const json& eval);
};

std::string fmt_gflops(double gflops) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", gflops);
  return std::string("a 256x393x256 matmul runs at ") + buf +
         " GFLOP/s, the speed of the reference BLAS: training will be about 20x slower than with "
         "OpenBLAS (install libopenblas0-openmp; scripts/setup.sh does)";
}

double since(Clock::time_point& t) {
  Clock::time_point now = Clock::now();
  double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

// The learners train in float. A total that is finite as a double but
// beyond float range (a program multiplying by 1e300) would reach them as
// infinity, so it gets the non-finite policy here, counted separately.
float Run::learner_reward(double total) {
  if (std::fabs(total) <= std::numeric_limits<float>::max()) return static_cast<float>(total);
  ++p_.float_overflows;
  switch (cfg_.nonfinite.policy) {
    case NonFinitePolicy::Error:
      throw std::runtime_error("the reward program's total is " + std::to_string(total) + " at step " +
                               std::to_string(p_.step + 1) + ", beyond the range of the learner's floats");
    case NonFinitePolicy::Zero:
      return 0.0f;
    case NonFinitePolicy::Bound:
      break;
  }
  return static_cast<float>(std::copysign(std::min(cfg_.nonfinite.bound, 3.0e38), total));
}

void Run::step_once() {
  Clock::time_point t = Clock::now();
  agent_->act(obs_, action_, false, rng_);
  timing_.act += since(t);
  envs::StepResult r = env_->step(action_);
  timing_.env += since(t);
  float reward = learner_reward(evaluator_.step(env_->variables()));
  timing_.reward += since(t);
  meter_->observe(*env_, r);
  to_float(env_->observation(), next_obs_);
  agent_->store(obs_, action_, reward, next_obs_, r.terminated);
  if (log_) log_->add(obs_, action_, next_obs_, r.terminated, env_->variables());
  episode_program_ += reward;
  episode_env_ += env_->reward();
  ++episode_length_;
  ++p_.step;
  t = Clock::now();
  agent_->train(static_cast<double>(p_.step) / static_cast<double>(cfg_.steps), rng_);
  timing_.learn += since(t);
  obs_.swap(next_obs_);
  if (r.done()) end_episode();
}

void Run::end_episode() {
  evaluator_.end_episode();
  p_.fitness.push_back(meter_->episode_fitness());
  p_.program_returns.push_back(episode_program_);
  p_.env_returns.push_back(episode_env_);
  p_.lengths.push_back(episode_length_);
  ++p_.episodes;
  if (cfg_.checkpoint_every && p_.step - last_checkpoint_ >= cfg_.checkpoint_every) save_checkpoint();
  begin_episode();
}

std::deque<double> last10(const std::vector<double>& v) {
  return {v.end() - static_cast<long>(std::min<std::size_t>(10, v.size())), v.end()};
}

void Run::log_row() {
  double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
  TrainProgress tp{p_.step, cfg_.steps, p_.episodes, 0, mean_of(last10(p_.program_returns)),
                   mean_of(last10(p_.fitness)), 0};
  tp.steps_per_second = elapsed > 0 ? static_cast<double>(p_.step - start_step_) / elapsed : 0;
  tp.eta_seconds = tp.steps_per_second > 0 ? static_cast<double>(cfg_.steps - p_.step) / tp.steps_per_second : 0;
  curve_ << p_.step << ',' << p_.episodes << ',' << tp.steps_per_second << ',' << tp.recent_return << ','
         << mean_of(last10(p_.env_returns)) << ',' << tp.recent_fitness << ',' << mean_of(last10(p_.lengths));
  for (const auto& [k, v] : agent_->stats()) curve_ << ',' << v;
  curve_ << '\n';
  curve_.flush();
  ++p_.curve_rows;
  if (report_) report_(tp);
}

void Run::open_curve(bool resumed) {
  fs::path path = out_ / "curve.csv";
  if (resumed) {  // drop rows written after the checkpoint
    std::ifstream in(path);
    std::string line, kept;
    for (std::size_t k = 0; k <= p_.curve_rows && std::getline(in, line); ++k) kept += line + "\n";
    write_file_atomically(path, kept);
    curve_.open(path, std::ios::app);
    return;
  }
  curve_.open(path, std::ios::trunc);
  curve_ << "step,episodes,steps_per_second,program_return,env_return,fitness,length";
  for (const auto& [k, v] : agent_->stats()) curve_ << ',' << k;
  curve_ << '\n';
  if (!curve_) throw std::runtime_error("cannot write " + path.string());
}

// The checkpoint is written beside the old one and swapped in by renames, so
// a kill at any moment leaves a complete checkpoint (new or old).
void Run::save_checkpoint() {
  fs::path dir = out_ / "checkpoint", fresh = out_ / "checkpoint.new", old = out_ / "checkpoint.old";
  fs::remove_all(fresh);
  agent_->save_checkpoint(fresh.string());
  Rng::State r = rng_.state();
  json state{{"fingerprint", fingerprint()}, {"step", p_.step}, {"episodes", p_.episodes},
             {"float_overflows", p_.float_overflows},
             {"wall", seconds()}, {"curve_rows", p_.curve_rows},
             {"rng", {r.s[0], r.s[1], r.s[2], r.s[3], r.spare, r.has_spare}},
             {"agent", agent_->extra_state()}, {"fitness", p_.fitness},
             {"program_returns", p_.program_returns}, {"env_returns", p_.env_returns},
             {"lengths", p_.lengths}, {"stats", evaluator_.stats().state_json()},
             {"total_steps", env_->total_steps()}};
  json counts = json::array();
  for (const NonFiniteCounts& c : evaluator_.nonfinite_counts()) counts.push_back({c.nan, c.pos_inf, c.neg_inf});
  state["nonfinite"] = counts;
  state["warm_start"] = warm_;
  if (log_) log_->save((fresh / kTransitionsFile).string(), env_name_);
  write_file_atomically(fresh / "trainer.json", state.dump());
  fs::remove_all(old);
  if (fs::exists(dir)) fs::rename(dir, old);
  fs::rename(fresh, dir);
  fs::remove_all(old);
  last_checkpoint_ = p_.step;
}

bool Run::try_resume() {
  fs::path dir = out_ / "checkpoint";
  if (!fs::exists(dir / "trainer.json") && fs::exists(out_ / "checkpoint.old" / "trainer.json")) {
    dir = out_ / "checkpoint.old";  // killed in the middle of the swap
  }
  std::ifstream in(dir / "trainer.json");
  if (!in) return false;
  json s = json::parse(in);
  if (s.at("fingerprint").get<std::string>() != fingerprint()) {
    throw std::runtime_error(out_.string() + " holds a checkpoint of another program or configuration;"
                             " use a new --out directory");
  }
  agent_->load_checkpoint(dir.string());
  agent_->set_extra_state(s.at("agent").get<std::vector<double>>());
  auto r = s.at("rng");
  rng_.set_state({{r[0].get<uint64_t>(), r[1].get<uint64_t>(), r[2].get<uint64_t>(), r[3].get<uint64_t>()},
                  r[4].get<double>(), r[5].get<bool>()});
  p_.step = s.at("step").get<uint64_t>();
  p_.episodes = s.at("episodes").get<uint64_t>();
  p_.float_overflows = s.at("float_overflows").get<uint64_t>();
  p_.wall_before = s.at("wall").get<double>();
  p_.curve_rows = s.at("curve_rows").get<std::size_t>();
  p_.fitness = s.at("fitness").get<std::vector<double>>();
  p_.program_returns = s.at("program_returns").get<std::vector<double>>();
  p_.env_returns = s.at("env_returns").get<std::vector<double>>();
  p_.lengths = s.at("lengths").get<std::vector<double>>();
  evaluator_.stats() = ComponentStats::from_state_json(s.at("stats").get<std::string>());
  std::vector<NonFiniteCounts> counts;
  for (const json& c : s.at("nonfinite")) counts.push_back({c[0].get<uint64_t>(), c[1].get<uint64_t>(), c[2].get<uint64_t>()});
  evaluator_.set_nonfinite_counts(counts);
  env_->set_total_steps(s.at("total_steps").get<uint64_t>());
  warm_ = s.value("warm_start", json());
  if (log_) {
    std::string task;
    TransitionLog saved = TransitionLog::load((dir / kTransitionsFile).string(), task);
    for (std::size_t k = 0; k < saved.size(); ++k) {
      log_->add(saved.obs(k), saved.action(k), saved.next_obs(k), saved.terminated(k), saved.slots(k));
    }
  }
  last_checkpoint_ = start_step_ = p_.step;
  return true;
}

// The parents' transitions, relabelled with this program through the batched
// entry, fill the learner's replay (and the log children inherit) before the
// first step; replay+weights also loads the first parent's networks and
// re-fits the value to the new rewards before any policy update.
void Run::warm_begin() {
  Clock::time_point t = Clock::now();
  LogShape shape{env_name_, env_->observation_size(), env_->action_space().action_size(), program_.slot_count};
  TransitionLog inherited = inherited_transitions(cfg_.warm_from, shape, agent_->replay_capacity());
  Relabelled labels = relabel(inherited, reward_, cfg_.nonfinite);
  for (std::size_t k = 0; k < inherited.size(); ++k) {
    agent_->store(inherited.obs(k), inherited.action(k), learner_reward(labels.totals[k]), inherited.next_obs(k),
                  inherited.terminated(k));
    if (log_) log_->add(inherited.obs(k), inherited.action(k), inherited.next_obs(k), inherited.terminated(k),
                        inherited.slots(k));
  }
  agent_->inherit(inherited.size());
  std::size_t refit = 0;
  if (cfg_.warm_start.mode == WarmStart::ReplayWeights) {
    std::string weights = (fs::path(cfg_.warm_from.front()) / kWeightsDir).string();
    if (!fs::exists(weights)) throw std::runtime_error("cannot warm-start from " + cfg_.warm_from.front() + ": it kept no weights/");
    try {
      agent_->load_weights(weights);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot load the networks of " + weights + " (another network shape?): " + e.what());
    }
    refit = agent_->refit(cfg_.warm_start.refit_updates, rng_);
  }
  warm_ = {{"mode", warm_start_name(cfg_.warm_start.mode)}, {"parents", cfg_.warm_from},
           {"transitions", inherited.size()}, {"relabel_seconds", labels.seconds},
           {"nonfinite_replaced", labels.replaced}, {"refit_updates", refit},
           {"seconds", std::chrono::duration<double>(Clock::now() - t).count()}};
}

// What children of this training start from: the newest transitions
// (bounded by warm_start.keep_bytes) and, when asked, the networks.
void Run::keep_for_children() {
  if (log_) log_->save((out_ / kTransitionsFile).string(), env_name_);
  if (cfg_.warm_start.keep_weights) {
    fs::path tmp = out_ / "weights.new";
    fs::remove_all(tmp);
    agent_->save_weights(tmp.string());
    fs::remove_all(out_ / kWeightsDir);
    fs::rename(tmp, out_ / kWeightsDir);
  }
}

// Deterministic-policy episodes scored by the fitness function and the
// task's aspect measures; the first record_episodes of them are saved as
// trajectories.
json Run::evaluate() {
  std::unique_ptr<envs::Env> env = task_->make_env();
  auto meter = std::make_unique<envs::FitnessMeter>(task_->spec(), task_->programs());
  // What the evaluation episodes tell a simulated judge about each aspect (aspects.rv).
  const std::shared_ptr<CompiledReward>& aspects = task_->programs().aspects;
  std::vector<envs::AspectMeasure> measures = aspects ? task_->spec().aspects : std::vector<envs::AspectMeasure>{};
  envs::AspectMeter aspect_meter(measures, aspects ? aspects->output_names() : std::vector<std::string>{"total"});
  std::vector<double> out(reward_.output_count()), aspect_out(aspects ? aspects->output_count() : 1);
  std::vector<double> fitness, returns, env_returns, lengths;
  std::vector<NonFiniteCounts> counts(out.size());
  json trajectories = json::array();
  std::vector<float> obs(env->observation_size());
  std::vector<double> action(env->action_space().action_size());
  for (int k = 0; k < cfg_.eval_episodes; ++k) {
    uint64_t before = env->total_steps();
    env->reset(eval_seed(static_cast<uint64_t>(k)));
    meter->begin_episode();
    envs::Trajectory t = envs::Trajectory::begin(*env, eval_seed(static_cast<uint64_t>(k)), before);
    double ret = 0, env_ret = 0;
    while (!env->episode_over()) {
      to_float(env->observation(), obs);
      agent_->act(obs, action, true, rng_);
      envs::StepResult r = env->step(action);
      meter->observe(*env, r);
      reward_.evaluate(env->variables().data(), out.data());
      if (aspects) aspects->evaluate(env->variables().data(), aspect_out.data());
      aspect_meter.step(aspect_out);
      apply_nonfinite_policy(out, {NonFinitePolicy::Bound, cfg_.nonfinite.bound}, counts);
      ret += out[0];
      env_ret += env->reward();
      if (k < cfg_.record_episodes) t.record(*env, action, r);
    }
    aspect_meter.end_episode();
    fitness.push_back(meter->episode_fitness());
    returns.push_back(ret);
    env_returns.push_back(env_ret);
    lengths.push_back(env->episode_step());
    if (k < cfg_.record_episodes) {
      std::string name = "eval_" + std::to_string(k) + ".traj";
      envs::save_trajectory(t, (out_ / name).string());
      trajectories.push_back(name);
    }
  }
  json aspect_scores = json::object();
  for (const auto& [label, score] : aspect_meter.scores()) aspect_scores[label] = score;
  return {{"episodes", cfg_.eval_episodes}, {"fitness", fitness}, {"returns", returns},
          {"env_returns", env_returns}, {"lengths", lengths},
          {"mean_fitness", envs::mean_fitness(fitness)}, {"trajectories", trajectories}, {"aspects", aspect_scores}};
}

envs::TrainingResult Run::result(const std::string& status, const std::string& error, const json& eval) {
  double wall = seconds();
  json nonfinite = json::object();
  const std::vector<std::string>& names = reward_.output_names();
  for (std::size_t k = 0; k < names.size(); ++k) {
    const NonFiniteCounts& c = evaluator_.nonfinite_counts()[k];
    nonfinite[names[k]] = {{"nan", c.nan}, {"pos_inf", c.pos_inf}, {"neg_inf", c.neg_inf}};
  }
  envs::TrainingResult r;
  r.status = status, r.error = error, r.task = env_name_, r.steps = p_.step, r.seed = cfg_.seed;
  r.component_stats = evaluator_.stats().to_json();
  r.nonfinite_replacements = evaluator_.nonfinite_replacements() + p_.float_overflows;
  r.steps_per_second = wall > 0 ? static_cast<double>(p_.step) / wall : 0.0;
  r.wall_seconds = wall;
  r.curve = "curve.csv";
  r.details = {{"algorithm", agent_->name()}, {"program", text_}, {"config", describe_config(cfg_)},
               {"nonfinite", {{"per_output", nonfinite}, {"float_overflows", p_.float_overflows}}},
               {"episodes", p_.episodes}, {"updates", agent_->updates()},
               {"training", {{"fitness_last10", mean_of(last10(p_.fitness))},
                             {"program_return_last10", mean_of(last10(p_.program_returns))},
                             {"env_return_last10", mean_of(last10(p_.env_returns))}}},
               {"blas_gflops", number(blas_gflops_)},
               {"time_breakdown", {{"act", timing_.act}, {"env", timing_.env}, {"reward", timing_.reward},
                                   {"learn", timing_.learn}}}};
  if (!warnings_.empty()) r.details["warnings"] = warnings_;
  if (!warm_.is_null()) r.details["warm_start"] = warm_;
  if (!eval.is_null()) {
    r.fitness = eval["mean_fitness"].get<double>();
    r.episode_fitness = eval["fitness"].get<std::vector<double>>();
    r.trajectories = eval["trajectories"].get<std::vector<std::string>>();
    r.aspects = eval["aspects"].get<std::map<std::string, double>>();
    r.policy = "policy.pt";
    r.details["evaluation"] = eval;
  }
  return r;
}

TrainOutcome Run::execute() {
  TrainOutcome outcome;
  fs::create_directories(out_);
  blas_gflops_ = measure_matmul_gflops();
  if (blas_gflops_ < kSlowBlasGflops) {
    warnings_.push_back(fmt_gflops(blas_gflops_));
    std::cerr << "revolvec train: warning: " << warnings_.back() << "\n";
  }
  outcome.resumed = try_resume();
  open_curve(outcome.resumed);
  begin_episode();
  started_ = Clock::now();
  try {
    if (!outcome.resumed && cfg_.warm_start.mode != WarmStart::None) warm_begin();
    while (p_.step < cfg_.steps) {
      step_once();
      if (cfg_.log_every && p_.step % cfg_.log_every == 0) log_row();
    }
    evaluator_.stats().checkpoint();
    json eval = evaluate();
    agent_->save_policy((out_ / "policy.pt").string());
    keep_for_children();
    envs::write_training_result(out_.string(), result("ok", "", eval));
    fs::remove_all(out_ / "checkpoint");
    outcome.ok = true;
    outcome.fitness = eval["mean_fitness"].get<double>();
  } catch (const std::exception& e) {
    outcome.error = e.what();
    envs::write_training_result(out_.string(), result("failed", outcome.error, json()));
  }
  return outcome;
}

}  // namespace

TrainOutcome train(const checked::Program& program, const std::string& program_text,
                   const TrainConfig& config, const std::string& out_dir,
                   const std::function<void(const TrainProgress&)>& report) {
  try {
    Run run(program, program_text, config, out_dir, report);
    return run.execute();
  } catch (const std::exception& e) {  // before the run could start: still leave a result file
    try {
      fs::create_directories(out_dir);
      envs::TrainingResult r;
      r.status = "failed", r.error = e.what(), r.task = program.env, r.seed = config.seed;
      r.details = {{"program", program_text}};
      envs::write_training_result(out_dir, r);
    } catch (const std::exception&) {
    }
    return TrainOutcome{false, e.what(), 0, false};
  }
}

}  // namespace rv::rl
