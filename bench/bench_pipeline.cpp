// What the JIT's short O2 step pipelines cost in code speed and save in
// compile time, against LLVM's whole per-module O2 pipeline
// (CompileOptions::whole_pipeline), on generated programs for the driving,
// humanoid and door schemas. The programs are the differential tests'
// (compiler/generate), so they hold every built-in, long and short
// vectors, slices and branches, not only the shapes of the paper's rewards.
//
// The paper's programs (examples/paper) are compared the same way, in a
// table of their own.
//
// For each program: five compiles of each kind, alternating, then ns per
// call of each, measured in alternation so that both see the same machine
// load. Prints the geometric mean and the extremes of the per-call ratio,
// the programs more than 15% apart, and the compile-time medians.
//
//   build/bench/bench_pipeline [PROGRAMS_PER_SCHEMA [EXAMPLES_DIR]]   (60, examples/paper)
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compiler/frontend.h"
#include "compiler/generate/random_program.h"
#include "compiler/support/random.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"
#include "runtime/jit/codegen.h"
#include "runtime/jit/compiled_reward.h"

namespace {

using Clock = std::chrono::steady_clock;
using Inputs = std::vector<std::vector<double>>;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Median over 7 repetitions of 20,000 calls.
double ns_per_call(const rv::CompiledReward& c, const Inputs& in) {
  std::vector<double> out(c.output_count()), samples;
  for (int rep = 0; rep < 7; ++rep) {
    auto t0 = Clock::now();
    for (int i = 0; i < 20000; ++i) c.evaluate(in[i & 255].data(), out.data());
    samples.push_back(ms_since(t0) * 1e6 / 20000);
  }
  std::sort(samples.begin(), samples.end());
  return samples[3];
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Totals {
  std::vector<double> ratios;  // short ns / whole ns
  std::vector<double> short_ms[2], whole_ms[2];  // [0]: straight-line step code, [1]: with loops
};

// Whether the step code has loops (a vector operation too long to write
// out), which decides the step pipeline: the code generator's own answer.
bool has_loops(const rv::checked::Program& program) {
  llvm::LLVMContext context;
  return rv::jit::build_module(program, context, "probe", rv::jit::Entry::Step).has_loops;
}

// Compiles one program both ways and times both, rounds interleaved.
void compare(const rv::checked::Program& program, const Inputs& in, const char* label, Totals& t) {
  rv::checked::Program a = rv::checked::clone(program), b = rv::checked::clone(program);
  a.name += "_short";  // distinct names: distinct cache entries
  b.name += "_whole";
  rv::CompileOptions whole;
  whole.whole_pipeline = true;
  int loops = has_loops(program) ? 1 : 0;
  std::vector<double> short_ms, whole_ms;
  std::optional<rv::CompiledReward> s, w;  // the last compile of each kind, timed per call below
  for (int k = 0; k < 5; ++k) {  // distinct names each time: no cache hits
    a.name += "x";
    b.name += "x";
    s.reset();  // the previous code is freed outside the timings
    w.reset();
    auto t0 = Clock::now();
    s.emplace(rv::compile_reward(a));
    short_ms.push_back(ms_since(t0));
    t0 = Clock::now();
    w.emplace(rv::compile_reward(b, whole));
    whole_ms.push_back(ms_since(t0));
  }
  t.short_ms[loops].push_back(median(short_ms));
  t.whole_ms[loops].push_back(median(whole_ms));
  double ns_short = 0, ns_whole = 0;
  for (int round = 0; round < 3; ++round) {
    ns_short += ns_per_call(*s, in);
    ns_whole += ns_per_call(*w, in);
  }
  double ratio = ns_short / ns_whole;
  t.ratios.push_back(ratio);
  if (ratio > 1.15 || ratio < 0.87) {
    std::printf("| %s | %.1f | %.1f | %.2f |\n", label, ns_short / 3, ns_whole / 3, ratio);
  }
}

void print_totals(Totals& t) {
  double log_sum = 0;
  for (double r : t.ratios) log_sum += std::log(r);
  std::sort(t.ratios.begin(), t.ratios.end());
  std::printf("\n| programs | per-call short / whole, geomean | best | worst |\n|---|---|---|---|\n"
              "| %zu | %.3f | %.2f | %.2f |\n",
              t.ratios.size(), std::exp(log_sum / static_cast<double>(t.ratios.size())), t.ratios.front(),
              t.ratios.back());
  std::printf("\n| step code | programs | compile p50, short pipeline (ms) | whole pipeline (ms) |\n|---|---|---|---|\n");
  const char* kinds[2] = {"straight-line", "with loops"};
  for (int k = 0; k < 2; ++k) {
    if (t.short_ms[k].empty()) continue;
    std::printf("| %s | %zu | %.2f | %.2f |\n", kinds[k], t.short_ms[k].size(), median(t.short_ms[k]),
                median(t.whole_ms[k]));
  }
}

Inputs random_inputs(uint32_t slots, rv::Rng& rng) {
  auto value = [&rng]() { return rng.uniform(-2.0, 2.0); };
  Inputs in(256, std::vector<double>(slots));
  for (std::vector<double>& row : in) {
    for (double& x : row) x = value();
  }
  return in;
}

void generated(int per_schema, rv::Rng& rng) {
  Totals t;
  std::printf("## Generated programs\n\nMore than 15%% apart:\n\n"
              "| program | short ns | whole ns | short / whole |\n|---|---|---|---|\n");
  for (const char* env : {"driving", "humanoid", "door"}) {
    const rv::Schema& schema = *rv::envs::builtin_schemas().find(env);
    for (int seed = 1; seed <= per_schema; ++seed) {
      std::string text = rv::syntax::print_program(rv::random_program(schema, seed));
      rv::FrontendOptions fo;
      fo.lint = false;
      rv::FrontendResult r = rv::check_text("generated.rv", text, rv::envs::builtin_schemas(), fo);
      if (!r.ok()) continue;  // the generator promises clean programs; a test holds it to that
      std::string label = std::string(env) + " seed " + std::to_string(seed);
      compare(*r.checked, random_inputs(r.checked->slot_count, rng), label.c_str(), t);
    }
  }
  print_totals(t);
}

void paper(const std::string& dir, rv::Rng& rng) {
  Totals t;
  std::printf("\n## The paper's programs (%s)\n\nMore than 15%% apart:\n\n"
              "| program | short ns | whole ns | short / whole |\n|---|---|---|---|\n", dir.c_str());
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".rv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& file : files) {
    rv::FrontendResult r = rv::check_file(file.string(), rv::envs::builtin_schemas());
    if (!r.ok()) {
      std::fprintf(stderr, "bench_pipeline: %s does not check; left out\n", file.c_str());
      continue;
    }
    compare(*r.checked, random_inputs(r.checked->slot_count, rng), file.stem().c_str(), t);
  }
  print_totals(t);
}

}  // namespace

int main(int argc, char** argv) {
  int per_schema = argc > 1 ? std::max(1, std::atoi(argv[1])) : 60;
  std::string examples = argc > 2 ? argv[2] : "examples/paper";
  if (!std::filesystem::is_directory(examples)) {
    std::fprintf(stderr, "bench_pipeline: no folder %s (run from the repository root, or pass it)\n", examples.c_str());
    return 2;
  }
  rv::Rng rng(7);
  generated(per_schema, rng);
  paper(examples, rng);
  return 0;
}
