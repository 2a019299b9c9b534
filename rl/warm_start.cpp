#include "rl/warm_start.h"

#include <filesystem>
#include <stdexcept>

namespace rv::rl {

namespace {

std::string shape_text(std::size_t obs, std::size_t act, std::size_t slots) {
  return std::to_string(obs) + " observations, " + std::to_string(act) + " actions, " + std::to_string(slots) +
         " variable slots";
}

TransitionLog parent_log(const std::string& dir, const LogShape& shape) {
  std::string path = (std::filesystem::path(dir) / kTransitionsFile).string();
  std::string task;
  TransitionLog log;
  try {
    log = TransitionLog::load(path, task);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot warm-start from " + dir + ": " + e.what());
  }
  if (task != shape.task) {
    throw std::runtime_error("cannot warm-start from " + dir + ": its transitions are of task `" + task +
                             "`, this training's is `" + shape.task + "`");
  }
  if (log.obs_dim() != shape.obs_dim || log.act_dim() != shape.act_dim || log.slot_count() != shape.slots) {
    throw std::runtime_error("cannot warm-start from " + dir + ": its transitions have " +
                             shape_text(log.obs_dim(), log.act_dim(), log.slot_count()) + ", this training has " +
                             shape_text(shape.obs_dim, shape.act_dim, shape.slots));
  }
  return log;
}

}  // namespace

TransitionLog inherited_transitions(const std::vector<std::string>& parents, const LogShape& shape,
                                    std::size_t capacity) {
  if (parents.empty()) throw std::runtime_error("a warm start needs a parent (--warm-from DIR)");
  std::vector<TransitionLog> logs;
  for (const std::string& dir : parents) logs.push_back(parent_log(dir, shape));
  return merge_logs(logs, capacity);
}

}  // namespace rv::rl
