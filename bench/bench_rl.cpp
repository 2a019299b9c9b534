// Training speed: SAC updates/s at the humanoid's sizes (376 -> 256 -> 256 ->
// 17, batch 256), DQN updates/s (the driving agent, batch 32), acting on one
// observation through Eigen against LibTorch, and end-to-end training steps/s
// (environment, acting, reward program, learning) with the share of the time
// the reward program takes. `--python FILE` (bench/rl_python.py's output)
// adds the PyTorch reference's numbers beside each row.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "compiler/frontend.h"
#include "envs/registry.h"
#include "envs/schemas.h"
#include "rl/agent.h"
#include "rl/torch_nets.h"
#include "rl/trainer.h"

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Median over `reps` timings of `n` calls, as calls per second.
template <class F>
double median_rate(int reps, int n, F&& f) {
  std::vector<double> rates;
  for (int r = 0; r < reps; ++r) {
    Clock::time_point t = Clock::now();
    for (int k = 0; k < n; ++k) f();
    rates.push_back(n / seconds_since(t));
  }
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

std::vector<float> random_vector(rv::Rng& rng, std::size_t n) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.normal());
  return v;
}

double sac_updates_per_second(rv::Rng& rng) {
  rv::rl::SacConfig c;
  c.buffer_size = 20000;
  rv::rl::Sac sac(376, std::vector<double>(17, -0.4), std::vector<double>(17, 0.4), c, 1);
  std::vector<double> a(17);
  for (int k = 0; k < 2000; ++k) {
    std::vector<float> o = random_vector(rng, 376);
    for (double& x : a) x = rng.uniform(-0.4, 0.4);
    sac.store(o, a, static_cast<float>(rng.normal()), random_vector(rng, 376), false);
  }
  for (int k = 0; k < 5; ++k) sac.train(rng);
  return median_rate(5, 20, [&] { sac.train(rng); });
}

double dqn_updates_per_second(rv::Rng& rng) {
  rv::rl::DqnConfig c;
  c.train_every = 1;
  c.learning_starts = 0;
  rv::rl::Dqn dqn(28, 66, c, 1);
  for (int k = 0; k < 5000; ++k) {
    dqn.store(random_vector(rng, 28), static_cast<int>(rng.below(66)), static_cast<float>(rng.normal()),
              random_vector(rng, 28), false);
  }
  for (int k = 0; k < 20; ++k) dqn.train(0.5, rng);
  return median_rate(5, 300, [&] { dqn.train(0.5, rng); });
}

// Microseconds to act on one humanoid observation: Eigen (what the trainer
// does) and the same actor's forward pass through LibTorch.
std::pair<double, double> acting_us(rv::Rng& rng) {
  rv::rl::SacConfig c;
  c.buffer_size = 10;
  c.learning_starts = 0;
  rv::rl::Sac sac(376, std::vector<double>(17, -0.4), std::vector<double>(17, 0.4), c, 1);
  std::vector<float> o = random_vector(rng, 376);
  std::vector<double> a(17);
  double eigen = 1e6 / median_rate(5, 4000, [&] { sac.act(o, a, false, false, rng); });
  rv::rl::Mlp torch_actor(376, std::vector<int>{256, 256}, 34);
  torch::NoGradGuard no_grad;
  torch::Tensor x = torch::from_blob(o.data(), {1, 376}).clone();
  for (int k = 0; k < 100; ++k) torch_actor->forward(x);
  return {eigen, 1e6 / median_rate(5, 2000, [&] { torch_actor->forward(x); })};
}

