// revolvec: the command line. Declares the subcommands and their options
// with CLI11, one function per group of subcommands, and runs the one that
// was given (its implementation is in cli/cmd_*.cpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <vector>

#include "cli/commands.h"
#include "cli/evolve_commands.h"
#include "cli/feedback_commands.h"
#include "cli/report_commands.h"

namespace {

using rv::cli::ColorMode;

// A declared subcommand and what runs it once it has been parsed.
struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};

void add_color_option(CLI::App* cmd, ColorMode& mode) {
  static const std::map<std::string, ColorMode> kModes{
      {"auto", ColorMode::Auto}, {"always", ColorMode::Always}, {"never", ColorMode::Never}};
  cmd->add_option("--color", mode, "Colour the output: auto (on a terminal), always, never")
      ->transform(CLI::CheckedTransformer(kModes, CLI::ignore_case));
}

Subcommand add_check(CLI::App& app) {
  auto args = std::make_shared<rv::cli::CheckArgs>();
  CLI::App* cmd = app.add_subcommand("check", "Parse and type-check reward programs");
  cmd->add_option("files", args->files, "Reward programs (.rv)")->required();
  cmd->add_option("--env", args->env, "Check against this environment instead of the one the program names");
  cmd->add_option("--task", args->task, "Check against this task: a built-in's name or a task folder");
  cmd->add_option("--schema", args->schema, "Check against a schema file (TOML) of your own");
  cmd->add_option("--format", args->format, "Diagnostics as text or json")->check(CLI::IsMember({"text", "json"}));
  cmd->add_option("--dump", args->dump, "Print an intermediate form: tokens, syntax, checked (repeatable)")
      ->check(CLI::IsMember({"tokens", "syntax", "checked"}))
      ->allow_extra_args(false);
  cmd->add_flag("--werror", args->werror, "Treat warnings as errors");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing for clean programs");
  add_color_option(cmd, args->color);
  return {cmd, [args] { return rv::cli::run_check(*args); }};
}

Subcommand add_fmt(CLI::App& app) {
  auto args = std::make_shared<rv::cli::FmtArgs>();
  CLI::App* cmd = app.add_subcommand("fmt", "Print reward programs in canonical form");
  cmd->add_option("files", args->files, "Reward programs (.rv)")->required();
  cmd->add_flag("-w,--write", args->write, "Rewrite the files in place");
  cmd->add_flag("--check", args->check, "Exit with 1 if a file is not in canonical form");
  add_color_option(cmd, args->color);
  return {cmd, [args] { return rv::cli::run_fmt(*args); }};
}

// `diff A B` compares two program files; `diff --run DIR A B`, two
// individuals (by id) of an evolution run.
Subcommand add_diff(CLI::App& app) {
  auto args = std::make_shared<rv::cli::DiffArgs>();
  auto run_dir = std::make_shared<std::optional<std::string>>();
  CLI::App* cmd = app.add_subcommand("diff", "Show what changed between two reward programs");
  cmd->add_option("before", args->before, "The parent program")->required();
  cmd->add_option("after", args->after, "The child program")->required();
  cmd->add_option("--format", args->format, "text or json")->check(CLI::IsMember({"text", "json"}));
  add_color_option(cmd, args->color);
  cmd->add_option("--run", *run_dir, "Compare two individuals (ids as before/after) of this run");
  return {cmd, [args, run_dir] {
            if (!*run_dir) return rv::cli::run_diff(*args);
            try {
              return rv::cli::run_diff_individuals(**run_dir, std::stoll(args->before), std::stoll(args->after),
                                                   args->format == "json", rv::cli::use_color(args->color, false));
            } catch (const std::logic_error&) {
              std::fprintf(stderr, "revolvec diff --run: give two individual ids\n");
              return 2;
            }
          }};
}

