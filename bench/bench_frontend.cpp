// Front-end latency: time from program text to a checked program (load from
// memory, parse, check, lint) for the paper's rewards, after warm-up and on
// the first call in the process. Prints a Markdown table of medians and 95th
// percentiles; bench/run.sh runs it beside a Python baseline.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/frontend.h"
#include "envs/schemas.h"

namespace {

struct Stats {
  double p50_us, p95_us, min_us;
};

Stats summarise(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  auto at = [&](double q) { return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))]; };
  return {at(0.5), at(0.95), us.front()};
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "bench: cannot read %s (run from the repository root, or pass the examples folder)\n",
                 path.c_str());
    std::exit(2);
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double time_once(const std::string& name, const std::string& text, bool check) {
  rv::FrontendOptions options;
  options.check = check;
  auto t0 = std::chrono::steady_clock::now();
  rv::FrontendResult r = rv::check_text(name, text, rv::envs::builtin_schemas(), options);
  auto t1 = std::chrono::steady_clock::now();
  if (!r.ok()) {
    std::fprintf(stderr, "bench: %s does not check\n", name.c_str());
    std::exit(1);
  }
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = argc > 1 ? argv[1] : "examples/paper";
  int iterations = argc > 2 ? std::atoi(argv[2]) : 2000;
  const char* programs[] = {"box13_revolve_driving.rv", "box16_revolve_auto_humanoid.rv",
                            "box17_revolve_door.rv", "expert_door.rv"};
  (void)rv::envs::builtin_schemas();  // parse the embedded schemas outside the timings
  std::printf("| program | lines | first call (us) | parse p50 (us) | parse+check p50 (us) | parse+check p95 (us) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  bool first = true;
  for (const char* p : programs) {
    std::string text = read(dir + "/" + p);
    std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    double cold = time_once(p, text, true);
    std::vector<double> parse, full;
    for (int i = 0; i < iterations; ++i) parse.push_back(time_once(p, text, false));
    for (int i = 0; i < iterations; ++i) full.push_back(time_once(p, text, true));
    Stats ps = summarise(parse), fs = summarise(full);
    std::printf("| %s | %zu | %s | %.0f | %.0f | %.0f |\n", p, lines,
                first ? fmt::format("{:.0f}", cold).c_str() : "(warm)", ps.p50_us, fs.p50_us,
                fs.p95_us);
    first = false;
  }
  return 0;
}
