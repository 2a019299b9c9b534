// A stand-in for `revolvec train` (issue 5) with the same command line and
// result file, for the evolution tests and the comparison script until real
// training exists:
//   rv_fake_trainer PROGRAM.rv --task NAME|DIR --steps N --seed S --out DIR [--threads T]
//
// It does not learn a policy. It rolls out fixed episodes of the task's
// baseline policies, evaluates the program on every state with the JIT
// (component statistics and non-finite counts as a trainer would record
// them), and scores it by how well its reward ranks those states like the
// task's aspects do (the mean of the aspects program's per-step scores, or
// the task's own reward when it has no aspects): fitness = (1 + Pearson
// correlation) / 2. It knows no task by name: any task folder works.
// Each of the task's aspects (its aspects.rv) is scored by how much
// more the reward follows that aspect's per-step measure than it follows the
// aspects on average (the aspects correlate with each other across these
// episodes, a good driver being good at all of them): 0.5 + 2 (rho_k -
// mean rho), clipped to [0, 1]. So a program that rewards smooth steering is
// "seen" to steer smoothly by the simulated judges, and one that ignores it
// is not. The scores are pure functions of the program, so runs are
// deterministic.
//
// A comment `# fake-trainer: MODE` in the program makes it misbehave:
// crash (abort), hang (sleep until killed), garbage (write a broken
// result.json), nan (a null fitness), noresult (exit 0 without a file),
// fail (status "failed", exit 3), flaky (fail on first attempts, the
// directories train-1, seed-<r>-1 and final-<r>-1; succeed after).
// REVOLVEC_FAKE_SLEEP_MS=N sleeps N ms first.
// --seed-noise A adds A * U(-1, 1), drawn from the seed, to the fitness:
// the luck of a seed that multi-seed fitness and re-evaluation average out.
// The warm start's arguments are honoured as far as the loop can see them:
// --set warm_start.keep_bytes=N writes a stand-in transitions.bin,
// warm_start.keep_weights=true a weights/ directory, and each --warm-from
// DIR must hold a transitions.bin (else the training fails, as a real one
// does); the parents are recorded under "warm_start" in result.json.
#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "compiler/frontend.h"
#include "compiler/support/random.h"
#include "compiler/diagnostics/render.h"
#include "envs/baseline_policy.h"
#include "envs/core/trajectory.h"
#include "envs/registry.h"
#include "envs/task/training_result.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/reward_evaluator.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Args {
  std::string program, task, out;
  int64_t steps = 0;
  uint64_t seed = 0;
  double seed_noise = 0;  // --seed-noise A: fitness + A * U(-1, 1) drawn from the seed, as a real training's luck
  std::vector<std::string> warm_from, settings;  // --warm-from DIR, --set KEY=VALUE
};

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    std::string s = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + s);
      return std::string(argv[++i]);
    };
    if (s == "--task" || s == "--env") a.task = next();
    else if (s == "--steps") a.steps = std::stoll(next());
    else if (s == "--seed") a.seed = std::stoull(next());
    else if (s == "--out") a.out = next();
    else if (s == "--threads") next();
    else if (s == "--seed-noise") a.seed_noise = std::stod(next());
    else if (s == "--warm-from") a.warm_from.push_back(next());
    else if (s == "--set") a.settings.push_back(next());
    else if (a.program.empty()) a.program = s;
    else throw std::invalid_argument("unexpected argument " + s);
  }
  if (a.program.empty() || a.task.empty() || a.out.empty()) throw std::invalid_argument("need PROGRAM --task --out");
  return a;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  double n = static_cast<double>(x.size()), mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0 || syy <= 0 || !std::isfinite(sxy / std::sqrt(sxx * syy))) return 0;
  return sxy / std::sqrt(sxx * syy);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream o(p, std::ios::binary);
  o << text;
  if (!o) throw std::runtime_error("cannot write " + p.string());
}

int fail(const Args& a, const std::string& error, int code) {
  write(fs::path(a.out) / "result.json", json{{"status", "failed"}, {"error", error}}.dump());
  std::cerr << "fake trainer: " << error << "\n";
  return code;
}

