#include "common/tasks/locomotion_spec.h"

#include "common/task_spec.h"

namespace molecube {
namespace {

const bool kRegistered = RegisterTaskKind({
    .name = LocomotionSpec::kKind,
    .defaults =
        [] {
          return TaskChoice::Of(LocomotionSpec{});
        },
});

}  // namespace
}  // namespace molecube
