#include "common/task_spec.h"

#include <fmt/format.h>

#include "common/check.h"
#include "common/kind_registry.h"
#include "common/tasks/locomotion_spec.h"

namespace molecube {

namespace {
using Registry = KindRegistry<TaskKind>;
}  // namespace

bool RegisterTaskKind(const TaskKind& kind) {
  MOLECUBE_CHECK(!kind.name.empty() && kind.defaults != nullptr,
                 "a task kind needs a name and its defaults");
  return Registry::Register(kind);
}

const TaskKind* FindTaskKind(std::string_view name) {
  return Registry::Find(name);
}

std::vector<std::string> TaskKindNames() {
  return Registry::Names();
}

TaskChoice DefaultTask() {
  return TaskChoice::Of(LocomotionSpec{});
}

TaskChoice TaskOfName(std::string_view name) {
  if (const TaskKind* kind = FindTaskKind(name))
    return kind->defaults();
  return TaskChoice::Unregistered(std::string(name));
}

std::string TaskSpecError(const TaskChoice& task) {
  const TaskKind* kind = FindTaskKind(task.kind());
  if (kind == nullptr) {
    return fmt::format("task.type = \"{}\" is not a registered task ({})", task.kind(),
                       fmt::join(TaskKindNames(), ", "));
  }
  return kind->error != nullptr ? kind->error(task) : "";
}

bool TaskTrialsDiffer(const TaskChoice& task) {
  const TaskKind* kind = FindTaskKind(task.kind());
  return kind != nullptr && kind->trials_differ != nullptr && kind->trials_differ(task);
}

std::string TaskSceneError(const TaskChoice& task, int partners) {
  const TaskKind* kind = FindTaskKind(task.kind());
  if (kind == nullptr)
    return "";  // TaskSpecError names it
  if (kind->scene_error != nullptr)
    return kind->scene_error(task, partners);
  if (partners == 0)
    return "";
  std::vector<std::string> several;
  for (const std::string& name : TaskKindNames()) {
    if (FindTaskKind(name)->scene_error != nullptr)
      several.push_back(name);
  }
  return fmt::format(
      "partners: {} genomes are given, but task.type = \"{}\" stands one creature, the genome "
      "under test; partners need a task whose scene holds several ({})",
      partners, task.kind(), fmt::join(several, ", "));
}

bool TaskNeedsConnectors(const TaskChoice& task) {
  const TaskKind* kind = FindTaskKind(task.kind());
  return kind != nullptr && kind->needs_connectors;
}

}  // namespace molecube
