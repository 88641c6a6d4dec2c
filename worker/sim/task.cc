#include "worker/sim/task.h"

#include <map>

#include "common/check.h"
#include "worker/sim/tasks/locomotion_task.h"
#include "worker/sim/tasks/push_task.h"
#include "worker/sim/tasks/target_task.h"
#include "worker/sim/tasks/terrain_task.h"

namespace molecube::sim {

namespace {

// The registry. A new task adds its line here.
std::map<TaskType, TaskFactory>& Registry() {
  static std::map<TaskType, TaskFactory> registry{
      {TaskType::kLocomotion, MakeLocomotionTask},
      {TaskType::kPush, MakePushTask},
      {TaskType::kTarget, MakeTargetTask},
      {TaskType::kTerrain, MakeTerrainTask},
  };
  return registry;
}

}  // namespace

std::unique_ptr<Task> MakeTask(const SimConfig& config, int trial) {
  const auto it = Registry().find(config.task.type);
  MOLECUBE_CHECK(it != Registry().end(), "no task registered for task type {}",
                 static_cast<int>(config.task.type));
  return it->second(config, trial);
}

void RegisterTask(TaskType type, TaskFactory factory) {
  Registry()[type] = std::move(factory);
}

}  // namespace molecube::sim
