#include "envs/mujoco/model.h"

#include <fmt/format.h>

#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "compiler/support/embedded_file.h"

namespace rv::envs {
std::span<const EmbeddedFile> embedded_models();  // generated from envs/*/<name>.xml
}

namespace rv::envs::mj {

ModelPtr load_xml(std::string_view name, std::string_view xml) {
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

std::string_view embedded_model(std::string_view env) {
  for (const EmbeddedFile& f : embedded_models()) {
    if (f.name == env) return f.text;
  }
  throw std::invalid_argument(fmt::format("no MuJoCo model for environment `{}`", env));
}

const mjModel& shared_model(std::string_view env) {
  static std::mutex mutex;
  static std::map<std::string, ModelPtr, std::less<>> models;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = models.find(env);
  if (it == models.end()) {
    it = models.emplace(std::string(env), load_xml(env, embedded_model(env))).first;
  }
  return *it->second;
}

ModelPtr copy_model(const mjModel& m) {
  return ModelPtr(mj_copyModel(nullptr, &m));
}

}  // namespace rv::envs::mj
