#include "evolution/execute/slurm_script.h"

#include <fmt/format.h>

#include <cmath>

#include "evolution/execute/slurm_state.h"

namespace rv::evo {

std::string shell_quote(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string slurm_time_limit(const ExecutorSection& e, double timeout_seconds) {
  if (!e.time_limit.empty()) return e.time_limit;
  double minutes = std::ceil(timeout_seconds / 60.0);
  return std::to_string(static_cast<int64_t>(minutes < 1 ? 1 : minutes));
}

std::string slurm_output_path(const std::string& work_dir, const std::string& job_name, int task) {
  return fmt::format("{}/{}-{}.out", work_dir, job_name, task);
}

std::string slurm_output_path(const SlurmArray& array, int task) {
  return slurm_output_path(array.work_dir, array.job_name, task);
}

namespace {

std::string directives(const SlurmArray& a, const ExecutorSection& e, int threads, double timeout_seconds) {
  std::string d;
  auto line = [&](const std::string& option) { d += "#SBATCH " + option + "\n"; };
  line("--job-name=" + a.job_name);
  line(fmt::format("--array=0-{}", a.tasks.size() - 1));
  line(fmt::format("--output={}/{}-%a.out", a.work_dir, a.job_name));
  line("--chdir=" + a.work_dir);
  line("--ntasks=1");
  line(fmt::format("--cpus-per-task={}", e.cpus_per_task > 0 ? e.cpus_per_task : threads));
  line("--time=" + slurm_time_limit(e, timeout_seconds));
  if (!e.partition.empty()) line("--partition=" + e.partition);
  if (!e.account.empty()) line("--account=" + e.account);
  if (!e.memory_per_task.empty()) line("--mem=" + e.memory_per_task);
  for (const std::string& o : e.sbatch_options) line(o);
  return d;
}

std::string task_cases(const SlurmArray& a) {
  std::string c;
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    const TrainingJob& j = a.tasks[i];
    std::string argv;
    for (const std::string& arg : j.argv) argv += (argv.empty() ? "" : " ") + shell_quote(arg);
    c += fmt::format("  {})\n    individual={}\n    dir={}\n    log={}\n    command=({})\n    ;;\n", i,
                     j.individual, shell_quote(j.out_dir), shell_quote(j.log_path), argv);
  }
  return c;
}

}  // namespace

std::string sbatch_script(const SlurmArray& a, const ExecutorSection& e, int threads, double timeout_seconds) {
  std::string first = a.tasks.empty() ? "" : std::to_string(a.tasks.front().individual);
  std::string last = a.tasks.empty() ? "" : std::to_string(a.tasks.back().individual);
  return fmt::format(
      "#!/bin/bash\n"
      "# revolvec evolve: {} training(s) as one job array (individuals {}..{}).\n"
      "# Each task runs one training and writes into the run directory, which\n"
      "# every node must see at the same path, with the same revolvec build.\n"
      "{}"
      "set -u\n"
      "case \"${{SLURM_ARRAY_TASK_ID:-}}\" in\n"
      "{}"
      "  *)\n"
      "    echo \"revolvec: this array has no task ${{SLURM_ARRAY_TASK_ID:-(none)}}\" >&2\n"
      "    exit 2\n"
      "    ;;\n"
      "esac\n"
      "if ! : >>\"$log\"; then\n"
      "  echo \"revolvec: node $(hostname) cannot write $dir: the run directory must be on a\" \\\n"
      "    \"filesystem shared by every node, at the same path\" >&2\n"
      "  exit {}\n"
      "fi\n"
      "echo \"revolvec: individual $individual, Slurm job ${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}\" \\\n"
      "  \"on $(hostname), started $(date +%s.%N)\" >>\"$log\"\n"
      "\"${{command[@]}}\" </dev/null >>\"$log\" 2>&1\n"
      "status=$?\n"
      "echo \"$status\" >\"$dir/{}.tmp\" && mv -f \"$dir/{}.tmp\" \"$dir/{}\"\n"
      "exit \"$status\"\n",
      a.tasks.size(), first, last, directives(a, e, threads, timeout_seconds), task_cases(a), kCannotWriteStatus,
      kExitFile, kExitFile, kExitFile);
}

}  // namespace rv::evo
