#include "worker/sim/task.h"

#include "common/check.h"
#include "common/kind_registry.h"

namespace molecube::sim {

namespace {

struct TaskRuntime {
  std::string name;
  TaskFactory factory;
};
using Registry = KindRegistry<TaskRuntime>;

}  // namespace

std::unique_ptr<Task> MakeTask(const SimConfig& config, int trial) {
  const TaskRuntime* runtime = Registry::Find(config.task.kind());
  MOLECUBE_CHECK(runtime != nullptr, "no runtime is registered for task {}", config.task.kind());
  return runtime->factory(config, trial);
}

bool RegisterTask(const std::string& name, TaskFactory factory) {
  return Registry::Register({name, std::move(factory)});
}

}  // namespace molecube::sim
