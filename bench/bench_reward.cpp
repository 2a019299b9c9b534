// Per-step reward cost: the JIT (O0, O2) against the same reward written by
// hand in C++ and against the reference interpreter, the batched entry at
// N = 1, 64, 1024, and compile latency from source text to callable. With
// `--python FILE` (written by bench/reward_python.py) the tables gain the
// Python/numpy columns of the paper's method. Medians of repeated runs;
// bench/run.sh runs everything in one go.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/handwritten_batch.h"
#include "bench/handwritten_rewards.h"
#include "bench/mvec_floor.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "envs/baseline_policy.h"
#include "envs/registry.h"
#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Reward {
  const char* file;
  const char* label;
  void (*handwritten)(const double*, double*);
};

const Reward kRewards[] = {
    {"box13_revolve_driving", "driving (box 13)", rv::bench::box13_handwritten},
    {"box15_revolve_humanoid", "humanoid (box 15)", rv::bench::box15_handwritten},
    {"box17_revolve_door", "door (box 17)", rv::bench::box17_handwritten},
};

// Benchmarks read their programs from the source tree; a missing file or a
// program that does not check ends the run with the reason, not a crash.
[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "bench_reward: %s\n", message.c_str());
  std::exit(2);
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail("cannot read " + path + " (run from the repository root, or pass --examples DIR)");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

rv::checked::Program checked(const std::string& name, const std::string& text,
                             const rv::FrontendOptions& fo = {}) {
  rv::FrontendResult r = rv::check_text(name, text, rv::envs::builtin_schemas(), fo);
  if (!r.checked || !r.ok()) {
    const rv::SourceFile* source = r.source ? &*r.source : nullptr;
    fail(name + " does not check:\n" + rv::render_text(r.diags.sorted(), source, name));
  }
  return std::move(*r.checked);
}

// 1024 states of the task as its simulator produces them: the variables
// after each step of a random policy, episode after episode.
std::vector<std::vector<double>> inputs(const rv::Schema& schema, uint64_t seed) {
  std::unique_ptr<rv::envs::Env> env = rv::envs::make_env(schema.name);
  rv::envs::Policy policy = rv::envs::make_baseline_policy("random", *env, seed);
  if (env->variable_count() != schema.slot_count) fail(schema.name + ": the simulator's variables are not the schema's");
  std::vector<std::vector<double>> out;
  env->reset(seed);
  for (uint64_t episode = 1; out.size() < 1024;) {
    if (env->step(policy(env->observation())).done()) env->reset(seed + episode++);
    out.emplace_back(env->variables().begin(), env->variables().end());
  }
  return out;
}

using StepFn = void (*)(const double*, double*);

// Median ns of one run of each closure, measured in alternation (rep by rep)
// so that all of them see the same machine load.
std::vector<double> alternating_medians(const std::vector<std::function<void()>>& runs, int reps) {
  std::vector<std::vector<double>> samples(runs.size());
  for (int rep = 0; rep < reps; ++rep) {
    for (std::size_t f = 0; f < runs.size(); ++f) {
      auto t0 = Clock::now();
      runs[f]();
      samples[f].push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count());
    }
  }
  std::vector<double> medians;
  for (std::vector<double>& s : samples) {
    std::sort(s.begin(), s.end());
    medians.push_back(s[s.size() / 2]);
  }
  return medians;
}

// Median ns per call of `call` over 15 runs of `calls` calls.
template <class F>
double median_ns_per_call(F call, int calls) {
  return alternating_medians({[&] { for (int i = 0; i < calls; ++i) call(i); }}, 15)[0] / calls;
}

// Median ns per call of each step function, in alternation.
std::vector<double> per_call(const std::vector<std::vector<double>>& in, const std::vector<StepFn>& fns) {
  const int calls = 200000;
  double out[16];
  double sink = 0;
  std::vector<std::function<void()>> runs;
  for (StepFn fn : fns) {
    runs.push_back([&, fn] {
      for (int i = 0; i < calls; ++i) {
        fn(in[i & 1023].data(), out);
        sink += out[0];
      }
    });
  }
  std::vector<double> ns = alternating_medians(runs, 21);
  if (sink == 12345.678) std::puts("");  // keeps the calls alive
  for (double& x : ns) x /= calls;
  return ns;
}

double per_call_interp(const std::vector<std::vector<double>>& in, const rv::Interpreter& interp) {
  std::vector<double> out(interp.output_count());
  return median_ns_per_call([&](int i) { interp.evaluate(in[i & 1023], out); }, 20000);
}

