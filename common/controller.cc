#include "common/controller.h"

#include <fmt/format.h>

#include "common/check.h"
#include "common/directive.h"
#include "common/kind_registry.h"

namespace molecube {

namespace {
using Registry = KindRegistry<ControllerKind>;
}  // namespace

Gene ControllerGenes::Random(const ControllerChoice& spec, Rng& rng) const {
  Gene gene;
  const int size = GeneSize(spec);
  for (int i = 0; i < size; ++i) {
    const ValueRange r = Range(i, spec);
    gene.push_back(static_cast<int>(rng.UniformInt(r.low, r.high)));
  }
  return gene;
}

bool RegisterControllerKind(const ControllerKind& kind) {
  MOLECUBE_CHECK(!kind.name.empty() && kind.genes != nullptr && kind.defaults != nullptr,
                 "a controller kind needs a name, its genes and its defaults");
  for (const std::string& name : Registry::Names()) {
    const ControllerKind* other = Registry::Find(name);
    MOLECUBE_CHECK(name == kind.name || other->hash_id != kind.hash_id,
                   "controllers {} and {} share the hash id {}", name, kind.name,
                   int{kind.hash_id});
  }
  return Registry::Register(kind);
}

const ControllerKind* FindControllerKind(std::string_view name) {
  return Registry::Find(name);
}

const ControllerKind* FindControllerKindById(uint8_t hash_id) {
  for (const std::string& name : Registry::Names()) {
    const ControllerKind* kind = Registry::Find(name);
    if (kind->hash_id == hash_id)
      return kind;
  }
  return nullptr;
}

std::vector<std::string> ControllerKindNames() {
  return Registry::Names();
}

ControllerChoice DefaultController() {
  return ControllerChoice::Of(DirectiveSpec{});
}

ControllerChoice ControllerOfName(std::string_view name) {
  if (const ControllerKind* kind = FindControllerKind(name))
    return kind->defaults();
  return ControllerChoice::Unregistered(std::string(name));
}

std::string ControllerSpecError(const ControllerChoice& spec) {
  const ControllerKind* kind = FindControllerKind(spec.kind());
  if (kind == nullptr) {
    return fmt::format("controller = \"{}\" is not a registered controller ({})", spec.kind(),
                       fmt::join(ControllerKindNames(), ", "));
  }
  return kind->genes->SpecError(spec);
}

const ControllerGenes& GenesOf(std::string_view name) {
  const ControllerKind* kind = FindControllerKind(name);
  MOLECUBE_CHECK(kind != nullptr, "controller {} is not registered", name);
  return *kind->genes;
}

std::string GeneError(const Gene& gene, const ControllerChoice& spec) {
  const ControllerGenes& genes = GenesOf(spec);
  const int wanted = genes.GeneSize(spec);
  if (gene.size() != wanted)
    return fmt::format("{} gene values, expected {}", gene.size(), wanted);
  for (int i = 0; i < wanted; ++i) {
    const ValueRange r = genes.Range(i, spec);
    if (gene[i] < r.low || gene[i] > r.high) {
      return fmt::format("{} {} outside [{}, {}]", genes.ValueName(i, spec), gene[i], r.low,
                         r.high);
    }
  }
  return "";
}

}  // namespace molecube
