// The slurm executor's bookkeeping against stand-ins for sbatch, squeue and
// scancel (shell scripts first on PATH: sbatch numbers the arrays 1, 2, ...,
// squeue prints what the test wrote into squeue.txt): resubmission of lost
// tasks up to the limit, exit files, cancellation, and reattaching by
// handle, by the slurm-job file and by the array's name. poll_seconds = 0
// makes every poll(0) exactly one squeue call, so nothing depends on time.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "evolution/execute/slurm_executor.h"
#include "support.h"

using namespace rv::evo;

namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

// Fake Slurm commands in DIR/bin, state in DIR/fake; PATH points there.
struct FakeSlurm {
  std::string dir, old_path;
  explicit FakeSlurm(const std::string& d) : dir(d), old_path(getenv("PATH")) {
    put(dir + "/bin/sbatch",
        "#!/bin/bash\nn=$(( $(cat " + dir + "/fake/count 2>/dev/null || echo 0) + 1 ))\necho $n >" + dir +
            "/fake/count\necho \"$2\" >>" + dir + "/fake/scripts\necho $n\n");
    put(dir + "/bin/squeue",
        "#!/bin/bash\nfor a; do case $a in --name=*) cat " + dir + "/fake/name-${a#--name=} 2>/dev/null; exit 0;; esac; done\n"
        "cat " + dir + "/fake/squeue.txt\n");
    put(dir + "/bin/scancel", "#!/bin/bash\necho \"$@\" >>" + dir + "/fake/cancelled\n");
    for (const char* c : {"sbatch", "squeue", "scancel"}) fs::permissions(dir + "/bin/" + c, fs::perms::owner_all);
    put(dir + "/fake/squeue.txt", "");
    setenv("PATH", (dir + "/bin:" + old_path).c_str(), 1);
  }
  ~FakeSlurm() { setenv("PATH", old_path.c_str(), 1); }
  void queue(const std::string& lines) { put(dir + "/fake/squeue.txt", lines); }
  int submissions() const { return std::atoi(slurp(dir + "/fake/count").c_str()); }
};

TrainingJob job(const std::string& run, int64_t id) {
  std::string out = fmt::format("{}/individuals/{}/train-1", run, id);
  fs::create_directories(out);
  return {id, {"/bin/true"}, out, out + "/train.log", 60};
}

SlurmSettings settings(const std::string& run) {
  SlurmSettings s;
  s.executor.kind = "slurm";
  s.executor.poll_seconds = 0;
  s.executor.resubmissions = 2;
  s.run_dir = run;
  s.run_name = "unit";
  return s;
}

}  // namespace

TEST_CASE("slurm executor: lost tasks are resubmitted up to the limit, exit files end tasks") {
  std::string dir = test::temp_dir("slurm_executor");
  FakeSlurm slurm(dir);
  std::string run = dir + "/run";
  SlurmExecutor exec(settings(run));
  std::vector<TrainingJob> jobs{job(run, 1), job(run, 2)};
  std::vector<std::string> handles = exec.submit(jobs);
  CHECK(handles == std::vector<std::string>{"slurm:1_0", "slurm:1_1"});
  CHECK(slurp(jobs[0].out_dir + "/slurm-job").rfind("1_0 revolvec-unit-", 0) == 0);
  CHECK(exec.active() == 2);
  slurm.queue("1_0|1|0|NODE_FAIL|NodeDown|15|n1|\n1_1|1|1|RUNNING|None|0|n1|\n");
  CHECK(exec.poll(std::chrono::milliseconds(0)).empty());
  CHECK(slurm.submissions() == 2);  // task 0 again, as array 2
  CHECK(exec.running() == 1);
  CHECK(slurp(jobs[0].log_path).find("lost by the cluster; resubmitted") != std::string::npos);
  slurm.queue("2_0|2|0|NODE_FAIL|NodeDown|15|n1|\n1_1|1|1|RUNNING|None|0|n1|\n");
  CHECK(exec.poll(std::chrono::milliseconds(0)).empty());
  CHECK(slurm.submissions() == 3);
  slurm.queue("3_0|3|0|BOOT_FAIL|None|0|n2|\n1_1|1|1|RUNNING|None|0|n1|\n");
  std::vector<JobEnd> ended = exec.poll(std::chrono::milliseconds(0));
  REQUIRE(ended.size() == 1);
  CHECK(ended[0].individual == 1);
  CHECK(ended[0].kind == EndKind::Lost);
  CHECK(ended[0].message.find("after 2 resubmissions") != std::string::npos);
  CHECK(slurm.submissions() == 3);
  put(jobs[1].out_dir + "/slurm-exit", "4\n");  // the training returned 4; squeue has not caught up
  ended = exec.poll(std::chrono::milliseconds(0));
  REQUIRE(ended.size() == 1);
  CHECK((ended[0].individual == 2 && ended[0].kind == EndKind::Exited && ended[0].exit_code == 4));
  CHECK(exec.active() == 0);
}

TEST_CASE("slurm executor: cancel_all cancels the arrays; reattach by handle, file or name") {
  std::string dir = test::temp_dir("slurm_reattach");
  FakeSlurm slurm(dir);
  std::string run = dir + "/run";
  {
    SlurmExecutor first(settings(run));
    first.submit(std::vector<TrainingJob>{job(run, 1), job(run, 2)});
    first.cancel_all();
    CHECK(slurp(dir + "/fake/cancelled") == "1\n");
    CHECK(first.active() == 0);
  }
  SlurmExecutor exec(settings(run));
  slurm.queue("1_0|1|0|RUNNING|None|0|n1|\n7_0|7|0|PENDING|Priority|0||\n");
  CHECK(exec.reattach(job(run, 1), "slurm:1_0"));
  CHECK_FALSE(exec.reattach(job(run, 2), "slurm:1_1"));  // not listed, no exit file: train it again
  put(run + "/individuals/2/train-1/slurm-exit", "0\n");
  CHECK(exec.reattach(job(run, 2), ""));  // by its slurm-job file; gone but finished
  put(run + "/individuals/3/train-1/slurm-job", "revolvec-unit-0000beef 0\n");  // killed before sbatch answered
  put(dir + "/fake/name-revolvec-unit-0000beef", "7_0|7|0|PENDING|Priority|0||\n");
  CHECK(exec.reattach(job(run, 3), ""));
  put(run + "/individuals/4/train-1/slurm-job", "revolvec-unit-00000000 0\n");  // killed before sbatch ran
  CHECK_FALSE(exec.reattach(job(run, 4), ""));
  CHECK(exec.active() == 3);
  CHECK(slurm.submissions() == 1);  // reattaching submits nothing
  std::vector<JobEnd> ended = exec.poll(std::chrono::milliseconds(0));
  REQUIRE(ended.size() == 1);
  CHECK((ended[0].individual == 2 && ended[0].kind == EndKind::Exited && ended[0].exit_code == 0));
  CHECK(exec.active() == 2);
  CHECK(exec.running() == 1);
  CHECK(slurm.submissions() == 1);
}
