#include "common/tasks/target_spec.h"

#include <iterator>

#include <fmt/format.h>

#include "common/range_check.h"
#include "common/task_spec.h"
#include "common/tasks/stage_codec.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {

double TargetSpec::BearingDeg(int trial) const {
  if (bearings_deg.empty())
    return kDefaultBearingsDeg[static_cast<size_t>(trial) % std::size(kDefaultBearingsDeg)];
  return bearings_deg[static_cast<size_t>(trial) % bearings_deg.size()];
}

namespace {

std::string Error(const TaskChoice& task) {
  const TargetSpec& t = task.Get<TargetSpec>();
  if (std::string error = Positive("task.target.distance_modules", t.distance_modules, 1000);
      !error.empty())
    return error;
  if (t.bearings_deg.size() > 16)
    return fmt::format("task.target.bearings_deg has {} bearings, at most 16",
                       t.bearings_deg.size());
  for (size_t i = 0; i < t.bearings_deg.size(); ++i) {
    const std::string name = fmt::format("task.target.bearings_deg[{}]", i);
    if (std::string error = OutOfRange(name.c_str(), t.bearings_deg[i], -180, 180); !error.empty())
      return error;
  }
  return StagesError("task.target", TargetSpec::kKind, t.stages, {kReachTarget});
}

// Each trial walks to its own bearing.
bool TrialsDiffer(const TaskChoice& task) {
  const TargetSpec& t = task.Get<TargetSpec>();
  return t.BearingDeg(0) != t.BearingDeg(1);
}

TaskChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::TargetSpec&>(message);
  TargetSpec t;
  t.distance_modules = m.distance_modules();
  t.bearings_deg.assign(m.bearings_deg().begin(), m.bearings_deg().end());
  t.stages = StagesFromProto(m.stages());
  return TaskChoice::Of(t);
}

void ToProto(const TaskChoice& task, google::protobuf::Message* message) {
  const TargetSpec& t = task.Get<TargetSpec>();
  auto* m = static_cast<v1::TargetSpec*>(message);
  m->set_distance_modules(t.distance_modules);
  for (double bearing : t.bearings_deg)
    m->add_bearings_deg(bearing);
  StagesToProto(t.stages, m->mutable_stages());
}

const bool kRegistered = RegisterTaskKind({
    .name = TargetSpec::kKind,
    .defaults =
        [] {
          return TaskChoice::Of(TargetSpec{});
        },
    .error = Error,
    .trials_differ = TrialsDiffer,
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
