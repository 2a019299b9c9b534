#include "rl/replay_buffer.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace rv::rl {

ReplayBuffer::ReplayBuffer(std::size_t capacity, std::size_t obs_dim, std::size_t act_dim)
    : capacity_(capacity), obs_dim_(obs_dim), act_dim_(act_dim), obs_(capacity * obs_dim),
      actions_(capacity * act_dim), rewards_(capacity), next_obs_(capacity * obs_dim),
      terminated_(capacity) {
  if (capacity == 0) throw std::invalid_argument("replay buffer capacity must be positive");
}

void ReplayBuffer::add(std::span<const float> obs, std::span<const float> action, float reward,
                       std::span<const float> next_obs, bool terminated) {
  if (obs.size() != obs_dim_ || next_obs.size() != obs_dim_ || action.size() != act_dim_) {
    throw std::invalid_argument("replay buffer: transition of the wrong shape");
  }
  std::memcpy(&obs_[next_ * obs_dim_], obs.data(), obs_dim_ * sizeof(float));
  std::memcpy(&next_obs_[next_ * obs_dim_], next_obs.data(), obs_dim_ * sizeof(float));
  std::memcpy(&actions_[next_ * act_dim_], action.data(), act_dim_ * sizeof(float));
  rewards_[next_] = reward;
  terminated_[next_] = terminated ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::gather(std::span<const std::size_t> indices, float* obs, float* actions,
                          float* rewards, float* next_obs, float* terminated) const {
  for (std::size_t k = 0; k < indices.size(); ++k) {
    std::size_t i = indices[k];
    std::memcpy(obs + k * obs_dim_, &obs_[i * obs_dim_], obs_dim_ * sizeof(float));
    std::memcpy(next_obs + k * obs_dim_, &next_obs_[i * obs_dim_], obs_dim_ * sizeof(float));
    std::memcpy(actions + k * act_dim_, &actions_[i * act_dim_], act_dim_ * sizeof(float));
    rewards[k] = rewards_[i];
    terminated[k] = terminated_[i];
  }
}

namespace {

struct File {
  std::FILE* f;
  explicit File(const std::string& path, const char* mode) : f(std::fopen(path.c_str(), mode)) {
    if (!f) throw std::runtime_error("cannot open " + path);
  }
  ~File() { if (f) std::fclose(f); }
  void write(const void* p, std::size_t n, const std::string& path) {
    if (std::fwrite(p, 1, n, f) != n) throw std::runtime_error("cannot write " + path + " (disk full?)");
  }
  void read(void* p, std::size_t n, const std::string& path) {
    if (std::fread(p, 1, n, f) != n) throw std::runtime_error(path + " is truncated");
  }
};

}  // namespace

void ReplayBuffer::save(const std::string& path) const {
  File out(path, "wb");
  uint64_t header[5] = {capacity_, obs_dim_, act_dim_, next_, size_};
  out.write(header, sizeof header, path);
  out.write(obs_.data(), obs_.size() * sizeof(float), path);
  out.write(actions_.data(), actions_.size() * sizeof(float), path);
  out.write(rewards_.data(), rewards_.size() * sizeof(float), path);
  out.write(next_obs_.data(), next_obs_.size() * sizeof(float), path);
  out.write(terminated_.data(), terminated_.size() * sizeof(float), path);
  if (std::fflush(out.f) != 0) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

void ReplayBuffer::load(const std::string& path) {
  File in(path, "rb");
  uint64_t header[5];
  in.read(header, sizeof header, path);
  if (header[0] != capacity_ || header[1] != obs_dim_ || header[2] != act_dim_ ||
      header[3] >= capacity_ || header[4] > capacity_) {
    throw std::runtime_error(path + " holds a replay buffer of another shape");
  }
  next_ = header[3];
  size_ = header[4];
  in.read(obs_.data(), obs_.size() * sizeof(float), path);
  in.read(actions_.data(), actions_.size() * sizeof(float), path);
  in.read(rewards_.data(), rewards_.size() * sizeof(float), path);
  in.read(next_obs_.data(), next_obs_.size() * sizeof(float), path);
  in.read(terminated_.data(), terminated_.size() * sizeof(float), path);
}

}  // namespace rv::rl
