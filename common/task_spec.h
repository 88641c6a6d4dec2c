// The task seam, settings side: what the model, the codecs and the range
// checks know of a task. A task kind registers its name, its settings
// struct (with the schema's defaults), their range check and their codec
// from its own file pair under common/tasks/; the runtime side, the scene
// and the score, registers under the same name in worker/sim/task.h.
// Nothing else names a task: a config holds a TaskChoice, the kind's name
// and its settings, and docs/tasks.md describes each.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/kind_choice.h"

namespace google::protobuf {
class Message;
}

namespace molecube {

struct TaskSeam;
// The task of a config and its settings: TaskChoice::Of(PushSpec{}).
using TaskChoice = KindChoice<TaskSeam>;

// What a task kind registers (RegisterTaskKind) beside its runtime.
struct TaskKind {
  // As a config names it (task.type), upper case: "PUSH". Its settings, if
  // any, are the field of molecube.v1.TaskSpec of this name in lower case.
  std::string name;
  // The settings as the schema's defaults.
  TaskChoice (*defaults)() = nullptr;
  // "" when the settings are in range, else the first field that is not,
  // named as the config spells it ("task.push.box_mass_kg = -1 is outside
  // (0, 1000]"). Null: nothing to check.
  std::string (*error)(const TaskChoice& task) = nullptr;
  // Whether the task's trials differ from each other with no perturbation
  // of the physics (TARGET's bearings do). Null: they do not.
  bool (*trials_differ)(const TaskChoice& task) = nullptr;
  // Whether the task means nothing without connectors (SimConfig::
  // connectors.enabled): ASSEMBLE's creatures must be able to weld.
  bool needs_connectors = false;
  // For a task whose scene holds several creatures (Task::SceneGenomes):
  // "" when its settings and this many partners (SimConfig::partners) make
  // a scene it can stand, else why not, naming the fields. Null: the scene
  // is the genome under test alone, and partners are refused.
  std::string (*scene_error)(const TaskChoice& task, int partners) = nullptr;
  // The settings from their message (the TaskSpec field of the kind's
  // name), and into it. Null for a task without settings.
  TaskChoice (*from_proto)(const google::protobuf::Message& settings) = nullptr;
  void (*to_proto)(const TaskChoice& task, google::protobuf::Message* settings) = nullptr;
};

// Adds a task kind; returns true, for a registrar at namespace scope:
//   const bool kRegistered = RegisterTaskKind({...});
// Its file is linked whole (common/CMakeLists.txt), so the registrar runs
// before main in every program. Not thread-safe: before main, or in a test
// before any thread uses the registry.
bool RegisterTaskKind(const TaskKind& kind);
// The registered kind of this name, or nullptr.
const TaskKind* FindTaskKind(std::string_view name);
// Every registered kind's name, sorted: "LOCOMOTION, PUSH, ...".
std::vector<std::string> TaskKindNames();

// The default task: LOCOMOTION.
TaskChoice DefaultTask();
// The task of this name with its default settings; an unregistered name
// gives a choice of that name with no settings, which TaskSpecError refuses.
TaskChoice TaskOfName(std::string_view name);

// "" when the task is registered and its settings are in range, else why
// not, naming the field.
std::string TaskSpecError(const TaskChoice& task);
// Whether the task's trials differ without a perturbation (TaskKind).
bool TaskTrialsDiffer(const TaskChoice& task);
// "" when the task's scene can hold the config's partners (TaskKind::
// scene_error), else why not, naming the fields.
std::string TaskSceneError(const TaskChoice& task, int partners);
// Whether the task's kind needs connectors (TaskKind::needs_connectors).
bool TaskNeedsConnectors(const TaskChoice& task);

}  // namespace molecube