Subcommand add_eval(CLI::App& app) {
  auto args = std::make_shared<rv::cli::EvalArgs>();
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate a reward program on variables given as JSON");
  cmd->add_option("file", args->file, "Reward program (.rv)")->required();
  cmd->add_option("-i,--input", args->input, "JSON object or JSON lines of variables; - for stdin");
  cmd->add_option("--engine", args->engine, "jit or interp")->check(CLI::IsMember({"jit", "interp"}));
  cmd->add_option("--opt", args->opt, "JIT optimisation: O0 or O2")->check(CLI::IsMember({"O0", "O2"}));
  cmd->add_option("--format", args->format, "auto, text or json")->check(CLI::IsMember({"auto", "text", "json"}));
  cmd->add_option("--nonfinite", args->nonfinite, "Apply a non-finite policy: none, error, bound, zero")
      ->check(CLI::IsMember({"none", "error", "bound", "zero"}));
  cmd->add_option("--bound", args->bound, "The bound for --nonfinite bound");
  cmd->add_option("--env", args->env, "Use this environment's schema");
  cmd->add_option("--task", args->task, "Use this task's schema: a built-in's name or a task folder");
  cmd->add_option("--schema", args->schema, "Use a schema file of your own");
  add_color_option(cmd, args->color);
  return {cmd, [args] { return rv::cli::run_eval(*args); }};
}

Subcommand add_compile(CLI::App& app) {
  auto args = std::make_shared<rv::cli::EvalArgs>();
  CLI::App* cmd = app.add_subcommand("compile", "Print the LLVM IR or assembly of a reward program");
  cmd->add_option("file", args->file, "Reward program (.rv)")->required();
  cmd->add_option("--emit", args->emit, "llvm or asm")->check(CLI::IsMember({"llvm", "asm"}));
  cmd->add_option("--opt", args->opt, "O0 or O2")->check(CLI::IsMember({"O0", "O2"}));
  cmd->add_option("--env", args->env, "Use this environment's schema");
  cmd->add_option("--task", args->task, "Use this task's schema: a built-in's name or a task folder");
  cmd->add_option("--schema", args->schema, "Use a schema file of your own");
  add_color_option(cmd, args->color);
  return {cmd, [args] { return rv::cli::run_compile(*args); }};
}

Subcommand add_train(CLI::App& app) {
  auto args = std::make_shared<rv::cli::TrainArgs>();
  CLI::App* cmd = app.add_subcommand("train", "Train a policy on a reward program (SAC or DQN)");
  cmd->add_option("file", args->file, "Reward program (.rv)")->required();
  cmd->add_option("--out", args->out, "Output directory (resumes from its checkpoint)")->required();
  cmd->add_option("--task,--env", args->env, "The task: a built-in's name or a task folder (default: the program's)");
  cmd->add_option("--steps", args->steps, "Environment steps of training");
  cmd->add_option("--seed", args->seed, "Seed of everything random in the run");
  cmd->add_option("--threads", args->threads, "LibTorch threads");
  cmd->add_option("--config", args->config, "TOML file of training settings");
  // One value per --set, so `--set a=b reward.rv` leaves the file to the positional.
  cmd->add_option("--set", args->set, "Override a setting: key=value (e.g. sac.batch_size=64; repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--warm-from", args->warm_from,
                  "A parent training's directory to warm-start from (with --set warm_start.mode=replay; repeatable)")
      ->allow_extra_args(false);
  cmd->add_flag_callback(
      "--help-config", [] { rv::cli::print_train_keys(); throw CLI::Success(); },
      "List every setting with its default and meaning");
  return {cmd, [args] { return rv::cli::run_train(*args); }};
}

// `tasks [DIR...]` and `tasks show NAME|DIR` (also spelled `envs`).
Subcommand add_tasks(CLI::App& app, const std::string& name, bool alias) {
  auto folders = std::make_shared<std::vector<std::string>>();
  auto shown = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(name, alias ? "The same as `tasks`" : "List the tasks (built-in, and folders given)");
  cmd->add_option("folders", *folders, "Task folders to list beside the built-in tasks");
  CLI::App* show = cmd->add_subcommand("show", "Show one task: its text, actions, fitness, aspects and variables");
  show->add_option("task", *shown, "A built-in task's name or a task folder")->required();
  return {cmd, [show, shown, folders] {
            return show->parsed() ? rv::cli::run_tasks_show(*shown) : rv::cli::run_tasks_list(*folders);
          }};
}

