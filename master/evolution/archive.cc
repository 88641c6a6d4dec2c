#include "master/evolution/archive.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/check.h"
#include "master/evolution/selection.h"

namespace molecube {

int BinOf(const ArchiveAxis& axis, double value) {
  if (!(value > axis.min))
    return 0;  // also NaN
  if (value >= axis.max)
    return axis.bins - 1;
  const double scaled = (value - axis.min) / (axis.max - axis.min) * axis.bins;
  return std::min(axis.bins - 1, static_cast<int>(std::floor(scaled)));
}

Archive::Archive(std::vector<ArchiveAxis> axes) : axes_(std::move(axes)) {
  size_t cells = 1;
  for (const ArchiveAxis& axis : axes_) {
    MOLECUBE_CHECK(axis.bins >= 1 && axis.max > axis.min, "archive axis {}: {} bins over [{}, {}]",
                   DescriptorName(axis.descriptor), axis.bins, axis.min, axis.max);
    cells *= static_cast<size_t>(axis.bins);
  }
  elites_.resize(cells);
}

std::vector<int> Archive::BinsOf(const Genome& genome) const {
  std::vector<int> bins;
  for (const ArchiveAxis& axis : axes_)
    bins.push_back(BinOf(axis, DescriptorValue(axis.descriptor, genome)));
  return bins;
}

size_t Archive::CellOf(const Genome& genome) const {
  size_t cell = 0;
  const std::vector<int> bins = BinsOf(genome);
  for (size_t k = 0; k < axes_.size(); ++k) {
    cell = cell * static_cast<size_t>(axes_[k].bins) + static_cast<size_t>(bins[k]);
  }
  return cell;
}

std::vector<int> Archive::BinsOfCell(size_t cell) const {
  std::vector<int> bins(axes_.size());
  for (size_t k = axes_.size(); k-- > 0;) {
    bins[k] = static_cast<int>(cell % static_cast<size_t>(axes_[k].bins));
    cell /= static_cast<size_t>(axes_[k].bins);
  }
  return bins;
}

bool Archive::TakesCell(const Individual& individual, size_t cell) const {
  MOLECUBE_CHECK(individual.result.has_value(), "individual {} offered unevaluated", individual.id);
  if (individual.result->status != EvalStatus::kOk)
    return false;
  const std::optional<Individual>& incumbent = elites_[cell];
  return !incumbent || RanksAbove(individual, *incumbent);
}

bool Archive::WouldTake(const Individual& individual) const {
  return TakesCell(individual, CellOf(individual.genome));
}

bool Archive::Offer(const Individual& individual) {
  const size_t cell = CellOf(individual.genome);
  if (!TakesCell(individual, cell))
    return false;
  elites_[cell] = individual;
  return true;
}

std::vector<size_t> Archive::Occupied() const {
  std::vector<size_t> cells;
  for (size_t i = 0; i < elites_.size(); ++i) {
    if (elites_[i])
      cells.push_back(i);
  }
  return cells;
}

double Archive::Coverage() const {
  return static_cast<double>(Occupied().size()) / static_cast<double>(elites_.size());
}

double Archive::QdScore(double offset) const {
  double score = 0;
  for (const std::optional<Individual>& e : elites_) {
    if (e)
      score += e->result->fitness - offset;
  }
  return score;
}

std::string Archive::Digest() const {
  // A cell is a function of its elite's genome, so the elites in cell order
  // say the whole archive.
  Population cells;
  for (const std::optional<Individual>& e : elites_) {
    if (e)
      cells.individuals.push_back(*e);
  }
  return PopulationDigest(cells);
}

}  // namespace molecube
