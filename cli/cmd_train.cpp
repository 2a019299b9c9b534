// `revolvec train reward.rv --steps N --seed S --out DIR`: train a policy on
// a reward program and write the run's files (rl/trainer.h). A progress bar
// on a terminal, plain periodic lines otherwise. Exit 0 when the run
// finished and wrote result.json, 1 when it failed (result.json says why),
// 2 for usage errors.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "envs/registry.h"
#include "rl/trainer.h"

namespace rv::cli {

namespace {

std::string clock_text(double seconds) {
  auto s = static_cast<long>(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

void print_progress(const rl::TrainProgress& p, bool terminal) {
  double frac = p.total ? static_cast<double>(p.step) / static_cast<double>(p.total) : 1.0;
  char line[256];
  std::snprintf(line, sizeof line, "%8llu/%llu steps  %7.0f steps/s  episodes %llu  return %.3g  fitness %.3f  ETA %s",
                static_cast<unsigned long long>(p.step), static_cast<unsigned long long>(p.total),
                p.steps_per_second, static_cast<unsigned long long>(p.episodes), p.recent_return,
                p.recent_fitness, clock_text(p.eta_seconds).c_str());
  if (!terminal) {
    std::cerr << "train: " << line << "\n";
    return;
  }
  int width = 24, filled = static_cast<int>(frac * width);
  std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << line << std::flush;
}

}  // namespace

void print_train_keys() { std::cout << rl::train_config_table().help(rl::TrainConfig{}); }

int run_train(const TrainArgs& args) {
  rl::TrainConfig config;
  try {
    if (args.config) rl::load_config_file(config, *args.config);
    for (const std::string& s : args.set) rl::set_config_value(config, s);
  } catch (const rl::ConfigError& e) {
    std::cerr << "revolvec train: " << e.what() << "\n";
    return 2;
  }
  if (args.env) config.env = *args.env;
  if (args.steps) config.steps = *args.steps;
  if (args.seed) config.seed = *args.seed;
  if (args.threads) config.threads = *args.threads;
  config.warm_from = args.warm_from;
  FrontendOptions options;
  // --task NAME|DIR (or --env): the program is checked against that task
  const SchemaLibrary* schemas = task_schemas_or_report(
      config.env.empty() ? std::nullopt : std::optional<std::string>(config.env), options.env_override);
  if (!schemas) return 2;
  FrontendResult r = check_file(args.file, *schemas, options);
  if (!r.ok()) {
    std::cerr << render_text(r.diags.sorted(), r.source ? &*r.source : nullptr, args.file,
                             {use_color(ColorMode::Auto, true)});
    return r.io_error ? 2 : 1;
  }
  bool terminal = isatty(STDERR_FILENO) != 0;
  rl::TrainOutcome out = rl::train(*r.checked, r.source->text(), config, args.out,
                                   [&](const rl::TrainProgress& p) { print_progress(p, terminal); });
  if (terminal) std::cerr << "\n";
  if (!out.ok) {
    std::cerr << "revolvec train: failed: " << out.error << "\n";
    return 1;
  }
  std::cout << args.out << "/result.json: fitness " << out.fitness << (out.resumed ? " (resumed)" : "") << "\n";
  return 0;
}

}  // namespace rv::cli
