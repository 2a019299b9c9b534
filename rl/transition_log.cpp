#include "rl/transition_log.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace rv::rl {

namespace {

constexpr char kMagic[8] = {'R', 'V', 'T', 'R', 'A', 'N', 'S', '1'};
constexpr uint64_t kVersion = 1;

template <class T>
void append(std::vector<T>& to, std::span<const T> from) {
  to.insert(to.end(), from.begin(), from.end());
}

template <class T>
void overwrite(std::vector<T>& to, std::size_t at, std::span<const T> from) {
  std::copy(from.begin(), from.end(), to.begin() + static_cast<std::ptrdiff_t>(at * from.size()));
}

class File {
 public:
  File(const std::string& path, const char* mode) : path_(path), f_(std::fopen(path.c_str(), mode)) {
    if (!f_) throw std::runtime_error("cannot open " + path);
  }
  ~File() { if (f_) std::fclose(f_); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  void write(const void* p, std::size_t n) {
    if (n && std::fwrite(p, 1, n, f_) != n) throw std::runtime_error("cannot write " + path_ + " (disk full?)");
  }
  void read(void* p, std::size_t n) {
    if (n && std::fread(p, 1, n, f_) != n) throw std::runtime_error(path_ + " is truncated");
  }
  uint64_t read_u64() {
    uint64_t v = 0;
    read(&v, sizeof v);
    return v;
  }
  void close() {
    bool ok = std::fflush(f_) == 0;
    ok = std::fclose(f_) == 0 && ok;
    f_ = nullptr;
    if (!ok) throw std::runtime_error("cannot write " + path_ + " (disk full?)");
  }
  bool at_end() { return std::fgetc(f_) == EOF; }

 private:
  std::string path_;
  std::FILE* f_;
};

// Column `k` of every transition, oldest first, gathered for writing.
template <class T, class Get>
std::vector<T> column(const TransitionLog& log, std::size_t width, Get get) {
  std::vector<T> out;
  out.reserve(log.size() * width);
  for (std::size_t k = 0; k < log.size(); ++k) append(out, get(k));
  return out;
}

}  // namespace

TransitionLog::TransitionLog(std::size_t capacity, std::size_t obs_dim, std::size_t act_dim, std::size_t slots)
    : capacity_(capacity), obs_dim_(obs_dim), act_dim_(act_dim), slots_(slots) {
  if (capacity == 0) throw std::invalid_argument("a transition log needs room for one transition");
}

std::size_t TransitionLog::bytes_per_transition(std::size_t obs_dim, std::size_t act_dim, std::size_t slots) {
  return 2 * obs_dim * sizeof(float) + act_dim * sizeof(double) + 1 + slots * sizeof(double);
}

void TransitionLog::add(std::span<const float> obs, std::span<const double> action, std::span<const float> next_obs,
                        bool terminated, std::span<const double> slots) {
  if (obs.size() != obs_dim_ || next_obs.size() != obs_dim_ || action.size() != act_dim_ || slots.size() != slots_) {
    throw std::invalid_argument("transition log: transition of the wrong shape");
  }
  if (size_ < capacity_) {
    append(obs_, obs);
    append(actions_, action);
    append(next_obs_, next_obs);
    terminated_.push_back(terminated ? 1 : 0);
    append(slots_data_, slots);
    ++size_;
    next_ = size_ % capacity_;
    return;
  }
  overwrite(obs_, next_, obs);
  overwrite(actions_, next_, action);
  overwrite(next_obs_, next_, next_obs);
  terminated_[next_] = terminated ? 1 : 0;
  overwrite(slots_data_, next_, slots);
  next_ = (next_ + 1) % capacity_;
}

void TransitionLog::save(const std::string& path, const std::string& task) const {
  std::string tmp = path + ".tmp";
  {
    File out(tmp, "wb");
    out.write(kMagic, sizeof kMagic);
    uint64_t header[] = {kVersion, task.size()};
    out.write(header, sizeof header);
    out.write(task.data(), task.size());
    uint64_t dims[] = {obs_dim_, act_dim_, slots_, size_};
    out.write(dims, sizeof dims);
    auto write_all = [&](const auto& v) { out.write(v.data(), v.size() * sizeof(v[0])); };
    write_all(column<float>(*this, obs_dim_, [&](std::size_t k) { return obs(k); }));
    write_all(column<double>(*this, act_dim_, [&](std::size_t k) { return action(k); }));
    write_all(column<float>(*this, obs_dim_, [&](std::size_t k) { return next_obs(k); }));
    std::vector<uint8_t> done(size_);
    for (std::size_t k = 0; k < size_; ++k) done[k] = terminated(k) ? 1 : 0;
    write_all(done);
    write_all(column<double>(*this, slots_, [&](std::size_t k) { return slots(k); }));
    out.close();
  }
  std::filesystem::rename(tmp, path);
}

TransitionLog TransitionLog::load(const std::string& path, std::string& task) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + " does not exist");
  File in(path, "rb");
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) throw std::runtime_error(path + " is not a transition log");
  uint64_t version = in.read_u64();
  if (version != kVersion) {
    throw std::runtime_error(path + " is a transition log of version " + std::to_string(version) +
                             "; this revolvec reads version " + std::to_string(kVersion));
  }
  uint64_t task_len = in.read_u64();
  if (task_len > 4096) throw std::runtime_error(path + " is not a transition log (task name too long)");
  task.assign(task_len, '\0');
  in.read(task.data(), task_len);
  uint64_t obs = in.read_u64(), act = in.read_u64(), slots = in.read_u64(), count = in.read_u64();
  uint64_t expected = count * bytes_per_transition(obs, act, slots);
  uint64_t rest = std::filesystem::file_size(path) - (sizeof kMagic + 6 * sizeof(uint64_t) + task_len);
  if (obs > (1u << 20) || act > (1u << 20) || slots > (1u << 24) || rest != expected) {
    throw std::runtime_error(path + " is truncated or damaged (" + std::to_string(rest) + " bytes of transitions, " +
                             std::to_string(expected) + " expected)");
  }
  TransitionLog log(std::max<uint64_t>(count, 1), obs, act, slots);
  auto read_all = [&](auto& v, std::size_t n) {
    v.resize(n);
    in.read(v.data(), n * sizeof(v[0]));
  };
  read_all(log.obs_, count * obs);
  read_all(log.actions_, count * act);
  read_all(log.next_obs_, count * obs);
  read_all(log.terminated_, count);
  read_all(log.slots_data_, count * slots);
  log.size_ = count;
  log.next_ = 0;
  return log;
}

