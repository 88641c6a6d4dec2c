#include "common/controller.h"

#include <map>

#include <fmt/format.h>

#include "common/controllers/cpg_genes.h"
#include "common/controllers/neural_genes.h"
#include "common/controllers/sine_genes.h"

namespace molecube {

namespace {

// The registry. A new controller adds its line here.
std::map<ControllerType, const ControllerGenes*>& Registry() {
  static std::map<ControllerType, const ControllerGenes*> registry{
      {ControllerType::kSine, &SineGenes()},
      {ControllerType::kNeural, &NeuralGenes()},
      {ControllerType::kCpg, &CpgGenes()},
  };
  return registry;
}

}  // namespace

Gene ControllerGenes::Random(const ControllerSpec& spec, Rng& rng) const {
  Gene gene;
  const int size = GeneSize(spec);
  for (int i = 0; i < size; ++i) {
    const ValueRange r = Range(i, spec);
    gene.push_back(static_cast<int>(rng.UniformInt(r.low, r.high)));
  }
  return gene;
}

const ControllerGenes* FindController(ControllerType type) {
  const auto it = Registry().find(type);
  return it == Registry().end() ? nullptr : it->second;
}

const ControllerGenes& GenesOf(ControllerType type) {
  const ControllerGenes* genes = FindController(type);
  MOLECUBE_CHECK(genes != nullptr, "controller {} is not registered", static_cast<int>(type));
  return *genes;
}

void RegisterController(ControllerType type, const ControllerGenes* genes) {
  Registry()[type] = genes;
}

std::string ControllerName(ControllerType type) {
  if (const ControllerGenes* genes = FindController(type))
    return genes->Name();
  return fmt::format("controller {}", static_cast<int>(type));
}

std::optional<ControllerType> ParseControllerName(std::string_view name) {
  for (const auto& [type, genes] : Registry()) {
    if (name == genes->Name())
      return type;
  }
  return std::nullopt;
}

std::string GeneError(const Gene& gene, const ControllerSpec& spec) {
  const ControllerGenes& genes = GenesOf(spec.type);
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
