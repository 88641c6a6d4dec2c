#include "worker/sim/task.h"

#include <map>

#include "common/check.h"

namespace molecube::sim {

namespace {

std::map<std::string, TaskFactory, std::less<>>& Registry() {
  static std::map<std::string, TaskFactory, std::less<>> registry;
  return registry;
}

}  // namespace

std::unique_ptr<Task> MakeTask(const SimConfig& config, int trial) {
  const auto it = Registry().find(config.task.kind());
  MOLECUBE_CHECK(it != Registry().end(), "no runtime is registered for task {}",
                 config.task.kind());
  return it->second(config, trial);
}

bool RegisterTask(const std::string& name, TaskFactory factory) {
  Registry()[name] = std::move(factory);
  return true;
}

}  // namespace molecube::sim
