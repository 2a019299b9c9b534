// What a training keeps of its experience for the children that start from
// it (the warm start, docs/evolution.md "Warm-started children").
//
// A replay buffer holds rewards, which belong to the program that trained;
// a child has another program, so what it inherits must be the inputs of a
// reward, not its value. The log therefore stores with each transition the
// reward-visible variable slots of the task, in float64 (bench_relabel
// measured float32 five times slower to relabel and 1.8% of the loop task's
// totals off by more than 1e-6), next to the observation pair, the action in
// the environment's units and the bootstrap mask. A child recomputes every
// reward from the slots (relabel.h) and fills its own learner's replay.
//
// The log is a ring of at most `capacity` transitions that grows as it is
// filled, so a log sized for a million steps costs nothing until used.
//
// File (transitions.bin), little-endian, written by rename so a reader never
// sees half a file:
//   "RVTRANS1" u64 version(1) u64 task_len task u64 obs act slots count
//   count x obs f32 | count x act f64 | count x obs f32 | count x u8 | count x slots f64
// oldest transition first.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rv::rl {

class TransitionLog {
 public:
  TransitionLog() = default;
  TransitionLog(std::size_t capacity, std::size_t obs_dim, std::size_t act_dim, std::size_t slots);

  // Bytes one transition takes in memory and on disk.
  static std::size_t bytes_per_transition(std::size_t obs_dim, std::size_t act_dim, std::size_t slots);

  void add(std::span<const float> obs, std::span<const double> action, std::span<const float> next_obs,
           bool terminated, std::span<const double> slots);

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t obs_dim() const { return obs_dim_; }
  std::size_t act_dim() const { return act_dim_; }
  std::size_t slot_count() const { return slots_; }

  // Transition `k` counted from the oldest (k < size()).
  std::span<const float> obs(std::size_t k) const { return {&obs_[row(k) * obs_dim_], obs_dim_}; }
  std::span<const double> action(std::size_t k) const { return {&actions_[row(k) * act_dim_], act_dim_}; }
  std::span<const float> next_obs(std::size_t k) const { return {&next_obs_[row(k) * obs_dim_], obs_dim_}; }
  bool terminated(std::size_t k) const { return terminated_[row(k)] != 0; }
  std::span<const double> slots(std::size_t k) const { return {&slots_data_[row(k) * slots_], slots_}; }

  // Writes the log to `path` for `task`; throws with the path on I/O errors.
  void save(const std::string& path, const std::string& task) const;
  // Reads a log written by save; `task` is set to the task it was written
  // for. Throws, naming the file, when it is missing, truncated or foreign.
  static TransitionLog load(const std::string& path, std::string& task);

 private:
  std::size_t row(std::size_t k) const { return size_ < capacity_ ? k : (next_ + k) % capacity_; }

  std::size_t capacity_ = 0, obs_dim_ = 0, act_dim_ = 0, slots_ = 0;
  std::size_t next_ = 0, size_ = 0;
  std::vector<float> obs_, next_obs_;
  std::vector<double> actions_, slots_data_;
  std::vector<uint8_t> terminated_;
};

// One log from several parents' (a crossover child's): at most `capacity`
// transitions, the newest of each parent in equal shares (a parent with
// fewer leaves its share to the others), interleaved so neither parent's
// experience is all older than the other's.
TransitionLog merge_logs(const std::vector<TransitionLog>& parents, std::size_t capacity);

}  // namespace rv::rl