// The first n states in struct-of-arrays layout: slot s of state i at [s * n + i].
std::vector<double> to_soa(const std::vector<std::vector<double>>& in, uint32_t slots, int n) {
  std::vector<double> soa(static_cast<std::size_t>(slots) * n);
  for (int i = 0; i < n; ++i) {
    for (uint32_t s = 0; s < slots; ++s) soa[s * n + i] = in[i][s];
  }
  return soa;
}

double per_env_batched(const std::vector<std::vector<double>>& in, const rv::CompiledReward& r, int n) {
  std::vector<double> soa = to_soa(in, r.slot_count(), n), out(r.output_count() * n);
  int calls = std::max(1, 2000000 / std::max(n, 16) / 8);
  return median_ns_per_call([&](int) { r.evaluate_batch(soa.data(), out.data(), n, n); }, calls) / n;
}

// Units in the last place between a and b (0 for equal bits or two NaNs).
double ulps(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0 : HUGE_VAL;
  if (a == b) return 0;
  return std::fabs(a - b) / (std::nextafter(std::fabs(a), HUGE_VAL) - std::fabs(a));
}

// The JIT's batch outputs against the hand-written ones for the same
// input: the largest difference in ulp, up to the batch path's few ulp
// (another host's vector calls); the bench stops beyond that.
double worst_ulps(const std::vector<double>& jit_out, const std::vector<double>& hand_out, int n) {
  double worst = 0;
  for (std::size_t k = 0; k < jit_out.size(); ++k) {
    worst = std::max(worst, ulps(jit_out[k], hand_out[k]));
    if (worst > 16) {
      fail(fmt::format("hand-written box 13 batch differs from the JIT at output {} of environment {}: {} vs {}",
                       k / n, k % n, hand_out[k], jit_out[k]));
    }
  }
  return worst;
}

using HandBatch = void (*)(const double*, double*, long, bool);

// The hand-written builds of box 13 batched: g++'s, and clang 16's when the
// bench was built with it.
std::vector<std::pair<const char*, HandBatch>> hand_builds() {
  std::vector<std::pair<const char*, HandBatch>> builds = {{"g++", rv::bench::box13_avx512_batch}};
#ifdef REVOLVEC_CLANG_HAND
  builds.emplace_back("clang 16", rv::bench::box13_avx512_batch_clang);
#endif
  return builds;
}

// The table of box13_against_hand: per exp form, the JIT's time, each
// hand-written build's, and the JIT's ratio to the fastest build.
std::string hand_table(const std::vector<double>& ns, const std::vector<std::pair<const char*, HandBatch>>& builds,
                       const std::string agree[2]) {
  std::string head = "| exp | JIT O2 |", rule = "|---|---|";
  for (const auto& build : builds) head += fmt::format(" hand-written, {} -O2 |", build.first), rule += "---|";
  std::string text = fmt::format("\nBox 13 at N = 1024, ns per environment, in alternation, against the same reward\n"
                                 "hand-written with AVX-512 intrinsics, by how exp is computed:\n\n"
                                 "{} JIT / fastest hand-written | outputs |\n{}---|---|\n", head, rule);
  const char* forms[2] = {"written out (batch_exp.h, the default)", "libmvec 8-wide calls (inline_exp off)"};
  for (std::size_t f = 0; f < 2; ++f) {
    const double* row = ns.data() + f * (builds.size() + 1);
    std::string cells;
    for (std::size_t b = 1; b <= builds.size(); ++b) cells += fmt::format(" {:.2f} |", row[b]);
    double fastest = *std::min_element(row + 1, row + 1 + builds.size());
    text += fmt::format("| {} | {:.2f} |{} {:.2f} | {} |\n", forms[f], row[0], cells, row[0] / fastest, agree[f]);
  }
  return text;
}

