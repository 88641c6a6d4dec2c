// MAP_ELITES: quality diversity over body descriptors
// (master/evolution/map_elites.h has the loop and the archive's replay);
// here its settings, the archive's grid, their check and codec.
#include <cmath>

#include <fmt/format.h>

#include "common/input_error.h"
#include "common/range_check.h"
#include "master/evolution/map_elites.h"
#include "master/evolution/search.h"
#include "molecube/v1/experiment.pb.h"

namespace molecube {
namespace {

class MapElites final : public SearchAlgorithm {
 public:
  EvolutionOutcome Run(const ExperimentConfig& config, Evaluator& evaluator,
                       EvolutionOptions options) const override {
    return RunMapElites(config, evaluator, std::move(options));
  }

  // The archive after the last stored batch stands for the run.
  EvolutionOutcome Ended(const ExperimentConfig& config, Population last_ranked,
                         const GenerationStats& last, StopReason reason,
                         const std::function<Population(int)>& load_generation) const override {
    const Archive archive = ReplayArchive(config, last.generation, load_generation);
    EvolutionOutcome outcome{std::move(last_ranked), last, reason, FiguresOf(archive, config)};
    if (!archive.Occupied().empty())
      outcome.final_ranked = RankedElites(archive, last.generation);
    return outcome;
  }

  // Every batch is new: kept_fraction is not used.
  int FreshPerGeneration(const ExperimentConfig& config) const override {
    return config.population_size;
  }

  std::string Describe(const ExperimentConfig& config) const override {
    std::vector<std::string> axes;
    for (const ArchiveAxis& a : config.algorithm.Get<MapElitesConfig>().axes) {
      axes.push_back(fmt::format("{} ({} bins over [{}, {}])", DescriptorName(a.descriptor), a.bins,
                                 a.min, a.max));
    }
    return fmt::format("MAP-Elites: batches of {} bred from an archive over {}",
                       config.population_size, fmt::join(axes, " x "));
  }
};
const MapElites kMapElites;

std::string Error(const ExperimentConfig& config) {
  const MapElitesConfig& me = config.algorithm.Get<MapElitesConfig>();
  if (me.axes.empty() || me.axes.size() > 3)
    return fmt::format("map_elites has {} axes; MAP_ELITES needs 1 to 3", me.axes.size());
  int64_t cells = 1;
  for (size_t i = 0; i < me.axes.size(); ++i) {
    const ArchiveAxis& a = me.axes[i];
    if (a.bins < 1 || a.bins > 1000)
      return fmt::format("map_elites.axes[{}].bins = {} is outside [1, 1000]", i, a.bins);
    if (!std::isfinite(a.min) || !std::isfinite(a.max) || !(a.min < a.max)) {
      return fmt::format("map_elites.axes[{}] ({}): min = {} must be below max = {}, both finite",
                         i, DescriptorName(a.descriptor), a.min, a.max);
    }
    cells *= a.bins;
  }
  if (cells > 100000)
    return fmt::format("map_elites: {} cells; at most 100000", cells);
  if (!std::isfinite(me.qd_offset))
    return fmt::format("map_elites.qd_offset = {} is not a finite number", me.qd_offset);
  return "";
}

// An axis names its descriptor: an unknown name is refused here, where it
// is still a name.
AlgorithmChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::MapElites&>(message);
  MapElitesConfig me;
  me.qd_offset = m.qd_offset();
  for (int i = 0; i < m.axes_size(); ++i) {
    const v1::ArchiveAxis& a = m.axes(i);
    const std::optional<Descriptor> descriptor = DescriptorByName(a.name());
    if (!descriptor) {
      throw InputError(
          fmt::format("map_elites.axes[{}].name = '{}' is not a descriptor (module_count, "
                      "limb_count, longest_limb, branching, proportion, symmetry)",
                      i, a.name()));
    }
    me.axes.push_back({*descriptor, ToInt(a.bins()), a.min(), a.max()});
  }
  return AlgorithmChoice::Of(me);
}

void ToProto(const AlgorithmChoice& algorithm, google::protobuf::Message* message) {
  const MapElitesConfig& me = algorithm.Get<MapElitesConfig>();
  auto* m = static_cast<v1::MapElites*>(message);
  for (const ArchiveAxis& axis : me.axes) {
    v1::ArchiveAxis* a = m->add_axes();
    a->set_name(std::string(DescriptorName(axis.descriptor)));
    a->set_bins(static_cast<uint32_t>(axis.bins));
    a->set_min(axis.min);
    a->set_max(axis.max);
  }
  m->set_qd_offset(me.qd_offset);
}

const bool kRegistered = RegisterAlgorithmKind({
    .name = MapElitesConfig::kKind,
    .algorithm = &kMapElites,
    .defaults =
        [] {
          return AlgorithmChoice::Of(MapElitesConfig{});
        },
    .error = Error,
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
