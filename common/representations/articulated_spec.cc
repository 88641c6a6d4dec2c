#include "common/representations/articulated_spec.h"

#include "common/representation.h"

namespace molecube {
namespace {

const bool kRegistered = RegisterRepresentationKind({
    .name = ArticulatedSpec::kKind,
    .defaults =
        [] {
          return RepresentationChoice::Of(ArticulatedSpec{});
        },
});

}  // namespace
}  // namespace molecube