// `task new NAME [--mujoco MODEL.xml]` and `task check DIR`.
Subcommand add_task(CLI::App& app) {
  auto name = std::make_shared<std::string>(), dir = std::make_shared<std::string>();
  auto mujoco = std::make_shared<std::optional<std::string>>();
  auto checked = std::make_shared<std::string>();
  auto color = std::make_shared<ColorMode>(ColorMode::Auto);
  CLI::App* cmd = app.add_subcommand("task", "Make or check a task folder of your own (docs/tasks.md)");
  cmd->require_subcommand(1, 1);
  cmd->add_flag_callback(
      "--help-config", [] { rv::cli::print_task_keys(); throw CLI::Success(); },
      "List every key of task.toml with its default and meaning");
  CLI::App* make = cmd->add_subcommand("new", "Write a task folder to start from");
  make->add_option("name", *name, "The task's name (a folder of that name is made)")->required();
  make->add_option("--mujoco", *mujoco, "An MJCF model: its joints, bodies, sites, sensors and actuators are listed");
  make->add_option("--dir", *dir, "Where the folder is made (default: here)");
  CLI::App* check = cmd->add_subcommand("check", "Check every part of a task folder");
  check->add_option("folder", *checked, "The task folder")->required();
  add_color_option(check, *color);
  return {cmd, [make, name, mujoco, dir, checked, color] {
            if (make->parsed()) return rv::cli::run_task_new(*name, *mujoco, dir->empty() ? "." : *dir);
            return rv::cli::run_task_check(*checked, rv::cli::use_color(*color, true));
          }};
}

// The reference commands: explain, tasks (and envs), task.
std::vector<Subcommand> add_reference(CLI::App& app) {
  auto code = std::make_shared<std::optional<std::string>>();
  CLI::App* explain = app.add_subcommand("explain", "Explain a diagnostic code (or list them)");
  explain->add_option("code", *code, "A code such as RV1005");
  return {{explain, [code] { return rv::cli::run_explain(*code); }}, add_tasks(app, "tasks", false),
          add_tasks(app, "envs", true), add_task(app)};
}

Subcommand add_export(CLI::App& app) {
  auto args = std::make_shared<rv::cli::ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export", "Write a reward program out as a self-contained Python function");
  cmd->add_option("file", args->file, "Reward program (.rv)")->required();
  cmd->add_option("--to", args->to, "numpy, torch or python")->required();
  cmd->add_option("-o,--output", args->out, "Write the Python file here (default: stdout)");
  cmd->add_option("--env", args->env, "Check against this environment instead of the one the program names");
  cmd->add_option("--task", args->task, "Check against this task: a built-in's name or a task folder");
  cmd->add_option("--schema", args->schema, "Check against a schema file (TOML) of your own");
  add_color_option(cmd, args->color);
  return {cmd, [args] { return rv::cli::run_export(*args); }};
}

Subcommand add_import(CLI::App& app) {
  auto args = std::make_shared<rv::cli::ImportArgs>();
  CLI::App* cmd = app.add_subcommand("import", "Translate a Python reward function (numpy, torch) into a reward program");
  cmd->add_option("files", args->files, "Python files with the reward function (.py)")->required();
  cmd->add_option("--task", args->task, "Map the parameters to this task's variables: a built-in's name or a task folder");
  cmd->add_option("--schema", args->schema, "Map the parameters to a schema file (TOML) of your own");
  cmd->add_option("-o,--output", args->output, "Write the program here, or into this folder for several files (default: stdout)");
  add_color_option(cmd, args->color);
  return {cmd, [args] { return rv::cli::run_import(*args); }};
}

