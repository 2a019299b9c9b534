// Experience replay: a fixed-capacity ring of transitions stored as
// contiguous float32 columns (observations, actions, rewards, next
// observations, terminal flags), so a sampled batch is gathered straight into
// the tensors of an update with no per-transition allocation.
//
// `terminated` is the bootstrap mask: true only when the task ended (a fall,
// a collision, success); an episode cut by its time limit stores false.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rv::rl {

class ReplayBuffer {
 public:
  ReplayBuffer(std::size_t capacity, std::size_t obs_dim, std::size_t act_dim);

  void add(std::span<const float> obs, std::span<const float> action, float reward,
           std::span<const float> next_obs, bool terminated);

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t obs_dim() const { return obs_dim_; }
  std::size_t act_dim() const { return act_dim_; }

  // Copies transitions `indices` into row-major batch arrays (caller-sized:
  // obs and next_obs indices.size() x obs_dim, actions x act_dim).
  void gather(std::span<const std::size_t> indices, float* obs, float* actions, float* rewards,
              float* next_obs, float* terminated) const;

  // Binary checkpoint of the contents; load checks the dimensions.
  void save(const std::string& path) const;
  void load(const std::string& path);

 private:
  std::size_t capacity_, obs_dim_, act_dim_;
  std::size_t next_ = 0, size_ = 0;
  std::vector<float> obs_, actions_, rewards_, next_obs_, terminated_;
};

}  // namespace rv::rl
