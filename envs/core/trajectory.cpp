#include "envs/core/trajectory.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rv::envs {

namespace {

constexpr char kMagic[8] = {'R', 'V', 'T', 'R', 'A', 'J', 0, 0};

uint8_t flag_bits(StepResult r) { return static_cast<uint8_t>((r.terminated ? 1 : 0) | (r.truncated ? 2 : 0)); }

template <typename T>
void put(std::string& out, const T* data, std::size_t n) {
  out.append(reinterpret_cast<const char*>(data), n * sizeof(T));
}

// Reads from an in-memory file with bounds checks.
struct Reader {
  const std::string& bytes;
  const std::string& path;
  std::size_t pos = 0;
  template <typename T>
  void get(T* data, std::size_t n) {
    std::size_t size = n * sizeof(T);
    if (bytes.size() - pos < size) {
      throw std::runtime_error(fmt::format("{}: trajectory file is truncated at byte {}", path, pos));
    }
    std::memcpy(data, bytes.data() + pos, size);
    pos += size;
  }
};

}  // namespace

std::span<const double> Trajectory::action(std::size_t r) const {
  return std::span<const double>(actions).subspan(r * action_size, action_size);
}

std::span<const double> Trajectory::variables_at(std::size_t r) const {
  return std::span<const double>(variables).subspan(r * variable_count, variable_count);
}

std::vector<double> Trajectory::state_at(std::size_t r) const {
  auto begin = states.begin() + static_cast<std::ptrdiff_t>(r * state_size);
  return std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(state_size));
}

StepResult Trajectory::result(std::size_t r) const {
  return {(flags[r] & 1) != 0, (flags[r] & 2) != 0};
}

Trajectory Trajectory::begin(const Env& e, uint64_t seed, uint64_t total_steps_before_reset) {
  Trajectory t;
  t.env = std::string(e.name());
  t.task_folder = e.spec().folder;
  t.seed = seed;
  t.total_steps = total_steps_before_reset;
  t.action_size = e.action_space().action_size();
  t.variable_count = e.variable_count();
  t.state_size = e.state().size();
  t.scene.assign(e.scene().begin(), e.scene().end());
  std::vector<double> none(t.action_size, 0.0);
  t.record(e, none, {});
  return t;
}

void Trajectory::record(const Env& e, std::span<const double> action, StepResult result) {
  if (action.size() != action_size || e.state().size() != state_size) {
    throw std::invalid_argument(fmt::format("{}: record() sizes differ from the trajectory's", e.name()));
  }
  actions.insert(actions.end(), action.begin(), action.end());
  rewards.push_back(e.reward());
  flags.push_back(flag_bits(result));
  variables.insert(variables.end(), e.variables().begin(), e.variables().end());
  for (double s : e.state()) states.push_back(static_cast<float>(s));
}

void save_trajectory(const Trajectory& t, const std::string& path) {
  nlohmann::json h = {{"env", t.env},
                      {"task_folder", t.task_folder},
                      {"seed", t.seed},
                      {"total_steps", t.total_steps},
                      {"action_size", t.action_size},
                      {"variable_count", t.variable_count},
                      {"state_size", t.state_size},
                      {"records", t.records()},
                      {"scene", t.scene}};
  std::string header = h.dump();
  std::string out(kMagic, sizeof kMagic);
  uint32_t version = Trajectory::kVersion, length = static_cast<uint32_t>(header.size());
  put(out, &version, 1);
  put(out, &length, 1);
  out += header;
  for (std::size_t r = 0; r < t.records(); ++r) {
    put(out, t.actions.data() + r * t.action_size, t.action_size);
    put(out, &t.rewards[r], 1);
    put(out, &t.flags[r], 1);
    put(out, t.variables.data() + r * t.variable_count, t.variable_count);
    put(out, t.states.data() + r * t.state_size, t.state_size);
  }
  std::ofstream f(path, std::ios::binary);
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write the trajectory file", path));
}

Trajectory load_trajectory(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open the trajectory file", path));
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Reader in{bytes, path};
  char magic[8];
  in.get(magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) throw std::runtime_error(fmt::format("{}: not a revolvec trajectory file", path));
  uint32_t version, length;
  in.get(&version, 1);
  in.get(&length, 1);
  if (version != Trajectory::kVersion) {
    throw std::runtime_error(fmt::format("{}: trajectory format version {} (this build reads {})", path,
                                         version, Trajectory::kVersion));
  }
  std::string header(length, '\0');
  in.get(header.data(), length);
  Trajectory t;
  std::size_t records = 0;
  try {
    nlohmann::json h = nlohmann::json::parse(header);
    t.env = h.at("env").get<std::string>();
    t.task_folder = h.value("task_folder", std::string());
    t.seed = h.at("seed").get<uint64_t>();
    t.total_steps = h.at("total_steps").get<uint64_t>();
    t.action_size = h.at("action_size").get<std::size_t>();
    t.variable_count = h.at("variable_count").get<std::size_t>();
    t.state_size = h.at("state_size").get<std::size_t>();
    records = h.at("records").get<std::size_t>();
    t.scene = h.at("scene").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: malformed trajectory header: {}", path, e.what()));
  }
  std::size_t record_bytes = 8 * (t.action_size + 1 + t.variable_count) + 1 + 4 * t.state_size;
  if (records > (bytes.size() - in.pos) / std::max<std::size_t>(record_bytes, 1) + 1) {
    throw std::runtime_error(fmt::format("{}: trajectory file is truncated ({} records announced)", path, records));
  }
  t.actions.resize(records * t.action_size);
  t.rewards.resize(records);
  t.flags.resize(records);
  t.variables.resize(records * t.variable_count);
  t.states.resize(records * t.state_size);
  for (std::size_t r = 0; r < records; ++r) {
    in.get(t.actions.data() + r * t.action_size, t.action_size);
    in.get(&t.rewards[r], 1);
    in.get(&t.flags[r], 1);
    in.get(t.variables.data() + r * t.variable_count, t.variable_count);
    in.get(t.states.data() + r * t.state_size, t.state_size);
  }
  if (in.pos != bytes.size()) throw std::runtime_error(fmt::format("{}: trailing bytes after the last record", path));
  return t;
}

long replay_mismatch(const Trajectory& t, Env& fresh) {
  Env* env = &fresh;
  env->set_total_steps(t.total_steps);
  env->reset(t.seed);
  auto same = [&](std::size_t r) {
    auto v = t.variables_at(r);
    return env->variables().size() == v.size() &&
           std::memcmp(env->variables().data(), v.data(), v.size() * sizeof(double)) == 0;
  };
  if (!same(0)) return 0;
  for (std::size_t r = 1; r < t.records(); ++r) {
    StepResult result = env->step(t.action(r));
    double reward = env->reward();
    bool reward_same = std::memcmp(&reward, &t.rewards[r], sizeof reward) == 0;
    if (!same(r) || flag_bits(result) != t.flags[r] || !reward_same) return static_cast<long>(r);
  }
  return -1;
}

}  // namespace rv::envs
