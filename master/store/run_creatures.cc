#include "master/store/run_creatures.h"

#include <cstdlib>
#include <memory>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "common/descriptors.h"
#include "common/input_error.h"
#include "master/evolution/map_elites.h"
#include "master/store/run_store.h"

namespace molecube {
namespace {

// The bins of a cell named "I,J", one per axis, each in its axis's range.
std::vector<int> ParseCell(const std::string& cell, const std::vector<ArchiveAxis>& axes) {
  std::vector<int> bins;
  std::stringstream in(cell);
  for (std::string part; std::getline(in, part, ',');) {
    char* end = nullptr;
    const long bin = std::strtol(part.c_str(), &end, 10);
    const size_t k = bins.size();
    if (part.empty() || *end != '\0' || k >= axes.size() || bin < 0 || bin >= axes[k].bins) {
      std::string ranges;
      for (const ArchiveAxis& a : axes) {
        ranges += fmt::format("{}{} in 0-{}", ranges.empty() ? "" : ", ",
                              DescriptorName(a.descriptor), a.bins - 1);
      }
      throw InputError(fmt::format("cell {}: give one bin per axis, {}", cell, ranges));
    }
    bins.push_back(static_cast<int>(bin));
  }
  if (bins.size() != axes.size())
    throw InputError(fmt::format("cell {}: the archive has {} axes", cell, axes.size()));
  return bins;
}

// The elite of a MAP-Elites run's cell, from the archive rebuilt from the
// stored batches.
Individual CellElite(const RunStore& store, int last, const std::string& cell,
                     const std::string& run_dir) {
  const ExperimentConfig& config = store.config();
  const MapElitesConfig* grid = config.algorithm.Find<MapElitesConfig>();
  if (grid == nullptr) {
    throw InputError(fmt::format("cell {}: {} keeps no archive of cells (algorithm {})", cell,
                                 run_dir, config.algorithm.kind()));
  }
  const std::vector<ArchiveAxis>& axes = grid->axes;
  const std::vector<int> bins = ParseCell(cell, axes);
  const Archive archive = ReplayArchive(config, last, [&](int g) {
    return store.LoadGeneration(g);
  });
  size_t index = 0;
  for (size_t k = 0; k < axes.size(); ++k)
    index = index * static_cast<size_t>(axes[k].bins) + static_cast<size_t>(bins[k]);
  const std::optional<Individual>& elite = archive.elite(index);
  if (!elite)
    throw InputError(fmt::format("cell {}: no creature was found for this cell", cell));
  return *elite;
}

}  // namespace

RunCreature LoadRunCreature(const std::string& run_dir, const CreatureChoice& choice) {
  const std::unique_ptr<RunStore> store = RunStore::Open(run_dir, /*read_only=*/true);
  RunCreature found;
  found.sim = store->config().sim;
  found.physics_version = store->physics_version();
  const std::optional<int> last = store->LastGeneration();
  if (!last)
    throw InputError(fmt::format("{}: no generation is complete yet", run_dir));
  if (!choice.cell.empty()) {
    found.individual = CellElite(*store, *last, choice.cell, run_dir);
    found.label =
        fmt::format("{} cell {} (id {})", store->run_id(), choice.cell, found.individual.id);
  } else if (choice.id) {
    std::optional<Individual> individual = store->FindIndividual(*choice.id);
    if (!individual)
      throw InputError(fmt::format("{}: no individual with id {}", run_dir, *choice.id));
    found.individual = *individual;
    found.label = fmt::format("{} individual {}", store->run_id(), *choice.id);
  } else {
    const int g = choice.generation.value_or(*last);
    if (g < 0 || g > *last) {
      throw InputError(
          fmt::format("{}: generation {} is not complete (0-{} are)", run_dir, g, *last));
    }
    const Population p = store->LoadGeneration(g);
    const int rank = choice.rank.value_or(0);
    if (rank < 0 || rank >= static_cast<int>(p.individuals.size())) {
      throw InputError(fmt::format("{}: rank {} of generation {}: ranks are 0-{}", run_dir, rank, g,
                                   p.individuals.size() - 1));
    }
    found.individual = p.individuals[static_cast<size_t>(rank)];
    found.label = fmt::format("{} generation {} rank {} (id {})", store->run_id(), g, rank,
                              found.individual.id);
  }
  return found;
}

}  // namespace molecube
