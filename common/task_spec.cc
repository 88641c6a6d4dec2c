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

bool TaskNeedsConnectors(const TaskChoice& task) {
  const TaskKind* kind = FindTaskKind(task.kind());
  return kind != nullptr && kind->needs_connectors;
}

}  // namespace molecube
