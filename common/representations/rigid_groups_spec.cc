#include "common/representations/rigid_groups_spec.h"

#include "common/representation.h"

namespace molecube {
namespace {

const bool kRegistered = RegisterRepresentationKind({
    .name = RigidGroupsSpec::kKind,
    .defaults =
        [] {
          return RepresentationChoice::Of(RigidGroupsSpec{});
        },
});

}  // namespace
}  // namespace molecube
