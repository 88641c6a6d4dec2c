#include "common/representation.h"

#include <fmt/format.h>

#include "common/check.h"
#include "common/kind_registry.h"
#include "common/representations/articulated_spec.h"

namespace molecube {

namespace {

using Registry = KindRegistry<RepresentationKind>;

// Representations that were offered once, with why they are not now.
struct Retired {
  std::string_view name;
  const char* reason;
};
constexpr Retired kRetired[] = {
    {"MULTIBODY",
     "its still creatures crept, it kept Bullet's own unconverged solver and cost 2-3x "
     "RIGID_GROUPS (docs/simulation.md, \"Representation: measured\"); use ARTICULATED, the "
     "default, for reduced coordinates"},
};

}  // namespace

bool RegisterRepresentationKind(const RepresentationKind& kind) {
  MOLECUBE_CHECK(!kind.name.empty() && kind.defaults != nullptr,
                 "a representation kind needs a name and its defaults");
  return Registry::Register(kind);
}

const RepresentationKind* FindRepresentationKind(std::string_view name) {
  return Registry::Find(name);
}

std::vector<std::string> RepresentationKindNames() {
  return Registry::Names();
}

RepresentationChoice DefaultRepresentation() {
  return RepresentationChoice::Of(ArticulatedSpec{});
}

RepresentationChoice RepresentationOfName(std::string_view name) {
  if (const RepresentationKind* kind = FindRepresentationKind(name))
    return kind->defaults();
  return RepresentationChoice::Unregistered(std::string(name));
}

std::string RepresentationError(const RepresentationChoice& representation) {
  for (const Retired& retired : kRetired) {
    if (representation.kind() == retired.name)
      return fmt::format("representation = {} is retired: {}", retired.name, retired.reason);
  }
  const RepresentationKind* kind = FindRepresentationKind(representation.kind());
  if (kind == nullptr) {
    return fmt::format("representation = \"{}\" is not a registered representation ({})",
                       representation.kind(), fmt::join(RepresentationKindNames(), ", "));
  }
  return kind->error != nullptr ? kind->error(representation) : "";
}

}  // namespace molecube
