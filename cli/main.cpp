// revolvec: the command line. Declares the subcommands and their options
// with CLI11 and dispatches to cli/cmd_*.cpp.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.h"
#include "cli/evolve_commands.h"
#include "cli/feedback_commands.h"

namespace {

using rv::cli::ColorMode;

void add_color_option(CLI::App* cmd, ColorMode& mode) {
  static const std::map<std::string, ColorMode> kModes{
      {"auto", ColorMode::Auto}, {"always", ColorMode::Always}, {"never", ColorMode::Never}};
  cmd->add_option("--color", mode, "Colour the output: auto (on a terminal), always, never")
      ->transform(CLI::CheckedTransformer(kModes, CLI::ignore_case));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"revolvec: reward programs for reinforcement learning, designed and evolved "
               "with language models"};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", "revolvec 0.1.0");

  rv::cli::CheckArgs check;
  CLI::App* check_cmd = app.add_subcommand("check", "Parse and type-check reward programs");
  check_cmd->add_option("files", check.files, "Reward programs (.rv)")->required();
  check_cmd->add_option("--env", check.env, "Check against this environment instead of the one the program names");
  check_cmd->add_option("--schema", check.schema, "Check against a schema file (TOML) of your own");
  check_cmd->add_option("--format", check.format, "Diagnostics as text or json")
      ->check(CLI::IsMember({"text", "json"}));
  check_cmd->add_option("--dump", check.dump, "Print an intermediate form: tokens, syntax, checked (repeatable)")
      ->check(CLI::IsMember({"tokens", "syntax", "checked"}))
      ->allow_extra_args(false);
  check_cmd->add_flag("--werror", check.werror, "Treat warnings as errors");
  check_cmd->add_flag("-q,--quiet", check.quiet, "Print nothing for clean programs");
  add_color_option(check_cmd, check.color);

  rv::cli::FmtArgs fmt;
  CLI::App* fmt_cmd = app.add_subcommand("fmt", "Print reward programs in canonical form");
  fmt_cmd->add_option("files", fmt.files, "Reward programs (.rv)")->required();
  fmt_cmd->add_flag("-w,--write", fmt.write, "Rewrite the files in place");
  fmt_cmd->add_flag("--check", fmt.check, "Exit with 1 if a file is not in canonical form");
  add_color_option(fmt_cmd, fmt.color);

