// The subcommands of the `revolvec` binary. main.cpp declares the command
// line (CLI11) and calls these; each returns the process exit code:
// 0 success, 1 a problem in a program (or, for diff, a difference),
// 2 a usage or I/O error.
#pragma once

#include <cstdint>
#include <cstdint>
#include <optional>

#include "compiler/schema/schema.h"
#include <string>
#include <vector>

namespace rv::cli {

enum class ColorMode { Auto, Always, Never };

struct CheckArgs {
  std::vector<std::string> files;
  std::optional<std::string> env;     // --env NAME
  std::optional<std::string> task;    // --task NAME|DIR
  std::optional<std::string> schema;  // --schema FILE
  std::string format = "text";        // text | json
  ColorMode color = ColorMode::Auto;
  std::vector<std::string> dump;      // tokens | syntax | checked
  bool werror = false;                // warnings fail the check
  bool quiet = false;                 // no "ok" lines
};
int run_check(const CheckArgs& args);

struct FmtArgs {
  std::vector<std::string> files;
  bool write = false;  // rewrite the files in place
  bool check = false;  // exit 1 when a file is not in canonical form
  ColorMode color = ColorMode::Auto;
};
int run_fmt(const FmtArgs& args);

struct DiffArgs {
  std::string before, after;
  std::string format = "text";
  ColorMode color = ColorMode::Auto;
};
int run_diff(const DiffArgs& args);

struct EvalArgs {
  std::string file;
  std::string input = "-";       // JSON object or JSON lines; "-" for stdin
  std::string engine = "jit";    // jit | interp
  std::string opt = "O2";        // O0 | O2
  std::string format = "auto";   // auto (text for one input, json lines for several) | text | json
  std::string nonfinite = "none";  // none | error | bound | zero
  double bound = 1e6;
  std::string emit = "llvm";     // compile: llvm | asm
  std::optional<std::string> env, schema, task;
  ColorMode color = ColorMode::Auto;
};
int run_eval(const EvalArgs& args);
int run_compile(const EvalArgs& args);

struct TrainArgs {
  std::string file;
  std::string out;
  std::optional<std::string> env, config;
  std::optional<uint64_t> steps, seed;
  std::optional<int> threads;
  std::vector<std::string> set;  // key=value overrides (rl/train_config.h)
  std::vector<std::string> warm_from;  // parents' training directories (warm start)
};
int run_train(const TrainArgs& args);
void print_train_keys();  // --help-config

int run_explain(const std::optional<std::string>& code);
int run_tasks_list(const std::vector<std::string>& folders);
int run_tasks_show(const std::string& name_or_dir);
int run_task_new(const std::string& name, const std::optional<std::string>& mujoco, const std::string& dir);
int run_task_check(const std::string& dir, bool color);
void print_task_keys();
int run_builtins(const std::string& format);

struct ExportArgs {
  std::string file;
  std::string to;                  // numpy | torch | python
  std::optional<std::string> out;  // -o FILE; stdout when absent or "-"
  std::optional<std::string> env, task, schema;
  ColorMode color = ColorMode::Auto;
};
int run_export(const ExportArgs& args);

struct ImportArgs {
  std::vector<std::string> files;     // the Python rewards (.py)
  std::optional<std::string> task;    // --task NAME|DIR
  std::optional<std::string> schema;  // --schema FILE
  std::optional<std::string> output;  // -o FILE (a folder for several files); stdout when absent
  ColorMode color = ColorMode::Auto;
};
int run_import(const ImportArgs& args);  // cli/cmd_import.cpp

struct RolloutArgs {
  std::string env;                // a task's name or folder (positional or --task)
  std::string output;
  std::string policy = "random";  // random | zero | scripted
  uint64_t seed = 0;
  int steps = 1 << 30;            // at most this many steps
};
int run_rollout(const RolloutArgs& args);

struct RenderArgs {
  std::string trajectory;
  std::string output;  // .webm, .mp4 or .png
  std::optional<std::string> task;  // --task DIR: where the trajectory's task folder is now
  int width = 320, height = 240;
};
int run_render(const RenderArgs& args);
int run_replay(const std::string& path);

// The schemas a command checks programs against: with --task NAME|DIR,
// the built-in ones and the task's (and the task becomes the environment
// override); else the built-in ones. Throws envs::TaskError for a task
// folder with problems (its diagnostics rendered).
const SchemaLibrary& task_schemas(const std::optional<std::string>& task, std::optional<std::string>& env_override);
// The same, printing the task folder's problems to stderr and returning null.
const SchemaLibrary* task_schemas_or_report(const std::optional<std::string>& task,
                                            std::optional<std::string>& env_override);

// True when output to `stream` (stdout or stderr) should be coloured.
bool use_color(ColorMode mode, bool to_stderr);

}  // namespace rv::cli
