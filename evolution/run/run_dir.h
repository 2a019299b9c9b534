// The layout of a run directory and the few file operations on it:
//   RUN/run.db                 the run database (store/run_db.h)
//   RUN/config.toml            the resolved configuration (--resume reads it)
//   RUN/lock                   held (flock) by the process evolving the run
//   RUN/best.rv                the fittest program, rewritten after each generation
//   RUN/individuals/<id>/program.rv
//   RUN/individuals/<id>/llm.json            the LLM transcript of its proposal
//   RUN/individuals/<id>/train-<k>/          one directory per training attempt:
//                         result.json, train.log, policy, trajectories, curve
//   RUN/individuals/<id>/seed-<r>-<k>/       further fitness seeds (training.seeds_per_individual)
//   RUN/individuals/<id>/final-<r>-<k>/      the final re-evaluation's fresh seeds
//                         (replica r, attempt k; laid out as train-<k>)
//   RUN/individuals/<id>/video_<k>.webm      human mode: the judged rollouts
// A fresh directory per training attempt means a stale trainer can never
// overwrite the result of the attempt that counts.
#pragma once

#include <cstdint>
#include <string>

namespace rv::evo {

class RunDir {
 public:
  explicit RunDir(std::string root);

  const std::string& root() const { return root_; }
  std::string db_path() const;
  std::string config_path() const;
  std::string best_path() const;
  std::string individual_dir(int64_t id) const;
  std::string program_path(int64_t id) const;
  std::string training_dir(int64_t id, int attempt) const;
  std::string evaluation_dir(int64_t id, const std::string& purpose, int replica, int attempt) const;

  // Holds RUN/lock until destruction; throws naming the holder when another
  // process has it.
  void lock();
  ~RunDir();
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;

 private:
  std::string root_;
  int lock_fd_ = -1;
};

// Writes `text` to `path` through a temporary file and a rename, so a kill
// leaves the old content or the new, never half a file. Creates parent
// directories. Throws std::runtime_error with the path and the reason (a
// full disk included).
void write_file_atomic(const std::string& path, const std::string& text);
std::string read_file(const std::string& path);  // throws when unreadable

}  // namespace rv::evo