  rv::cli::DiffArgs diff;
  CLI::App* diff_cmd = app.add_subcommand("diff", "Show what changed between two reward programs");
  diff_cmd->add_option("before", diff.before, "The parent program")->required();
  diff_cmd->add_option("after", diff.after, "The child program")->required();
  diff_cmd->add_option("--format", diff.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  add_color_option(diff_cmd, diff.color);
  std::optional<std::string> diff_run;
  diff_cmd->add_option("--run", diff_run, "Compare two individuals (ids as before/after) of this run");

  rv::cli::EvalArgs eval;
  CLI::App* eval_cmd = app.add_subcommand("eval", "Evaluate a reward program on variables given as JSON");
  eval_cmd->add_option("file", eval.file, "Reward program (.rv)")->required();
  eval_cmd->add_option("-i,--input", eval.input, "JSON object or JSON lines of variables; - for stdin");
  eval_cmd->add_option("--engine", eval.engine, "jit or interp")->check(CLI::IsMember({"jit", "interp"}));
  eval_cmd->add_option("--opt", eval.opt, "JIT optimisation: O0 or O2")->check(CLI::IsMember({"O0", "O2"}));
  eval_cmd->add_option("--format", eval.format, "auto, text or json")
      ->check(CLI::IsMember({"auto", "text", "json"}));
  eval_cmd->add_option("--nonfinite", eval.nonfinite, "Apply a non-finite policy: none, error, bound, zero")
      ->check(CLI::IsMember({"none", "error", "bound", "zero"}));
  eval_cmd->add_option("--bound", eval.bound, "The bound for --nonfinite bound");
  eval_cmd->add_option("--env", eval.env, "Use this environment's schema");
  eval_cmd->add_option("--schema", eval.schema, "Use a schema file of your own");
  add_color_option(eval_cmd, eval.color);

  rv::cli::EvalArgs compile;
  CLI::App* compile_cmd = app.add_subcommand("compile", "Print the LLVM IR or assembly of a reward program");
  compile_cmd->add_option("file", compile.file, "Reward program (.rv)")->required();
  compile_cmd->add_option("--emit", compile.emit, "llvm or asm")->check(CLI::IsMember({"llvm", "asm"}));
  compile_cmd->add_option("--opt", compile.opt, "O0 or O2")->check(CLI::IsMember({"O0", "O2"}));
  compile_cmd->add_option("--env", compile.env, "Use this environment's schema");
  compile_cmd->add_option("--schema", compile.schema, "Use a schema file of your own");
  add_color_option(compile_cmd, compile.color);

  rv::cli::TrainArgs train;
  CLI::App* train_cmd = app.add_subcommand("train", "Train a policy on a reward program (SAC or DQN)");
  train_cmd->add_option("file", train.file, "Reward program (.rv)")->required();
  train_cmd->add_option("--out", train.out, "Output directory (resumes from its checkpoint)")->required();
  train_cmd->add_option("--env", train.env, "Environment (default: the one the program names)");
  train_cmd->add_option("--steps", train.steps, "Environment steps of training");
  train_cmd->add_option("--seed", train.seed, "Seed of everything random in the run");
  train_cmd->add_option("--threads", train.threads, "LibTorch threads");
  train_cmd->add_option("--config", train.config, "TOML file of training settings");
  // One value per --set, so `--set a=b reward.rv` leaves the file to the positional.
  train_cmd->add_option("--set", train.set, "Override a setting: key=value (e.g. sac.batch_size=64; repeatable)")
      ->allow_extra_args(false);

  std::optional<std::string> code;
  CLI::App* explain_cmd = app.add_subcommand("explain", "Explain a diagnostic code (or list them)");
  explain_cmd->add_option("code", code, "A code such as RV1005");

  CLI::App* envs_cmd = app.add_subcommand("envs", "List the environments and their variables");
  std::string env_name;
  CLI::App* envs_show = envs_cmd->add_subcommand("show", "Show one environment's schema");
  envs_show->add_option("name", env_name, "Environment name")->required();

  rv::cli::RolloutArgs rollout;
  CLI::App* rollout_cmd = app.add_subcommand("rollout", "Record an episode of a baseline policy");
  rollout_cmd->add_option("env", rollout.env, "Environment name")->required();
  rollout_cmd->add_option("-o,--output", rollout.output, "Trajectory file to write")->required();
  rollout_cmd->add_option("--policy", rollout.policy, "random, zero or scripted")
      ->check(CLI::IsMember({"random", "zero", "scripted"}));
  rollout_cmd->add_option("--seed", rollout.seed, "Episode seed");
  rollout_cmd->add_option("--steps", rollout.steps, "Stop after this many steps")->check(CLI::PositiveNumber);

  rv::cli::RenderArgs render;
  CLI::App* render_cmd = app.add_subcommand("render", "Draw a trajectory into a video (.webm, .mp4) or a picture (.png)");
  render_cmd->add_option("trajectory", render.trajectory, "Trajectory file")->required();
  render_cmd->add_option("-o,--output", render.output, "Video or PNG to write")->required();
  render_cmd->add_option("--width", render.width, "Frame width (even)")->check(CLI::Range(16, 4096));
  render_cmd->add_option("--height", render.height, "Frame height (even)")->check(CLI::Range(16, 4096));

  std::string replay_path;
  CLI::App* replay_cmd = app.add_subcommand("replay", "Check that a trajectory re-simulates bit for bit");
  replay_cmd->add_option("trajectory", replay_path, "Trajectory file")->required();

  std::string builtins_format = "text";
  CLI::App* builtins_cmd = app.add_subcommand("builtins", "List the built-in functions");
  builtins_cmd->add_option("--format", builtins_format, "text or markdown")
      ->check(CLI::IsMember({"text", "markdown"}));

  rv::cli::EvolveArgs evolve;
  CLI::App* evolve_cmd = app.add_subcommand("evolve", "Evolve reward programs (a run configuration, or --resume RUN)");
  evolve_cmd->add_option("config", evolve.config, "Run configuration (TOML)");
  evolve_cmd->add_option("--set", evolve.set, "Override a setting: section.key=value (repeatable)")
      ->allow_extra_args(false);
  evolve_cmd->add_option("--resume", evolve.resume, "Continue the run in this directory");
  evolve_cmd->add_option("--run-dir", evolve.run_dir, "Create the run here instead of run.directory/run.name");
  evolve_cmd->add_flag("--plain", evolve.plain, "Print progress lines instead of redrawing on a terminal");
  evolve_cmd->add_option("--interval", evolve.interval, "Seconds between progress lines")->check(CLI::PositiveNumber);
  evolve_cmd->add_flag("--dry-run", evolve.dry_run,
                       "Print what the first generation would submit (the sbatch script for executor.kind = slurm); "
                       "create nothing");

  rv::cli::RunsArgs runs;
  CLI::App* runs_cmd = app.add_subcommand("runs", "Inspect evolution runs: list, show, best, lineage, close-round");
  runs_cmd->add_option("action", runs.action, "list, show, best, lineage or close-round")
      ->required()->check(CLI::IsMember({"list", "show", "best", "lineage", "close-round"}));
  runs_cmd->add_option("run", runs.run, "The run directory (list: the directory holding runs)");
  runs_cmd->add_option("--individual", runs.individual, "lineage: of this individual (default: the best)");
  runs_cmd->add_option("--emit", runs.emit, "best: write the best program to this file (- for stdout)");
  runs_cmd->add_flag("--json", runs.json, "show: as JSON");

  rv::cli::FeedbackArgs feedback;
  CLI::App* feedback_cmd = app.add_subcommand("feedback", "Human feedback: serve the judging page, invite evaluators, status");
  feedback_cmd->add_option("action", feedback.action, "serve, invite or status")
      ->required()->check(CLI::IsMember({"serve", "invite", "status"}));
  feedback_cmd->add_option("run", feedback.run, "The run directory")->required();
  feedback_cmd->add_option("--bind", feedback.bind, "serve: the address to listen on (default 127.0.0.1)");
  feedback_cmd->add_option("--port", feedback.port, "serve: the port (default 8080; 0 picks a free one)")
      ->check(CLI::Range(0, 65535));
  feedback_cmd->add_option("--count", feedback.count, "invite: how many invitation links")->check(CLI::Range(1, 10000));
  feedback_cmd->add_option("--url", feedback.url, "invite: the server's address as evaluators reach it");
  feedback_cmd->add_flag("--json", feedback.json, "status: as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code_out = app.exit(e);
    return code_out == 0 ? 0 : 2;
  }

  if (check_cmd->parsed()) return rv::cli::run_check(check);
  if (fmt_cmd->parsed()) return rv::cli::run_fmt(fmt);
  if (diff_cmd->parsed() && diff_run) {
    try {
      return rv::cli::run_diff_individuals(*diff_run, std::stoll(diff.before), std::stoll(diff.after),
                                           diff.format == "json", rv::cli::use_color(diff.color, false));
    } catch (const std::logic_error&) {
      std::fprintf(stderr, "revolvec diff --run: give two individual ids\n");
      return 2;
    }
  }
  if (diff_cmd->parsed()) return rv::cli::run_diff(diff);
  if (evolve_cmd->parsed()) return rv::cli::run_evolve(evolve);
  if (runs_cmd->parsed()) {
    if (runs.action != "list" && runs.run.empty()) {
      std::fprintf(stderr, "revolvec runs %s: give the run directory\n", runs.action.c_str());
      return 2;
    }
    return rv::cli::run_runs(runs);
  }
  if (feedback_cmd->parsed()) return rv::cli::run_feedback(feedback);
  if (eval_cmd->parsed()) return rv::cli::run_eval(eval);
  if (compile_cmd->parsed()) return rv::cli::run_compile(compile);
  if (train_cmd->parsed()) return rv::cli::run_train(train);
  if (explain_cmd->parsed()) return rv::cli::run_explain(code);
  if (envs_show->parsed()) return rv::cli::run_envs_show(env_name);
  if (envs_cmd->parsed()) return rv::cli::run_envs_list();
  if (builtins_cmd->parsed()) return rv::cli::run_builtins(builtins_format);
  if (rollout_cmd->parsed()) return rv::cli::run_rollout(rollout);
  if (render_cmd->parsed()) return rv::cli::run_render(render);
  if (replay_cmd->parsed()) return rv::cli::run_replay(replay_path);
  return 2;
}