Subcommand add_builtins(CLI::App& app) {
  auto format = std::make_shared<std::string>("text");
  CLI::App* cmd = app.add_subcommand("builtins", "List the built-in functions");
  cmd->add_option("--format", *format, "text or markdown")->check(CLI::IsMember({"text", "markdown"}));
  return {cmd, [format] { return rv::cli::run_builtins(*format); }};
}

// The trajectory commands: rollout, render, replay.
std::vector<Subcommand> add_trajectories(CLI::App& app) {
  auto rollout = std::make_shared<rv::cli::RolloutArgs>();
  CLI::App* rollout_cmd = app.add_subcommand("rollout", "Record an episode of a baseline policy");
  rollout_cmd->add_option("task", rollout->env, "A built-in task's name or a task folder");
  rollout_cmd->add_option("--task", rollout->env, "The same, as an option");
  rollout_cmd->add_option("-o,--output", rollout->output, "Trajectory file to write")->required();
  rollout_cmd->add_option("--policy", rollout->policy, "random, zero or scripted")
      ->check(CLI::IsMember({"random", "zero", "scripted"}));
  rollout_cmd->add_option("--seed", rollout->seed, "Episode seed");
  rollout_cmd->add_option("--steps", rollout->steps, "Stop after this many steps")->check(CLI::PositiveNumber);

  auto render = std::make_shared<rv::cli::RenderArgs>();
  CLI::App* render_cmd =
      app.add_subcommand("render", "Draw a trajectory into a video (.webm, .mp4) or a picture (.png)");
  render_cmd->add_option("trajectory", render->trajectory, "Trajectory file")->required();
  render_cmd->add_option("-o,--output", render->output, "Video or PNG to write")->required();
  render_cmd->add_option("--width", render->width, "Frame width (even)")->check(CLI::Range(16, 4096));
  render_cmd->add_option("--height", render->height, "Frame height (even)")->check(CLI::Range(16, 4096));
  render_cmd->add_option("--task", render->task, "The trajectory's task folder, if it moved");

  auto replay_path = std::make_shared<std::string>();
  CLI::App* replay_cmd = app.add_subcommand("replay", "Check that a trajectory re-simulates bit for bit");
  replay_cmd->add_option("trajectory", *replay_path, "Trajectory file")->required();
  return {{rollout_cmd, [rollout] { return rv::cli::run_rollout(*rollout); }},
          {render_cmd, [render] { return rv::cli::run_render(*render); }},
          {replay_cmd, [replay_path] { return rv::cli::run_replay(*replay_path); }}};
}

Subcommand add_evolve(CLI::App& app) {
  auto args = std::make_shared<rv::cli::EvolveArgs>();
  CLI::App* cmd = app.add_subcommand("evolve", "Evolve reward programs (a run configuration, or --resume RUN)");
  cmd->add_option("config", args->config, "Run configuration (TOML)");
  cmd->add_option("--set", args->set, "Override a setting: section.key=value (repeatable)")->allow_extra_args(false);
  cmd->add_option("--resume", args->resume, "Continue the run in this directory");
  cmd->add_option("--run-dir", args->run_dir, "Create the run here instead of run.directory/run.name");
  cmd->add_flag("--plain", args->plain, "Print progress lines instead of redrawing on a terminal");
  cmd->add_option("--interval", args->interval, "Seconds between progress lines")->check(CLI::PositiveNumber);
  cmd->add_flag_callback(
      "--help-config", [] { rv::cli::print_run_keys(); throw CLI::Success(); },
      "List every configuration key with its default and meaning");
  cmd->add_flag("--dry-run", args->dry_run,
                "Print what the first generation would submit (the sbatch script for executor.kind = slurm); "
                "create nothing");
  return {cmd, [args] { return rv::cli::run_evolve(*args); }};
}