TransitionLog merge_logs(const std::vector<TransitionLog>& parents, std::size_t capacity) {
  if (parents.empty()) throw std::invalid_argument("merge_logs: no parents");
  const TransitionLog& first = parents.front();
  for (const TransitionLog& p : parents) {
    if (p.obs_dim() != first.obs_dim() || p.act_dim() != first.act_dim() || p.slot_count() != first.slot_count()) {
      throw std::runtime_error("the parents' transition logs have different shapes");
    }
  }
  std::vector<std::size_t> take(parents.size(), 0);
  std::size_t room = capacity;
  for (bool more = true; more && room > 0;) {  // one transition each per round, newest first
    more = false;
    for (std::size_t p = 0; p < parents.size() && room > 0; ++p) {
      if (take[p] < parents[p].size()) ++take[p], --room, more = true;
    }
  }
  TransitionLog out(std::max<std::size_t>(capacity, 1), first.obs_dim(), first.act_dim(), first.slot_count());
  std::size_t longest = *std::max_element(take.begin(), take.end());
  for (std::size_t r = 0; r < longest; ++r) {  // interleaved, oldest first
    for (std::size_t p = 0; p < parents.size(); ++p) {
      if (r + take[p] < longest) continue;  // aligns every parent's newest with the end
      const TransitionLog& log = parents[p];
      std::size_t k = log.size() - take[p] + (r - (longest - take[p]));
      out.add(log.obs(k), log.action(k), log.next_obs(k), log.terminated(k), log.slots(k));
    }
  }
  return out;
}

}  // namespace rv::rl
