#include "common/tasks/assemble_spec.h"

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "common/range_check.h"
#include "common/task_spec.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {
namespace {

// The most creatures a scene holds: copies and partners.
constexpr int kMaxCreatures = 8;

std::string Error(const TaskChoice& task) {
  const AssembleSpec& a = task.Get<AssembleSpec>();
  return FirstError({
      OutOfRange("task.assemble.copies", a.copies, 1, kMaxCreatures),
      OutOfRange("task.assemble.gap_modules", a.gap_modules, 0, 20),
      OutOfRange("task.assemble.weld_weight", a.weld_weight, 1, 1000),
      OutOfRange("task.assemble.hold_weight", a.hold_weight, 0, 1000),
  });
}

// Copies of the genome under test, then the partners: two at least, to
// assemble anything.
std::string SceneError(const TaskChoice& task, int partners) {
  const int copies = task.Get<AssembleSpec>().copies;
  if (copies + partners >= 2 && copies + partners <= kMaxCreatures)
    return "";
  return fmt::format(
      "task.assemble.copies = {} and {} partners make a scene of {} creatures, outside [2, {}]: "
      "ASSEMBLE stands the copies of the genome under test, then the partners",
      copies, partners, copies + partners, kMaxCreatures);
}

TaskChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::AssembleSpec&>(message);
  AssembleSpec a;
  // Clamped into int's range; Error names a count out of [1, 8].
  a.copies = static_cast<int>(std::min<uint32_t>(m.copies(), 1000));
  a.gap_modules = m.gap_modules();
  a.weld_weight = m.weld_weight();
  a.hold_weight = m.hold_weight();
  return TaskChoice::Of(a);
}

void ToProto(const TaskChoice& task, google::protobuf::Message* message) {
  const AssembleSpec& a = task.Get<AssembleSpec>();
  auto* m = static_cast<v1::AssembleSpec*>(message);
  m->set_copies(static_cast<uint32_t>(a.copies));
  m->set_gap_modules(a.gap_modules);
  m->set_weld_weight(a.weld_weight);
  m->set_hold_weight(a.hold_weight);
}

const bool kRegistered = RegisterTaskKind({
    .name = AssembleSpec::kKind,
    .defaults =
        [] {
          return TaskChoice::Of(AssembleSpec{});
        },
    .error = Error,
    .needs_connectors = true,
    .scene_error = SceneError,
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
