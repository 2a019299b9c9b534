#include "envs/mujoco/model.h"

#include <fmt/format.h>

#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace rv::envs::mj {

namespace {

// MuJoCo's default error handler prints, waits for Enter and exits the
// process; a tool must report and go on instead.
[[noreturn]] void throw_error(const char* message) { throw std::runtime_error(std::string("MuJoCo: ") + message); }

void install_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_error = throw_error; });
}

}  // namespace

ModelPtr load_xml(std::string_view name, std::string_view xml) {
  install_error_handler();
  if (xml.empty()) throw std::runtime_error(fmt::format("{}: the model file is empty", name));
  auto vfs = std::make_unique<mjVFS>();  // 2 MB: never on the stack
  mj_defaultVFS(vfs.get());
  std::string file = std::string(name) + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error(fmt::format("{}: cannot create the model file in MuJoCo's VFS", file));
  }
  int index = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(fmt::format("{}: MuJoCo cannot compile the model: {}", file, error));
  return ModelPtr(m);
}

ModelPtr load_file(const std::string& path) {
  install_error_handler();
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) throw std::runtime_error(fmt::format("{}: MuJoCo cannot compile the model: {}", path, error));
  return ModelPtr(m);
}

const mjModel& shared_model(const TaskSpec& task) {
  static std::mutex mutex;
  static std::map<std::string, ModelPtr, std::less<>> models;
  std::string key = task.folder + "/" + task.task.name;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = models.find(key);
  if (it == models.end()) {
    if (task.mujoco.model.empty()) throw std::runtime_error(task.task.name + ": the task names no mujoco.model");
    ModelPtr m = task.folder.empty() ? load_xml(task.task.name, task.model_xml)
                                     : load_file(task.folder + "/" + task.mujoco.model);
    it = models.emplace(key, std::move(m)).first;
  }
  return *it->second;
}

ModelPtr copy_model(const mjModel& m) {
  return ModelPtr(mj_copyModel(nullptr, &m));
}

}  // namespace rv::envs::mj
