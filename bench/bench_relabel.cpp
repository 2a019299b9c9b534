// What relabelling a replay buffer with a new reward costs, and what storing
// the reward-visible variables in float32 instead of float64 does to the
// relabelled rewards: the measurement behind the warm start's storage
// choice (issue 20, docs/evolution.md "Relabelling a replay buffer").
//
// For each task it rolls out its random baseline policy and keeps every
// step's variable slots, struct of arrays, once as float64 and once as
// float32. It then recomputes the expert reward for every stored transition
// through the batched entry: from the float64 copy in place, and from the
// float32 copy widened chunk by chunk. It prints, per task, the bytes per
// transition of each layout, the median nanoseconds per transition of each
// (numerically also the milliseconds per million transitions), and the float32 copy's error
// against the float64 recomputation: the largest relative error of a total
// and the share of totals off by more than 1e-6 relative.
//
//   build/bench/bench_relabel [TRANSITIONS]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "envs/baseline_policy.h"
#include "envs/registry.h"
#include "runtime/jit/compiled_reward.h"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int64_t kChunk = 4096;

struct Buffer {
  int64_t n = 0;
  uint32_t slots = 0;
  std::vector<double> f64;  // slot s of transition i at [s * n + i]
  std::vector<float> f32;
};

Buffer collect(const rv::envs::Task& task, int64_t n) {
  std::unique_ptr<rv::envs::Env> env = task.make_env();
  rv::envs::Policy policy = rv::envs::make_baseline_policy("random", *env, 1);
  Buffer b;
  b.n = n;
  b.slots = static_cast<uint32_t>(env->variable_count());
  b.f64.resize(static_cast<std::size_t>(n) * b.slots);
  env->reset(1);
  for (int64_t i = 0, episode = 1; i < n; ++i) {
    if (env->step(policy(env->observation())).done()) env->reset(static_cast<uint64_t>(1 + episode++));
    for (uint32_t s = 0; s < b.slots; ++s) b.f64[static_cast<std::size_t>(s * n + i)] = env->variables()[s];
  }
  b.f32.assign(b.f64.begin(), b.f64.end());
  return b;
}

// Totals from the float64 buffer, in place: one batch call over every transition.
void relabel_f64(const rv::CompiledReward& r, const Buffer& b, std::vector<double>& out) {
  r.evaluate_batch(b.f64.data(), out.data(), b.n, b.n);
}

// Totals from the float32 buffer: each chunk widened into a scratch block, then one batch call.
void relabel_f32(const rv::CompiledReward& r, const Buffer& b, std::vector<double>& scratch, std::vector<double>& outs,
                 std::vector<double>& totals) {
  for (int64_t at = 0; at < b.n; at += kChunk) {
    int64_t m = std::min(kChunk, b.n - at);
    for (uint32_t s = 0; s < b.slots; ++s) {
      const float* from = b.f32.data() + s * b.n + at;
      std::copy(from, from + m, scratch.data() + s * kChunk);
    }
    r.evaluate_batch(scratch.data(), outs.data(), m, kChunk);
    std::copy(outs.data(), outs.data() + m, totals.data() + at);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void measure(const std::string& name, int64_t n) {
  std::shared_ptr<const rv::envs::Task> task = rv::envs::load_task(name);
  const rv::CompiledReward& reward = *task->programs().expert;
  Buffer b = collect(*task, n);
  std::vector<double> exact(static_cast<std::size_t>(n) * reward.output_count());
  std::vector<double> scratch(static_cast<std::size_t>(kChunk) * b.slots);
  std::vector<double> outs(static_cast<std::size_t>(kChunk) * reward.output_count());
  std::vector<double> narrow(static_cast<std::size_t>(n));
  std::vector<double> t64, t32;
  for (int rep = 0; rep < 9; ++rep) {  // alternating, so both see the same machine load
    auto t0 = Clock::now();
    relabel_f64(reward, b, exact);
    auto t1 = Clock::now();
    relabel_f32(reward, b, scratch, outs, narrow);
    auto t2 = Clock::now();
    t64.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n));
    t32.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / static_cast<double>(n));
  }
  double worst = 0;
  int64_t off = 0;
  for (int64_t i = 0; i < n; ++i) {
    double e = exact[static_cast<std::size_t>(i)], a = narrow[static_cast<std::size_t>(i)];
    double rel = std::fabs(a - e) / std::max(std::fabs(e), 1e-12);
    if (!std::isfinite(e) || !std::isfinite(a)) rel = (std::isnan(e) && std::isnan(a)) || e == a ? 0 : INFINITY;
    worst = std::max(worst, rel);
    off += rel > 1e-6;
  }
  fmt::print("{:<10} {:>6} {:>7} {:>7} {:>9.2f} {:>9.2f} {:>11.2e} {:>9.3f}%\n", name, b.slots, 8 * b.slots,
             4 * b.slots, median(t64), median(t32), worst, 100.0 * static_cast<double>(off) / static_cast<double>(n));
}

}  // namespace

int main(int argc, char** argv) {
  int64_t n = argc > 1 ? std::atoll(argv[1]) : 200000;
  fmt::print("relabelling {} stored transitions with the expert reward (batched entry; medians of 9)\n", n);
  fmt::print("{:<10} {:>6} {:>7} {:>7} {:>9} {:>9} {:>11} {:>10}\n", "task", "slots", "B f64", "B f32", "ns f64",
             "ns f32", "f32 max rel", "f32 >1e-6");
  for (const char* task : {"loop", "pendulum"}) measure(task, n);
  fmt::print("(B: bytes per transition; ns per transition, which is also ms per million transitions;\n"
             " f32: the error of the total against the float64 recomputation)\n");
  return 0;
}