// Box 13 at N = 1024, in alternation: the JIT's batch entry against the same
// reward hand-written with AVX-512 intrinsics (each build of it), once with
// exp written out (batch_exp.h, the JIT's default) and once with libmvec's
// 8-wide exp (CompileOptions::inline_exp off). Every pair's outputs must
// first agree. Empty without AVX-512.
std::string box13_against_hand(const std::vector<std::vector<double>>& in, const rv::checked::Program& p) {
  if (!__builtin_cpu_supports("avx512f")) return "";
  const int n = 1024, passes = 100;
  rv::CompileOptions mvec_options;
  mvec_options.inline_exp = false;
  const rv::CompiledReward written = rv::compile_reward(p), mvec = rv::compile_reward(p, mvec_options);
  const auto builds = hand_builds();
  std::vector<double> soa = to_soa(in, written.slot_count(), n);
  std::vector<double> jit_out(written.output_count() * n), hand_out(jit_out.size());
  std::string agree[2];
  for (int libmvec = 0; libmvec < 2; ++libmvec) {
    (libmvec ? mvec : written).evaluate_batch(soa.data(), jit_out.data(), n, n);
    double worst = 0;
    for (const auto& build : builds) {
      build.second(soa.data(), hand_out.data(), n, libmvec);
      worst = std::max(worst, worst_ulps(jit_out, hand_out, n));
    }
    agree[libmvec] = worst == 0 ? "bit for bit" : fmt::format("within {:.0f} ulp", worst);
  }
  // All write into the same buffer, so that all see the same placement of
  // loads against stores (with separate buffers the ratio moved between
  // 0.7 and 1.1 from run to run).
  double* out = jit_out.data();
  std::vector<std::function<void()>> runs;
  for (int libmvec = 0; libmvec < 2; ++libmvec) {
    const rv::CompiledReward& r = libmvec ? mvec : written;
    runs.push_back([&soa, out, &r] { for (int q = 0; q < passes; ++q) r.evaluate_batch(soa.data(), out, n, n); });
    for (const auto& build : builds) {
      HandBatch f = build.second;
      runs.push_back([&soa, out, f, libmvec] { for (int q = 0; q < passes; ++q) f(soa.data(), out, n, libmvec); });
    }
  }
  std::vector<double> ns = alternating_medians(runs, 31);
  for (double& x : ns) x /= passes * n;
  return hand_table(ns, builds, agree);
}

struct Latency {
  double p50_ms, p95_ms;
};

Latency percentiles(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[static_cast<std::size_t>(0.95 * static_cast<double>(ms.size() - 1))]};
}

