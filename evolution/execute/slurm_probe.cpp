#include "evolution/execute/slurm_probe.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "evolution/execute/slurm_executor.h"
#include "evolution/execute/subprocess.h"
#include "evolution/run/run_dir.h"

namespace rv::evo {

namespace {

namespace fs = std::filesystem;

struct ProbeFiles {
  std::string name, script, report, output;
};

std::string probe_script(const SlurmSettings& s, const ProbeFiles& f) {
  std::string d;
  auto line = [&](const std::string& o) { d += "#SBATCH " + o + "\n"; };
  line("--job-name=" + f.name);
  line("--array=0");
  line("--output=" + f.output);
  line("--chdir=/");
  line("--ntasks=1");
  line("--cpus-per-task=1");
  line("--time=1");
  if (!s.executor.partition.empty()) line("--partition=" + s.executor.partition);
  if (!s.executor.account.empty()) line("--account=" + s.executor.account);
  if (!s.executor.memory_per_task.empty()) line("--mem=" + s.executor.memory_per_task);
  for (const std::string& o : s.executor.sbatch_options) line(o);
  std::string bin = shell_quote(s.revolvec), report = shell_quote(f.report);
  return fmt::format(
      "#!/bin/bash\n# revolvec evolve: can a node write the run directory and run this revolvec?\n{}"
      "{{ echo \"node $(hostname)\"; echo \"version $({} --version 2>&1)\"; echo \"cksum $(cksum <{} 2>&1)\"; }} "
      ">{}.tmp && mv -f {}.tmp {}\n",
      d, bin, bin, report, report, report);
}

std::string local_line(const std::vector<std::string>& argv) {
  CommandResult r = run_command(argv, 60);
  std::string out = r.out.substr(0, r.out.find('\n'));
  return out;
}

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string field(const std::string& report, const std::string& key) {
  std::istringstream in(report);
  for (std::string l; std::getline(in, l);) {
    if (l.rfind(key + " ", 0) == 0) return l.substr(key.size() + 1);
  }
  return "";
}

// Waits for the probe to end; nullopt when it is still queued at the
// deadline. A probe that left no record has state "VANISHED".
std::optional<SlurmTaskState> wait_for(int64_t id, double timeout_seconds) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  for (;;) {
    CommandResult r = run_command({"squeue", "--noheader", "--array", "--states=all", "--Format", kSqueueFields,
                                   fmt::format("--jobs={}", id)}, 60);
    std::vector<SlurmTaskState> states = parse_squeue(r.out);
    if (states.empty() && r.started && r.exit_code <= 1 && !r.timed_out) {
      SlurmTaskState vanished;
      vanished.array_job = id;
      vanished.state = "VANISHED";
      return vanished;
    }
    if (!states.empty() && judge(states.front(), std::nullopt).phase != TaskPhase::Active) return states.front();
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
}

[[noreturn]] void not_shared(const SlurmSettings& s, const std::string& node, const std::string& what) {
  throw std::runtime_error(fmt::format("the Slurm probe job {}{}, so a task cannot write into the run directory {}: put the run "
                     "directory on a filesystem every node mounts at the same path (NFS, Lustre, ...), e.g. "
                     "--run-dir /shared/runs/NAME, or set executor.probe = false to skip this check",
                     what, node.empty() ? "" : " on node " + node, s.run_dir));
}

std::string verdict(const SlurmSettings& s, const ProbeFiles& f, const SlurmTaskState& state, double seconds) {
  std::optional<std::string> report = read_text(f.report);
  if (!report) {
    std::string out = read_text(f.output).value_or("");
    std::string said = out.empty() ? "" : ": " + out.substr(0, out.find('\n'));
    not_shared(s, state.node, fmt::format("ended {} without a report visible here{}", state.state, said));
  }
  std::string node = field(*report, "node"), version = field(*report, "version"), sum = field(*report, "cksum");
  std::string want_version = local_line({s.revolvec, "--version"});
  std::string want_sum = local_line({"cksum", s.revolvec});
  want_sum = want_sum.substr(0, want_sum.rfind(' '));  // `cksum FILE` appends the name
  if (version != want_version || sum != want_sum) {
    throw std::runtime_error(fmt::format(
        "node {} does not run this revolvec build at {} (it says `{}`, checksum `{}`; here: `{}`, `{}`): install "
        "the same build at the same path on every node (or share it), then resume", node, s.revolvec, version, sum,
        want_version, want_sum));
  }
  return fmt::format("slurm: probe job ran on node {} ({:.1f} s from sbatch to its report): it writes the run "
                     "directory and runs this revolvec ({})", node, seconds, version);
}

}  // namespace

std::string run_probe(const SlurmSettings& s, const std::string& work_dir) {
  std::string name = fmt::format("revolvec-probe-{}", std::chrono::system_clock::now().time_since_epoch().count());
  ProbeFiles f{name, fmt::format("{}/{}.sh", work_dir, name), fmt::format("{}/{}.txt", work_dir, name),
               fmt::format("{}/{}.out", work_dir, name)};
  write_file_atomic(f.script, probe_script(s, f));
  auto start = std::chrono::steady_clock::now();
  CommandResult r = run_command({"sbatch", "--parsable", f.script}, 120);
  if (!r.ok()) {
    if (!r.started) throw std::runtime_error(fmt::format("cannot submit to Slurm: {}. Install Slurm's client commands "
                                                         "(Debian: slurm-client), or set executor.kind = \"local\"", r.error));
    throw std::runtime_error(fmt::format("sbatch rejected the probe job {} ({}): check executor.partition, "
                                         "executor.account and executor.sbatch_options", f.script, r.describe()));
  }
  int64_t id = std::stoll(r.out.substr(0, r.out.find(';')));
  std::optional<SlurmTaskState> state = wait_for(id, s.executor.probe_timeout_seconds);
  if (!state) {
    run_command({"scancel", std::to_string(id)}, 60);
    return fmt::format("slurm: warning: the probe job {} was still queued after {} s (cancelled); going on without "
                       "knowing whether the nodes share the run directory", id, s.executor.probe_timeout_seconds);
  }
  return verdict(s, f, *state, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace rv::evo
