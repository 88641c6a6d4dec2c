#include "common/task_spec.h"

#include <map>

#include <fmt/format.h>

#include "common/check.h"
#include "common/tasks/locomotion_spec.h"

namespace molecube {

namespace {

// By name, so that every listing is in one order whatever the order the
// registrars ran in.
std::map<std::string, TaskKind, std::less<>>& Registry() {
  static std::map<std::string, TaskKind, std::less<>> registry;
  return registry;
}

}  // namespace

bool RegisterTaskKind(const TaskKind& kind) {
  MOLECUBE_CHECK(!kind.name.empty() && kind.defaults != nullptr,
                 "a task kind needs a name and its defaults");
  Registry()[kind.name] = kind;
  return true;
}

const TaskKind* FindTaskKind(std::string_view name) {
  const auto it = Registry().find(name);
  return it == Registry().end() ? nullptr : &it->second;
}

std::vector<std::string> TaskKindNames() {
  std::vector<std::string> names;
  for (const auto& [name, kind] : Registry())
    names.push_back(name);
  return names;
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

}  // namespace molecube