std::string directive(const std::string& text) {
  std::size_t at = text.find("# fake-trainer:");
  if (at == std::string::npos) return "";
  std::istringstream rest(text.substr(at + 15));
  std::string mode;
  rest >> mode;
  return mode;
}

// What four scripted episodes of a reward give: the reward and a quality
// signal per step, pooled, and per episode the fitness, return and length.
struct Evaluation {
  std::vector<double> rewards, quality;
  std::vector<std::vector<double>> aspects;  // per aspect measure, pooled like `rewards`
  json fitness = json::array(), returns = json::array(), lengths = json::array();
};

// The task's aspects program, where each aspect's component is among its
// outputs, and the quality signal: their mean, else the task's own reward.
struct Aspects {
  std::shared_ptr<rv::CompiledReward> program, quality;
  std::vector<std::size_t> index;
  std::vector<double> out, quality_out;

  double step(std::span<const double> v, std::vector<std::vector<double>>& series) {
    if (!program) {
      quality->evaluate(v.data(), quality_out.data());
      return quality_out[0];
    }
    program->evaluate(v.data(), out.data());
    double sum = 0;
    for (std::size_t k = 0; k < index.size(); ++k) series[k].push_back(out[index[k]]), sum += out[index[k]];
    return sum / static_cast<double>(index.size());
  }
};

Aspects task_aspects(const rv::envs::Task& task) {
  const rv::envs::TaskPrograms& p = task.programs();
  Aspects a;
  a.quality = p.env_reward;
  a.quality_out.resize(a.quality->output_count());
  if (!p.aspects || task.spec().aspects.empty()) return a;
  a.program = p.aspects;
  const std::vector<std::string>& names = a.program->output_names();
  for (const rv::envs::AspectMeasure& m : task.spec().aspects) {
    a.index.push_back(static_cast<std::size_t>(std::find(names.begin(), names.end(), m.component) - names.begin()));
  }
  a.out.resize(names.size());
  return a;
}

Evaluation evaluate(const Args& a, const rv::envs::Task& task, rv::RewardEvaluator& eval, Aspects& aspects) {
  std::unique_ptr<rv::envs::Env> env = task.make_env();
  Evaluation out;
  out.aspects.resize(aspects.index.size());
  const char* policies[] = {"scripted", "random", "scripted", "zero"};
  for (int e = 0; e < 4; ++e) {
    std::string kind = policies[e];
    if (kind == "scripted" && !task.has_scripted_policy()) kind = "random";
    auto policy = rv::envs::make_baseline_policy(kind, *env, 11 + static_cast<uint64_t>(e));
    env->reset(100 + static_cast<uint64_t>(e));
    rv::envs::Trajectory t = rv::envs::Trajectory::begin(*env, 100 + static_cast<uint64_t>(e), 0);
    double ret = 0;
    std::vector<double> er, eq;
    for (int s = 0; s < 300 && !env->episode_over(); ++s) {
      std::vector<double> act = policy(env->observation());
      rv::envs::StepResult sr = env->step(act);
      if (e == 0) t.record(*env, act, sr);
      double rw = eval.step(env->variables());
      ret += rw;
      er.push_back(rw);
      eq.push_back(aspects.step(env->variables(), out.aspects));
    }
    eval.end_episode();
    if (e == 0) rv::envs::save_trajectory(t, (fs::path(a.out) / "eval_0.traj").string());
    out.rewards.insert(out.rewards.end(), er.begin(), er.end());
    out.quality.insert(out.quality.end(), eq.begin(), eq.end());
    out.fitness.push_back(0.5 * (1 + pearson(er, eq)));
    out.returns.push_back(ret);
    out.lengths.push_back(er.size());
  }
  return out;
}

// The failure the program's `# fake-trainer: MODE` line asks for, if any:
// an exit code, or nothing to go on normally.
std::optional<int> act_out(const Args& a, const std::string& mode) {
  if (mode == "crash") std::abort();
  if (mode == "hang") std::this_thread::sleep_for(std::chrono::hours(24));
  if (mode == "noresult") return 0;
  if (mode == "garbage") return write(fs::path(a.out) / "result.json", "{\"status\": \"ok\", \"fitn"), 0;
  if (mode == "fail") return fail(a, "the fake trainer was told to fail", 3);
  std::string dir = fs::path(a.out).filename().string();
  bool first_attempt = dir.size() >= 2 && dir.compare(dir.size() - 2, 2, "-1") == 0;  // train-1, seed-2-1, final-0-1
  if (mode == "flaky" && first_attempt) return fail(a, "flaky: first attempt fails", 4);
  return std::nullopt;
}

