#include "common/tasks/distance_spec.h"

#include "common/range_check.h"
#include "common/task_spec.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {
namespace {

std::string Error(const TaskChoice& task) {
  return OutOfRange("task.distance.height_weight", task.Get<DistanceSpec>().height_weight, -10, 10);
}

TaskChoice FromProto(const google::protobuf::Message& message) {
  DistanceSpec d;
  d.height_weight = static_cast<const v1::DistanceSpec&>(message).height_weight();
  return TaskChoice::Of(d);
}

void ToProto(const TaskChoice& task, google::protobuf::Message* message) {
  static_cast<v1::DistanceSpec*>(message)->set_height_weight(
      task.Get<DistanceSpec>().height_weight);
}

const bool kRegistered = RegisterTaskKind({
    .name = DistanceSpec::kKind,
    .defaults =
        [] {
          return TaskChoice::Of(DistanceSpec{});
        },
    .error = Error,
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
