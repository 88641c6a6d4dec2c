#include "common/tasks/push_spec.h"

#include "common/range_check.h"
#include "common/task_spec.h"
#include "common/tasks/stage_codec.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {
namespace {

std::string Error(const TaskChoice& task) {
  const PushSpec& p = task.Get<PushSpec>();
  return FirstError({
      Positive("task.push.box_width_modules", p.box_width_modules, 20),
      Positive("task.push.box_depth_modules", p.box_depth_modules, 20),
      Positive("task.push.box_height_modules", p.box_height_modules, 20),
      Positive("task.push.box_mass_kg", p.box_mass_kg, 1000),
      OutOfRange("task.push.box_friction", p.box_friction, 0, 10),
      OutOfRange("task.push.gap_modules", p.gap_modules, 0, 100),
      StagesError("task.push", PushSpec::kKind, p.stages, {kReachBox, kPushBox}),
  });
}

TaskChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::PushSpec&>(message);
  PushSpec p;
  p.box_width_modules = m.box_width_modules();
  p.box_depth_modules = m.box_depth_modules();
  p.box_height_modules = m.box_height_modules();
  p.box_mass_kg = m.box_mass_kg();
  p.box_friction = m.box_friction();
  p.gap_modules = m.gap_modules();
  p.stages = StagesFromProto(m.stages());
  return TaskChoice::Of(p);
}

void ToProto(const TaskChoice& task, google::protobuf::Message* message) {
  const PushSpec& p = task.Get<PushSpec>();
  auto* m = static_cast<v1::PushSpec*>(message);
  m->set_box_width_modules(p.box_width_modules);
  m->set_box_depth_modules(p.box_depth_modules);
  m->set_box_height_modules(p.box_height_modules);
  m->set_box_mass_kg(p.box_mass_kg);
  m->set_box_friction(p.box_friction);
  m->set_gap_modules(p.gap_modules);
  StagesToProto(p.stages, m->mutable_stages());
}

const bool kRegistered = RegisterTaskKind({
    .name = PushSpec::kKind,
    .defaults =
        [] {
          return TaskChoice::Of(PushSpec{});
        },
    .error = Error,
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
