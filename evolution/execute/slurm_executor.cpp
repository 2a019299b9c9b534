#include "evolution/execute/slurm_executor.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "evolution/execute/slurm_probe.h"
#include "evolution/execute/subprocess.h"
#include "evolution/run/run_dir.h"

namespace rv::evo {

namespace fs = std::filesystem;

namespace {

constexpr double kCommandTimeout = 120;  // sbatch, squeue, scancel

std::optional<std::string> read_small(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<int> read_exit_file(const std::string& dir) {
  std::optional<std::string> text = read_small((fs::path(dir) / kExitFile).string());
  if (!text) return std::nullopt;
  try {
    return std::stoi(*text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Appends Slurm's output file of a task (its notes, e.g. "DUE TO TIME
// LIMIT") to the training log, where the loop's error message quotes it.
void append_slurm_output(const std::string& from, const std::string& log) {
  std::optional<std::string> text = read_small(from);
  if (!text || text->empty()) return;
  std::ofstream out(log, std::ios::app);
  out << "--- Slurm's output for this task (" << from << ") ---\n" << *text;
}

// The array's job name from a task's slurm-job file ("ID_TASK NAME").
std::string job_name_of(const std::string& dir) {
  std::optional<std::string> file = read_small((fs::path(dir) / kJobFile).string());
  if (!file) return "";
  std::istringstream in(*file);
  std::string handle, name;
  in >> handle >> name;
  return name;
}

// Whether the batch script ran far enough to log its first line.
bool script_started(const std::string& log) {
  std::ifstream in(log);
  std::string first;
  std::getline(in, first);
  return first.rfind("revolvec: individual", 0) == 0;
}

std::string sanitize(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  return s.substr(0, 40);
}

std::string sbatch_error(const CommandResult& r) {
  if (!r.started) {
    return fmt::format("cannot submit to Slurm: {}. Install Slurm's client commands (Debian: slurm-client) "
                       "on this machine, or set executor.kind = \"local\"", r.error);
  }
  std::string err = r.err.empty() ? r.out : r.err;
  while (!err.empty() && err.back() == '\n') err.pop_back();
  std::string hint;
  if (err.find("ontact") != std::string::npos || err.find("onfiguration") != std::string::npos) {
    hint = " (is slurmctld up, and does SLURM_CONF or /etc/slurm/slurm.conf point to it?)";
  } else if (err.find("artition") != std::string::npos || err.find("ccount") != std::string::npos) {
    hint = " (check executor.partition and executor.account against `sinfo` and `sacctmgr show assoc`)";
  } else {
    hint = " (check the #SBATCH options in the script: executor.* in the run configuration)";
  }
  return fmt::format("sbatch rejected the job array: {}{}", r.timed_out ? "no answer in time" : err, hint);
}

}  // namespace

SlurmExecutor::SlurmExecutor(SlurmSettings settings) : s_(std::move(settings)) {}

std::string SlurmExecutor::work_dir() const { return (fs::path(s_.run_dir) / "slurm").string(); }

std::string SlurmExecutor::new_job_name() const {
  std::random_device rd;
  return fmt::format("revolvec-{}-{:08x}", sanitize(s_.run_name), rd());
}

std::string SlurmExecutor::prepare() {
  if (s_.run_dir.find_first_of(" \t\n") != std::string::npos) {
    throw std::runtime_error(fmt::format("the run directory `{}` contains white space, which #SBATCH lines cannot "
                                         "carry: choose another run.directory or --run-dir", s_.run_dir));
  }
  fs::create_directories(work_dir());
  if (!s_.executor.probe) return "slurm: the probe job is off (executor.probe = false)";
  return run_probe(s_, work_dir());
}

std::string SlurmExecutor::dry_run(std::span<const TrainingJob> jobs) const {
  SlurmArray a{new_job_name(), work_dir(), {jobs.begin(), jobs.end()}};
  return fmt::format("# sbatch --parsable {}/{}.sh\n{}", a.work_dir, a.job_name,
                     sbatch_script(a, s_.executor, s_.threads, s_.timeout_seconds));
}

int64_t SlurmExecutor::sbatch(const SlurmArray& a) {
  std::string script = fmt::format("{}/{}.sh", a.work_dir, a.job_name);
  write_file_atomic(script, sbatch_script(a, s_.executor, s_.threads, s_.timeout_seconds));
  CommandResult r = run_command({"sbatch", "--parsable", script}, kCommandTimeout);
  if (!r.ok()) throw std::runtime_error(sbatch_error(r));
  try {
    return std::stoll(r.out.substr(0, r.out.find(';')));  // "ID" or "ID;CLUSTER"
  } catch (const std::exception&) {
    throw std::runtime_error(fmt::format("sbatch printed `{}` instead of a job id", r.out));
  }
}

std::vector<std::string> SlurmExecutor::start_array(std::vector<TrainingJob> jobs, int resubmissions) {
  SlurmArray a{new_job_name(), work_dir(), std::move(jobs)};
  fs::create_directories(a.work_dir);
  // Named before sbatch runs: a loop killed in between finds the array by name.
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    write_file_atomic((fs::path(a.tasks[i].out_dir) / kJobFile).string(), fmt::format("{} {}\n", a.job_name, i));
  }
  int64_t id = sbatch(a);
  std::vector<std::string> handles;
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    std::string handle = fmt::format("{}_{}", id, i);
    write_file_atomic((fs::path(a.tasks[i].out_dir) / kJobFile).string(), fmt::format("{} {}\n", handle, a.job_name));
    handles.push_back("slurm:" + handle);
    tasks_.push_back({a.tasks[i], id, static_cast<int>(i), a.job_name, resubmissions, false, Clock::now(), {}});
  }
  next_query_ = Clock::now();
  return handles;
}

std::vector<std::string> SlurmExecutor::submit(std::span<const TrainingJob> jobs) {
  if (jobs.empty()) return {};
  std::vector<TrainingJob> copy(jobs.begin(), jobs.end());
  for (TrainingJob& j : copy) {
    // A relative program path means the loop's directory, as it would locally; tasks start in RUN/slurm.
    if (!j.argv.empty() && j.argv[0].find('/') != std::string::npos && fs::path(j.argv[0]).is_relative()) {
      j.argv[0] = fs::absolute(j.argv[0]).lexically_normal().string();
    }
  }
  return start_array(std::move(copy), 0);
}

std::optional<std::vector<SlurmTaskState>> SlurmExecutor::query(const std::vector<int64_t>& arrays,
                                                                const std::string& name) {
  std::vector<std::string> argv{"squeue", "--noheader", "--array", "--states=all", "--Format", kSqueueFields};
  if (!name.empty()) argv.push_back("--name=" + name);
  if (!arrays.empty()) argv.push_back(fmt::format("--jobs={}", fmt::join(arrays, ",")));
  CommandResult r = run_command(argv, kCommandTimeout);
  // Every id unknown: squeue exits 1 (quietly, or "Invalid job id").
  bool unknown = r.started && !r.timed_out && r.exit_code == 1 &&
                 (r.err.empty() || r.err.find("nvalid job id") != std::string::npos);
  if (r.ok() || unknown) {
    failed_queries_ = 0;
    return parse_squeue(r.out);
  }
  if (failed_queries_++ % 10 == 0) {
    fmt::print(stderr, "revolvec: squeue failed ({}); still waiting for the tasks\n", r.describe());
  }
  return std::nullopt;
}

std::optional<int64_t> SlurmExecutor::find_array(const TrainingJob& job, const std::string& handle, int& index) {
  long long id = 0;
  if (std::sscanf(handle.c_str(), "slurm:%lld_%d", &id, &index) == 2) return id;
  std::optional<std::string> file = read_small((fs::path(job.out_dir) / kJobFile).string());
  if (!file) return std::nullopt;
  char name[256] = {0};
  if (std::sscanf(file->c_str(), "%lld_%d", &id, &index) == 2) return id;  // "ID_TASK NAME"
  if (std::sscanf(file->c_str(), "%255s %d", name, &index) != 2) return std::nullopt;
  std::optional<std::vector<SlurmTaskState>> found = query({}, name);  // killed between naming and sbatch's answer?
  if (!found) throw std::runtime_error("cannot reach Slurm to look for tasks of the earlier process (squeue failed)");
  if (found->empty()) return std::nullopt;  // never submitted
  return found->front().array_job;
}

bool SlurmExecutor::reattach(const TrainingJob& job, const std::string& handle) {
  int index = 0;
  std::optional<int64_t> id = find_array(job, handle, index);
  if (!id) return false;
  std::optional<std::vector<SlurmTaskState>> states = query({*id});
  if (!states) throw std::runtime_error(fmt::format("cannot reach Slurm to reattach to job {} (squeue failed)", *id));
  bool listed = std::any_of(states->begin(), states->end(),
                            [&](const SlurmTaskState& s) { return s.task == index && s.array_job == *id; });
  if (!listed && !read_exit_file(job.out_dir)) return false;  // gone without a trace: train it again
  TrainingJob j = job;
  if (j.log_path.empty()) j.log_path = (fs::path(j.out_dir) / "train.log").string();
  tasks_.push_back({j, *id, index, job_name_of(job.out_dir), 0, false, Clock::now(), {}});
  next_query_ = Clock::now();
  return true;
}

std::size_t SlurmExecutor::running() const {
  return static_cast<std::size_t>(std::count_if(tasks_.begin(), tasks_.end(), [](const Task& t) { return t.running; }));
}

JobEnd SlurmExecutor::end_of(const Task& t, const TaskVerdict& v) const {
  double wall = std::chrono::duration<double>(Clock::now() - t.submitted).count();
  std::string message = fmt::format("Slurm task {}_{} {}", t.array_job, t.index, v.message);
  return job_end(t.job, v.kind, v.code, message, wall);
}

// Applies one verdict; true when the task is finished with (reported or lost).
bool SlurmExecutor::settle(Task& t, const TaskVerdict& v, std::vector<JobEnd>& ended, std::vector<Task>& lost) {
  if (v.phase == TaskPhase::Active) {
    t.running = v.message == "RUNNING" || v.message == "COMPLETING" || v.message == "CONFIGURING";
    return false;
  }
  if (v.phase == TaskPhase::Ended && v.kind == EndKind::Exited && v.code == 0 && !read_exit_file(t.job.out_dir)) {
    if (!t.completed_without_exit_file) t.completed_without_exit_file = Clock::now();
    double waited = std::chrono::duration<double>(Clock::now() - *t.completed_without_exit_file).count();
    if (waited < kResultGraceSeconds) return false;  // the shared filesystem may show it late
  }
  if (!t.job_name.empty()) append_slurm_output(slurm_output_path(work_dir(), t.job_name, t.index), t.job.log_path);
  if (v.phase == TaskPhase::Lost && t.resubmissions < s_.executor.resubmissions) {
    lost.push_back(t);
    return true;
  }
  JobEnd end = end_of(t, v);
  if (v.phase == TaskPhase::Lost && t.resubmissions > 0) end.message += fmt::format(" (after {} resubmissions)", t.resubmissions);
  ended.push_back(std::move(end));
  return true;
}

void SlurmExecutor::refresh(std::vector<JobEnd>& ended) {
  std::set<int64_t> ids;
  for (const Task& t : tasks_) ids.insert(t.array_job);
  std::optional<std::vector<SlurmTaskState>> states = query({ids.begin(), ids.end()});
  if (!states) return;
  std::map<std::pair<int64_t, int>, SlurmTaskState> by_task;
  for (SlurmTaskState& s : *states) by_task[{s.array_job, s.task}] = std::move(s);
  std::vector<Task> lost;
  std::erase_if(tasks_, [&](Task& t) {
    auto it = by_task.find({t.array_job, t.index});
    std::optional<SlurmTaskState> state;
    if (it != by_task.end()) state = it->second;
    std::optional<int> exit_file = state ? std::nullopt : read_exit_file(t.job.out_dir);
    return settle(t, judge(state, exit_file, script_started(t.job.log_path)), ended, lost);
  });
  if (!lost.empty()) resubmit(std::move(lost), ended);
}

void SlurmExecutor::resubmit(std::vector<Task> lost, std::vector<JobEnd>& ended) {
  std::vector<TrainingJob> jobs;
  for (const Task& t : lost) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(t.job.out_dir, ec)) {
      if (e.path() != t.job.log_path) fs::remove_all(e.path(), ec);
    }
    std::ofstream(t.job.log_path, std::ios::app)
        << fmt::format("revolvec: Slurm task {}_{} was lost by the cluster; resubmitted\n", t.array_job, t.index);
    jobs.push_back(t.job);
  }
  try {
    start_array(jobs, lost.front().resubmissions + 1);
  } catch (const std::exception& e) {
    for (const Task& t : lost) ended.push_back(end_of(t, {TaskPhase::Ended, EndKind::NotStarted, 0, e.what()}));
  }
}

void SlurmExecutor::collect_exit_files(std::vector<JobEnd>& ended) {
  std::vector<Task> lost;  // stays empty: an exit file is an end
  std::erase_if(tasks_, [&](Task& t) {
    std::optional<int> code = read_exit_file(t.job.out_dir);
    if (!code) return false;
    return settle(t, {TaskPhase::Ended, EndKind::Exited, *code, fmt::format("exit status {}", *code)}, ended, lost);
  });
}

std::vector<JobEnd> SlurmExecutor::poll(std::chrono::milliseconds wait) {
  std::vector<JobEnd> ended;
  auto deadline = Clock::now() + wait;
  for (;;) {
    auto query_interval = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(s_.executor.poll_seconds));
    if (!tasks_.empty() && Clock::now() >= next_look_) {
      collect_exit_files(ended);
      next_look_ = Clock::now() + std::min<Clock::duration>(kExitFileInterval, query_interval);
    }
    if (!tasks_.empty() && Clock::now() >= next_query_) {
      refresh(ended);
      next_query_ = Clock::now() + query_interval;
    }
    if (!ended.empty() || tasks_.empty() || Clock::now() >= deadline) break;
    std::this_thread::sleep_until(std::min({deadline, next_query_, next_look_}));
  }
  return ended;
}

void SlurmExecutor::cancel_all() {
  std::set<int64_t> ids;
  for (const Task& t : tasks_) ids.insert(t.array_job);
  tasks_.clear();
  if (ids.empty()) return;
  std::vector<std::string> argv{"scancel"};
  for (int64_t id : ids) argv.push_back(std::to_string(id));
  CommandResult r = run_command(argv, kCommandTimeout);
  if (!r.ok()) fmt::print(stderr, "revolvec: scancel {} failed ({}): cancel them by hand\n", fmt::join(ids, " "), r.describe());
}

}  // namespace rv::evo