Subcommand add_runs(CLI::App& app) {
  auto args = std::make_shared<rv::cli::RunsArgs>();
  CLI::App* cmd = app.add_subcommand("runs", "Inspect evolution runs: list, show, best, lineage, calls, close-round");
  cmd->add_option("action", args->action, "list, show, best, lineage, calls (every LLM call) or close-round")
      ->required()
      ->check(CLI::IsMember({"list", "show", "best", "lineage", "calls", "close-round"}));
  cmd->add_option("run", args->run, "The run directory (list: the directory holding runs)");
  cmd->add_option("--individual", args->individual, "lineage: of this individual (default: the best)");
  cmd->add_option("--emit", args->emit, "best: write the best program to this file (- for stdout)");
  cmd->add_flag("--json", args->json, "show: as JSON");
  return {cmd, [args] {
            if (args->action != "list" && args->run.empty()) {
              std::fprintf(stderr, "revolvec runs %s: give the run directory\n", args->action.c_str());
              return 2;
            }
            return rv::cli::run_runs(*args);
          }};
}

// `llm ping`: one tiny request to the configured endpoint.
Subcommand add_llm(CLI::App& app) {
  auto args = std::make_shared<rv::cli::LlmPingArgs>();
  CLI::App* cmd = app.add_subcommand("llm", "The LLM endpoint: ping it before a long run");
  cmd->require_subcommand(1, 1);
  CLI::App* ping = cmd->add_subcommand("ping", "Send one tiny request and report what works");
  ping->add_option("config", args->config, "Run configuration (TOML) whose [llm] table names the endpoint");
  ping->add_option("--set", args->set, "Override a setting: llm.key=value (repeatable)")->allow_extra_args(false);
  return {cmd, [args] { return rv::cli::run_llm_ping(*args); }};
}

Subcommand add_feedback(CLI::App& app) {
  auto args = std::make_shared<rv::cli::FeedbackArgs>();
  CLI::App* cmd =
      app.add_subcommand("feedback", "Human feedback: serve the judging page, invite evaluators, status");
  cmd->add_option("action", args->action, "serve, invite or status")
      ->required()
      ->check(CLI::IsMember({"serve", "invite", "status"}));
  cmd->add_option("run", args->run, "The run directory")->required();
  cmd->add_option("--bind", args->bind, "serve: the address to listen on (default 127.0.0.1)");
  cmd->add_option("--port", args->port, "serve: the port (default 8080; 0 picks a free one)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--count", args->count, "invite: how many invitation links")->check(CLI::Range(1, 10000));
  cmd->add_option("--url", args->url, "invite: the server's address as evaluators reach it");
  cmd->add_flag("--json", args->json, "status: as JSON");
  return {cmd, [args] { return rv::cli::run_feedback(*args); }};
}

// `report RUN`: one HTML file showing the run (docs/report.md).
Subcommand add_report(CLI::App& app) {
  auto args = std::make_shared<rv::cli::ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "Write one self-contained HTML file that shows a run");
  cmd->add_option("runs", args->runs, "The run directory (several with --compare)")->required();
  cmd->add_option("-o,--output", args->output, "The HTML file (default RUN/report.html; --compare: compare.html)");
  cmd->add_flag("--copy-media", args->copy_media, "Copy the videos beside the report (into FILE_media/)");
  cmd->add_flag("--compare", args->compare, "Put several runs side by side: best so far per method, final table");
  return {cmd, [args] { return rv::cli::run_report(*args); }};
}

// Every subcommand, declared in the order `revolvec --help` lists them.
std::vector<Subcommand> add_subcommands(CLI::App& app) {
  std::vector<Subcommand> all{add_check(app), add_fmt(app), add_diff(app), add_eval(app), add_compile(app),
                              add_train(app)};
  for (std::vector<Subcommand> group : {add_reference(app), add_trajectories(app)}) {
    all.insert(all.end(), group.begin(), group.end());
  }
  for (Subcommand s : {add_builtins(app), add_export(app), add_import(app), add_evolve(app), add_runs(app), add_llm(app), add_feedback(app),
                      add_report(app)}) {
    all.push_back(s);
  }
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"revolvec: reward programs for reinforcement learning, designed and evolved "
               "with language models"};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", "revolvec 0.1.0");
  std::vector<Subcommand> subcommands = add_subcommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (const Subcommand& s : subcommands) {
    if (s.app->parsed()) return s.run();
  }
  return 2;
}
