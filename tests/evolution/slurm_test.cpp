// The slurm executor's pure parts, without a cluster: squeue and scontrol
// output recorded from a real one (tests/data/slurm/, re-recorded by
// record.sh there) parsed and judged; the batch script's options, quoting
// and behaviour (run by bash with the variables Slurm would set); the
// [executor] table of the run configuration.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "evolution/execute/slurm_script.h"
#include "evolution/execute/slurm_state.h"
#include "evolution/execute/subprocess.h"
#include "evolution/run/config.h"
#include "support.h"

using namespace rv::evo;

namespace {

std::string fixture(const std::string& name) {
  std::ifstream in(std::string(REVOLVEC_SOURCE_DIR) + "/tests/data/slurm/" + name);
  REQUIRE_MESSAGE(in, "missing fixture " << name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::map<int, SlurmTaskState> by_task(const std::vector<SlurmTaskState>& states) {
  std::map<int, SlurmTaskState> m;
  for (const SlurmTaskState& s : states) m[s.task] = s;
  return m;
}

TaskVerdict verdict(const std::map<int, SlurmTaskState>& m, int task, std::optional<int> exit_file = std::nullopt) {
  auto it = m.find(task);
  return judge(it == m.end() ? std::nullopt : std::optional<SlurmTaskState>(it->second), exit_file);
}

// Tasks 0..7 of record.sh's array: exit 0, exit 3, SIGKILL, cancelled
// while running, still running (4, 5), pending (6), cancelled while
// pending (7: vanished).
void check_mixed(const std::map<int, SlurmTaskState>& m) {
  CHECK(m.size() == 7);
  TaskVerdict v0 = verdict(m, 0);
  CHECK((v0.phase == TaskPhase::Ended && v0.kind == EndKind::Exited && v0.code == 0));
  TaskVerdict v1 = verdict(m, 1);
  CHECK((v1.phase == TaskPhase::Ended && v1.kind == EndKind::Exited && v1.code == 3));
  TaskVerdict v2 = verdict(m, 2);
  CHECK((v2.kind == EndKind::Signalled && v2.code == 9));
  TaskVerdict v3 = verdict(m, 3);
  CHECK((v3.phase == TaskPhase::Ended && v3.kind == EndKind::Signalled));
  CHECK(v3.message.find("cancelled") != std::string::npos);
  CHECK(verdict(m, 4).phase == TaskPhase::Active);
  CHECK(verdict(m, 5).message == "RUNNING");
  CHECK(verdict(m, 6).message == "PENDING");
  CHECK(verdict(m, 7).phase == TaskPhase::Lost);
  CHECK(m.at(1).node == "localhost");
  CHECK(m.at(6).node.empty());
}

}  // namespace

TEST_CASE("slurm: squeue output of a mixed array") {
  std::vector<SlurmTaskState> states = parse_squeue(fixture("squeue_mixed.txt"));
  for (const SlurmTaskState& s : states) CHECK(s.array_job == 3);
  check_mixed(by_task(states));
}

TEST_CASE("slurm: scontrol show job -o of the same array judges the same") {
  check_mixed(by_task(parse_scontrol(fixture("scontrol_mixed.txt"))));
  std::map<int, SlurmTaskState> m = by_task(parse_scontrol(fixture("scontrol_mixed.txt")));
  CHECK(m.at(1).exit_code == 3);
  CHECK(m.at(2).signal == 9);
  CHECK(m.at(1).reason == "NonZeroExitCode");
}

TEST_CASE("slurm: time limits, node failures, unknown jobs") {
  std::map<int, SlurmTaskState> t = by_task(parse_squeue(fixture("squeue_timeout.txt")));
  CHECK(verdict(t, 4).kind == EndKind::TimedOut);
  CHECK(verdict(t, 5).message.find("time limit") != std::string::npos);
  CHECK(verdict(t, 6).message == "RUNNING");
  std::map<int, SlurmTaskState> s = by_task(parse_scontrol(fixture("scontrol_timeout.txt")));
  CHECK(verdict(s, 5).kind == EndKind::TimedOut);
  std::map<int, SlurmTaskState> n = by_task(parse_squeue(fixture("squeue_node_fail.txt")));
  REQUIRE(n.size() == 2);
  CHECK(verdict(n, 0).phase == TaskPhase::Lost);
  CHECK(verdict(n, 1).message.find("NODE_FAIL") != std::string::npos);
  CHECK(parse_squeue(fixture("squeue_unknown_job.txt")).empty());
  CHECK(parse_scontrol(fixture("scontrol_unknown_job.txt")).empty());
  CHECK(fixture("squeue_unknown_job.status") == "1\n");
}

TEST_CASE("slurm: scontrol groups pending tasks; the ranges expand") {
  std::vector<SlurmTaskState> p = parse_scontrol(fixture("scontrol_pending_range.txt"));
  REQUIRE(p.size() == 10);
  for (int i = 0; i < 10; ++i) {
    CHECK(p[static_cast<std::size_t>(i)].task == i);
    CHECK(p[static_cast<std::size_t>(i)].state == "PENDING");
  }
  CHECK(expand_task_ids("3") == std::vector<int>{3});
  CHECK(expand_task_ids("1,4-6") == std::vector<int>{1, 4, 5, 6});
  CHECK(expand_task_ids("0-3%2") == std::vector<int>{0, 1, 2, 3});
  CHECK(expand_task_ids("5-3").empty());
  CHECK(expand_task_ids("x").empty());
  CHECK(expand_task_ids("").empty());
}

TEST_CASE("slurm: a vanished task counts only with its exit file; other verdicts") {
  TaskVerdict gone = judge(std::nullopt, std::nullopt);
  CHECK(gone.phase == TaskPhase::Lost);
  TaskVerdict done = judge(std::nullopt, 0);
  CHECK((done.phase == TaskPhase::Ended && done.kind == EndKind::Exited && done.code == 0));
  CHECK(judge(std::nullopt, 4).code == 4);
  int code = 0, sig = 0;
  split_wait_status(768, code, sig);
  CHECK((code == 3 && sig == 0));
  split_wait_status(9, code, sig);
  CHECK((code == 0 && sig == 9));
  // Not seen on the test cluster (no cgroups): written after squeue's format.
  std::vector<SlurmTaskState> oom = parse_squeue("5_0|5|0|OUT_OF_MEMORY|OutOfMemory|9|node7|\n"
                                                 "5_1|5|1|FAILED|NonZeroExitCode|24832|node7|\n"
                                                 "5_2|5|2|PREEMPTED|None|15|node8|\n"
                                                 "5_3|5|3|COMPLETING|None|0|node8|\n"
                                                 "6|6|N/A|RUNNING|None|0|node9|\n");
  REQUIRE(oom.size() == 4);
  CHECK(judge(oom[0], std::nullopt).message.find("memory") != std::string::npos);
  TaskVerdict unwritable = judge(oom[1], std::nullopt);  // 24832 = 97 << 8
  CHECK(unwritable.kind == EndKind::NotStarted);
  CHECK(unwritable.message.find("filesystem every node shares") != std::string::npos);
  CHECK(unwritable.message.find("node7") != std::string::npos);
  CHECK(judge(oom[2], std::nullopt).phase == TaskPhase::Lost);
  CHECK(judge(oom[3], std::nullopt).phase == TaskPhase::Active);
  // Recorded from a node that does not see the run directory (cluster.sh --hide).
  std::vector<SlurmTaskState> hidden = parse_squeue("2_0|2|0|FAILED|JobLaunchFailure|53|localhost|\n");
  REQUIRE(hidden.size() == 1);
  TaskVerdict never = judge(hidden[0], std::nullopt, false);
  CHECK(never.kind == EndKind::NotStarted);
  CHECK(never.message.find("every node shares") != std::string::npos);
  CHECK(judge(hidden[0], std::nullopt, true).kind == EndKind::Signalled);
}

namespace {

SlurmArray sample_array(const std::string& dir) {
  TrainingJob a{7, {"/abs/revolvec", "train", "/run/individuals/7/program.rv", "--out", "/run/x"}, dir + "/t0",
                dir + "/t0/train.log", 600};
  TrainingJob b{8, {"sh", "-c", "echo \"it's task $1\"; exit 3", "sh", "one two"}, dir + "/t1", dir + "/t1/train.log", 600};
  return {"revolvec-test-0001", dir + "/slurm", {a, b}};
}

}  // namespace

TEST_CASE("slurm: the batch script's options") {
  SlurmArray a = sample_array("/run");
  ExecutorSection e;
  std::string s = sbatch_script(a, e, 3, 600);
  CHECK(s.rfind("#!/bin/bash\n", 0) == 0);
  CHECK(s.find("#SBATCH --job-name=revolvec-test-0001\n") != std::string::npos);
  CHECK(s.find("#SBATCH --array=0-1\n") != std::string::npos);
  CHECK(s.find("#SBATCH --output=/run/slurm/revolvec-test-0001-%a.out\n") != std::string::npos);
  CHECK(s.find("#SBATCH --cpus-per-task=3\n") != std::string::npos);
  CHECK(s.find("#SBATCH --time=10\n") != std::string::npos);
  CHECK(s.find("--partition") == std::string::npos);
  CHECK(s.find("--account") == std::string::npos);
  CHECK(s.find("--mem") == std::string::npos);
  CHECK(s.find("command=('/abs/revolvec' 'train' '/run/individuals/7/program.rv' '--out' '/run/x')") != std::string::npos);
  e.partition = "gpu";
  e.account = "rl-lab";
  e.time_limit = "1-12:00:00";
  e.cpus_per_task = 8;
  e.memory_per_task = "16G";
  e.sbatch_options = {"--qos=long", "--gres=gpu:1"};
  s = sbatch_script(a, e, 3, 600);
  for (const char* line : {"#SBATCH --partition=gpu\n", "#SBATCH --account=rl-lab\n", "#SBATCH --time=1-12:00:00\n",
                           "#SBATCH --cpus-per-task=8\n", "#SBATCH --mem=16G\n", "#SBATCH --qos=long\n",
                           "#SBATCH --gres=gpu:1\n"}) {
    CHECK_MESSAGE(s.find(line) != std::string::npos, line);
  }
  CHECK(s.find("#SBATCH") < s.find("set -u"));  // sbatch stops reading directives at the first command
  ExecutorSection d;
  CHECK(slurm_time_limit(d, 61) == "2");
  CHECK(slurm_time_limit(d, 1) == "1");
  CHECK(slurm_time_limit(d, 86400) == "1440");
  CHECK(shell_quote("it's") == "'it'\\''s'");
  CHECK(slurm_output_path(a, 1) == "/run/slurm/revolvec-test-0001-1.out");
}

TEST_CASE("slurm: the batch script runs its task's command, logs it and records the exit status") {
  std::string dir = test::temp_dir("slurm_script");
  SlurmArray a = sample_array(dir);
  std::filesystem::create_directories(dir + "/t1");
  std::string path = dir + "/array.sh";
  std::ofstream(path) << sbatch_script(a, ExecutorSection{}, 1, 60);
  CHECK(run_command({"bash", "-n", path}, 30).ok());
  CommandResult r = run_command({"env", "SLURM_ARRAY_TASK_ID=1", "SLURM_ARRAY_JOB_ID=42", "bash", path}, 30);
  CHECK(r.exit_code == 3);
  std::ifstream log(dir + "/t1/train.log");
  std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  CHECK(text.find("individual 8, Slurm job 42_1") != std::string::npos);
  CHECK(text.find("it's task one two") != std::string::npos);
  std::ifstream exit_file(dir + "/t1/" + kExitFile);
  int status = -1;
  exit_file >> status;
  CHECK(status == 3);
  // Task 0's directory does not exist here: the node "cannot write" it.
  r = run_command({"env", "SLURM_ARRAY_TASK_ID=0", "SLURM_ARRAY_JOB_ID=42", "bash", path}, 30);
  CHECK(r.exit_code == kCannotWriteStatus);
  CHECK(r.err.find("shared by every node") != std::string::npos);
  CHECK(run_command({"env", "SLURM_ARRAY_TASK_ID=5", "bash", path}, 30).exit_code == 2);
}

TEST_CASE("slurm: run_command tells a missing program from a failing one, and times out") {
  CommandResult missing = run_command({"revolvec-no-such-command"}, 5);
  CHECK(!missing.started);
  CHECK(missing.describe().find("not found on PATH") != std::string::npos);
  CommandResult failing = run_command({"sh", "-c", "echo out; echo oops >&2; exit 4"}, 5);
  CHECK(failing.exit_code == 4);
  CHECK(failing.out == "out\n");
  CHECK(failing.describe() == "exit status 4: oops");
  CommandResult slow = run_command({"sleep", "30"}, 0.2);
  CHECK(slow.timed_out);
}

TEST_CASE("config: the [executor] table") {
  RunConfig c = parse_config("[executor]\nkind = \"slurm\"\npartition = \"gpu\"\ntime_limit = \"4:00:00\"\n"
                             "memory_per_task = \"8G\"\nsbatch_options = [\"--qos=long\"]\nresubmissions = 1\n",
                             "e.toml");
  CHECK(c.executor.kind == "slurm");
  CHECK(c.executor.partition == "gpu");
  CHECK(c.executor.sbatch_options == std::vector<std::string>{"--qos=long"});
  RunConfig back = parse_config(config_to_toml(c), "resolved.toml");
  CHECK(config_to_toml(back) == config_to_toml(c));
  CHECK(parse_config("[training]\nexecutor = \"slurm\"\n", "old.toml").executor.kind == "slurm");  // before [executor]
  CHECK(parse_config("", "empty.toml").executor.kind == "local");
  CHECK(parse_config("", "s.toml", {"executor.time_limit=90"}).executor.time_limit == "90");  // minutes
  CHECK(parse_config("[executor]\nmemory_per_task = 4096\n", "m.toml").executor.memory_per_task == "4096");
  CHECK_THROWS_WITH_AS(parse_config("[executor]\nkind = \"pbs\"\n", "k.toml"),
                       doctest::Contains("`executor.kind` must be one of local, slurm"), ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("[executor]\ntime_limit = \"two hours\"\n", "t.toml"),
                       doctest::Contains("t.toml:2:14: `executor.time_limit` must be a Slurm time"), ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("[executor]\nmemory_per_task = \"lots\"\n", "m.toml"),
                       doctest::Contains("must be a Slurm size"), ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("[executor]\nsbatch_options = [\"qos=long\"]\n", "o.toml"),
                       doctest::Contains("is not an sbatch option"), ConfigError);
  CHECK_THROWS_WITH_AS(parse_config("[executor]\nqueue = \"gpu\"\n", "q.toml"),
                       doctest::Contains("unknown key `executor.queue` (known keys in [executor]: kind, partition"), ConfigError);
}
