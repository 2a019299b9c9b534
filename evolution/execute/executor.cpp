#include "evolution/execute/executor.h"

#include <fmt/format.h>

#include <filesystem>

#include "evolution/execute/local_executor.h"
#include "evolution/execute/slurm_executor.h"

namespace rv::evo {

std::vector<std::string> render_command(const std::vector<std::string>& command,
                                        const CommandValues& v) {
  const std::pair<std::string_view, std::string> subst[] = {
      {"{revolvec}", v.revolvec}, {"{program}", v.program}, {"{task}", v.task}, {"{env}", v.task},
      {"{steps}", std::to_string(v.steps)}, {"{seed}", std::to_string(v.seed)},
      {"{out}", v.out}, {"{threads}", std::to_string(v.threads)},
      {"{individual}", std::to_string(v.individual)}};
  std::vector<std::string> out;
  for (std::string arg : command) {
    if (arg == "{warm_start}") {
      out.insert(out.end(), v.warm_start.begin(), v.warm_start.end());
      continue;
    }
    for (const auto& [key, value] : subst) {
      for (std::size_t at = arg.find(key); at != std::string::npos; at = arg.find(key, at + value.size())) {
        arg.replace(at, key.size(), value);
      }
    }
    out.push_back(std::move(arg));
  }
  return out;
}

std::unique_ptr<Executor> make_executor(const RunConfig& c, const std::string& run_dir,
                                        const std::string& revolvec) {
  if (c.executor.kind == "local") return std::make_unique<LocalExecutor>(c.training.slots);
  if (c.executor.kind == "slurm") {
    std::string dir = std::filesystem::absolute(run_dir).lexically_normal().string();
    return std::make_unique<SlurmExecutor>(SlurmSettings{c.executor, c.training.threads, c.training.timeout_seconds,
                                                         dir, c.run.name, revolvec});
  }
  throw std::invalid_argument(fmt::format("unknown executor `{}`", c.executor.kind));
}

}  // namespace rv::evo