int run(const Args& a) {
  std::ifstream in(a.program);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (const char* ms = std::getenv("REVOLVEC_FAKE_SLEEP_MS")) {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atoi(ms)));
  }
  std::string mode = directive(text);
  if (std::optional<int> code = act_out(a, mode)) return *code;
  for (const std::string& d : a.warm_from) {
    if (!fs::exists(fs::path(d) / "transitions.bin")) return fail(a, "cannot warm-start from " + d + ": transitions.bin does not exist", 1);
  }

  std::shared_ptr<const rv::envs::Task> task = rv::envs::load_task(a.task);
  rv::FrontendResult r = rv::check_text(a.program, text, task->schemas());
  if (!r.ok()) return fail(a, rv::render_text(r.diags.sorted(), r.source ? &*r.source : nullptr, a.program), 1);
  if (r.checked->env != task->name()) return fail(a, "the program is for " + r.checked->env, 1);
  rv::CompiledReward reward = rv::compile_reward(*r.checked, {rv::OptLevel::O0, false});
  rv::RewardEvaluator eval(reward, {}, 1);
  Aspects aspects = task_aspects(*task);
  Evaluation ev = evaluate(a, *task, eval, aspects);
  eval.stats().checkpoint();
  double fit = 0.5 * (1 + pearson(ev.rewards, ev.quality));
  json aspect_scores = json::object();
  const std::vector<rv::envs::AspectMeasure>& measures = task->spec().aspects;
  std::vector<double> rho;
  for (const std::vector<double>& series : ev.aspects) rho.push_back(pearson(ev.rewards, series));
  double mean_rho = rho.empty() ? 0 : std::accumulate(rho.begin(), rho.end(), 0.0) / static_cast<double>(rho.size());
  for (std::size_t k = 0; k < rho.size(); ++k) {
    aspect_scores[measures[k].label] = std::clamp(0.5 + 2 * (rho[k] - mean_rho), 0.0, 1.0);
  }
  write(fs::path(a.out) / "policy.pt", "fake policy\n");
  write(fs::path(a.out) / "curve.csv", "step,return\n0,0\n");
  rv::envs::TrainingResult result;
  result.task = task->name(), result.steps = a.steps, result.seed = a.seed;
  if (a.seed_noise > 0) fit += a.seed_noise * rv::Rng(a.seed).uniform(-1.0, 1.0);
  result.fitness = mode == "nan" ? std::nan("") : fit;
  result.episode_fitness = ev.fitness.get<std::vector<double>>();
  result.component_stats = eval.stats().to_json();
  result.nonfinite_replacements = eval.nonfinite_replacements();
  result.steps_per_second = 1000.0, result.wall_seconds = 0.1;
  result.trajectories = {"eval_0.traj"}, result.policy = "policy.pt", result.curve = "curve.csv";
  for (const auto& [label, score] : aspect_scores.items()) result.aspects[label] = score.get<double>();
  result.details["evaluation"] = {{"episodes", 4}, {"returns", ev.returns}, {"lengths", ev.lengths}};
  if (!a.warm_from.empty()) result.details["warm_start"] = {{"parents", a.warm_from}};
  for (const std::string& s : a.settings) {
    if (s.rfind("warm_start.keep_bytes=", 0) == 0) write(fs::path(a.out) / "transitions.bin", "fake transitions\n");
    if (s == "warm_start.keep_weights=true") {
      fs::create_directories(fs::path(a.out) / "weights");
      write(fs::path(a.out) / "weights" / "a.pt", "fake weights\n");
    }
  }
  rv::envs::write_training_result(a.out, result);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  try {
    a = parse_args(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "fake trainer: " << e.what() << "\n";
    return 2;
  }
  try {
    return run(a);
  } catch (const std::exception& e) {
    return fail(a, e.what(), 1);
  }
}