// Source text to callable: parse, check, lower, JIT. Each round renames the
// program, which changes its checked form and so defeats the compile cache.
// `batch_ms`, when given, gets the time of each program's first batched
// call (one environment), which compiles the batch entry; those rounds are
// for the batch entry only, since a 15-30 ms batch compile between step
// compiles makes the next step compile 15-25% slower (docs/performance.md),
// and training never compiles a batch entry.
Latency compile_latency(const std::string& text, rv::CompileOptions options, int count,
                        std::vector<double>* batch_ms = nullptr) {
  static int serial = 0;
  std::vector<double> ms;
  for (int k = 0; k < count; ++k) {
    auto t0 = Clock::now();
    rv::FrontendOptions fo;
    fo.lint = false;
    rv::checked::Program p = checked("b.rv", text, fo);
    p.name += std::to_string(serial++);
    rv::CompiledReward c = rv::compile_reward(p, options);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (batch_ms) {
      std::vector<double> in(c.slot_count(), 0.5), out(c.output_count());
      auto t1 = Clock::now();
      c.evaluate_batch(in.data(), out.data(), 1, 1);
      batch_ms->push_back(std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
    }
  }
  return percentiles(std::move(ms));
}

// `--compile-only ROUNDS [--level O0|O2]`: nothing but compile latency, for
// a profiler.
int compile_only(const std::string& dir, int rounds, const std::string& level) {
  std::printf("| reward | level | p50 | p95 |\n|---|---|---|---|\n");
  for (const Reward& rw : kRewards) {
    std::string text = read(dir + "/" + rw.file + ".rv");
    for (rv::OptLevel l : {rv::OptLevel::O0, rv::OptLevel::O2}) {
      const char* name = l == rv::OptLevel::O0 ? "O0" : "O2";
      if (!level.empty() && level != name) continue;
      Latency lat = compile_latency(text, {l}, rounds);
      std::printf("| %s | %s | %.2f | %.2f |\n", rw.label, name, lat.p50_ms, lat.p95_ms);
    }
  }
  return 0;
}

std::string cell(const nlohmann::json& py, const std::string& reward, const std::string& key) {
  if (py.is_null() || !py.contains(reward) || !py[reward].contains(key)) return "-";
  return fmt::format("{:.0f}", py[reward][key].get<double>());
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "examples/paper";
  nlohmann::json py;
  int profile_rounds = 0;
  std::string profile_level;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--python") py = nlohmann::json::parse(read(argv[i + 1]));
    if (std::string(argv[i]) == "--examples") dir = argv[i + 1];
    if (std::string(argv[i]) == "--compile-only") profile_rounds = std::stoi(argv[i + 1]);
    if (std::string(argv[i]) == "--level") profile_level = argv[i + 1];
  }
  if (profile_rounds > 0) return compile_only(dir, profile_rounds, profile_level);
  std::printf("### ns per call (one environment step)\n\n");
  std::printf("| reward | hand-written C++ -O2 | JIT O2 | JIT O0 | interpreter | Python/numpy | JIT O2 / C++ | Python / JIT O2 |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::string batched_rows, latency_rows, box13_note;
  for (const Reward& rw : kRewards) {
    std::string text = read(dir + "/" + rw.file + ".rv");
    const rv::checked::Program p = checked(rw.file, text);
    auto in = inputs(*rv::envs::builtin_schemas().find(p.env), 1);
    rv::CompiledReward o2 = rv::compile_reward(p, {rv::OptLevel::O2});
    rv::CompiledReward o0 = rv::compile_reward(p, {rv::OptLevel::O0});
    rv::Interpreter interp(p);
    std::vector<double> ns = per_call(in, {rw.handwritten, o2.step_function(), o0.step_function()});
    double hand = ns[0], jit2 = ns[1], jit0 = ns[2], it = per_call_interp(in, interp);
    std::string pyc = cell(py, rw.file, "per_call_ns");
    std::string ratio = pyc == "-" ? "-" : fmt::format("{:.0f}x", py[rw.file]["per_call_ns"].get<double>() / jit2);
    std::printf("| %s | %.1f | %.1f | %.1f | %.0f | %s | %.2f | %s |\n", rw.label, hand, jit2, jit0, it,
                pyc.c_str(), jit2 / hand, ratio.c_str());
    batched_rows += fmt::format("| {} | {:.2f} | {:.2f} | {:.2f} | {} | {} |\n", rw.label,
                                per_env_batched(in, o2, 1), per_env_batched(in, o2, 64),
                                per_env_batched(in, o2, 1024), cell(py, rw.file, "batched_64_ns"),
                                cell(py, rw.file, "batched_1024_ns"));
    if (rw.handwritten == rv::bench::box13_handwritten) box13_note = box13_against_hand(in, p);
    std::vector<double> batch_ms, mvec_batch_ms;
    Latency l0 = compile_latency(text, {rv::OptLevel::O0}, 60);
    Latency l2 = compile_latency(text, {rv::OptLevel::O2}, 60);
    compile_latency(text, {rv::OptLevel::O2}, 30, &batch_ms);
    rv::CompileOptions mvec;
    mvec.inline_exp = false;
    compile_latency(text, mvec, 30, &mvec_batch_ms);
    Latency lb = percentiles(batch_ms), lm = percentiles(mvec_batch_ms);
    latency_rows += fmt::format("| {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n", rw.label,
                                l0.p50_ms, l0.p95_ms, l2.p50_ms, l2.p95_ms, lb.p50_ms, lb.p95_ms, lm.p50_ms);
  }
  std::printf("\n### ns per environment, batched (JIT O2, struct of arrays, vector math)\n\n");
  std::printf("| reward | N = 1 | N = 64 | N = 1024 | numpy N = 64 | numpy N = 1024 |\n|---|---|---|---|---|---|\n%s",
              batched_rows.c_str());
  std::printf("%s", box13_note.c_str());
  if (__builtin_cpu_supports("avx2")) {
    std::printf("\nFloor for box 13 at N = 1024: its three exp and one sqrt per environment through\n"
                "libmvec's vector calls, nothing else: AVX2 (4 wide) %.2f ns", exp3_sqrt_floor_ns(1024, 4));
    if (__builtin_cpu_supports("avx512f")) std::printf(", AVX-512 (8 wide, what the JIT calls with inline_exp off) %.2f ns", exp3_sqrt_floor_ns(1024, 8));
    std::printf(" per environment.\n");
  }
  std::printf("\n### compile latency, source text to callable (ms, after the first compile)\n\n");
  std::printf("The step entry; the batch entry is compiled on the first batched call (last three columns, O2;\n"
              "the last with libmvec's exp instead of the written-out one).\n\n");
  std::printf("| reward | O0 p50 | O0 p95 | O2 p50 | O2 p95 | O2 batch entry p50 | p95 | libmvec exp p50 |\n"
              "|---|---|---|---|---|---|---|---|\n%s", latency_rows.c_str());
  return 0;
}