json train_once(const std::string& env, uint64_t steps, const std::vector<std::string>& settings) {
  std::shared_ptr<const rv::envs::Task> task = rv::envs::load_task(env);
  rv::FrontendResult r = rv::check_text(env + "/expert.rv", task->expert_program(), task->schemas());
  rv::rl::TrainConfig c;
  c.steps = steps;
  c.eval_episodes = 1;
  c.record_episodes = 0;
  c.checkpoint_every = 0;
  for (const std::string& s : settings) rv::rl::set_config_value(c, s);
  std::string out = (std::filesystem::temp_directory_path() / ("bench_rl_" + env)).string();
  std::filesystem::remove_all(out);
  rv::rl::TrainOutcome o = rv::rl::train(*r.checked, task->expert_program(), c, out);
  if (!o.ok) throw std::runtime_error(o.error);
  std::ifstream in(out + "/result.json");
  return json::parse(in);
}

double loop_seconds(const json& r) {
  const json& t = r["time_breakdown"];
  return t["act"].get<double>() + t["env"].get<double>() + t["reward"].get<double>() + t["learn"].get<double>();
}

// Training-loop steps/s once learning runs (the reference learns from its
// first step): two runs that differ only in length, so the difference of
// their loop times is `extra` steps of acting, simulating, the reward and
// learning. `r` keeps the longer run for the reward's share.
double learning_steps_per_second(const std::string& env, uint64_t base, uint64_t extra,
                                 const std::vector<std::string>& settings, json& r) {
  json a = train_once(env, base, settings);
  r = train_once(env, base + extra, settings);
  return static_cast<double>(extra) / (loop_seconds(r) - loop_seconds(a));
}

std::string py(const json& p, const char* key, const char* fmt_spec = "{:.0f}") {
  if (p.is_null() || !p.contains(key)) return "-";
  return fmt::format(fmt::runtime(fmt_spec), p[key].get<double>());
}

}  // namespace

int main(int argc, char** argv) {
  json p;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--python") {
      std::ifstream in(argv[i + 1]);
      p = json::parse(in);
    }
  }
  rv::rl::set_torch_threads(1);
  rv::Rng rng(7);
  double blas = rv::rl::measure_matmul_gflops();
  double sac = sac_updates_per_second(rng), dqn = dqn_updates_per_second(rng);
  auto [eigen_us, torch_us] = acting_us(rng);
  json h, d;
  double sac_steps = learning_steps_per_second("humanoid", 500, 1000, {"sac.learning_starts=256"}, h);
  double dqn_steps = learning_steps_per_second("driving", 2000, 20000, {}, d);
  auto share = [](const json& r) { return 100.0 * r["time_breakdown"]["reward"].get<double>() / loop_seconds(r); };
  std::printf("One thread, OpenBLAS matmul %.1f GFLOP/s.\n\n", blas);
  std::printf("| measure | revolvec (C++) | PyTorch reference | ratio |\n|---|---|---|---|\n");
  auto row = [&](const char* name, double ours, const char* key, bool lower_is_better = false) {
    std::string ref = py(p, key, "{:.1f}");
    std::string ratio = ref == "-" ? "-"
                                   : fmt::format("{:.2f}x", lower_is_better ? p[key].get<double>() / ours
                                                                            : ours / p[key].get<double>());
    std::printf("| %s | %.1f | %s | %s |\n", name, ours, ref.c_str(), ratio.c_str());
  };
  row("SAC updates/s (376-256-256-17, batch 256)", sac, "sac_updates_per_second");
  row("DQN updates/s (28-256-[128x2]-66, batch 32)", dqn, "dqn_updates_per_second");
  row("acting on one observation, us (humanoid actor)", eigen_us, "acting_us", true);
  row("SAC end-to-end steps/s (humanoid, one update per step)", sac_steps, "sac_end_to_end_steps_per_second");
  row("DQN end-to-end steps/s (driving, one update per 5 steps)", dqn_steps, "dqn_end_to_end_steps_per_second");
  std::printf("\nLibTorch acting on one observation: %.1f us (Eigen: %.1f us).\n", torch_us, eigen_us);
  std::printf("Share of a training step spent in the reward program: humanoid %.3f%%, driving %.3f%%.\n",
              share(h), share(d));
  return 0;
}
