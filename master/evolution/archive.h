// The MAP-Elites archive (Mouret and Clune, "Illuminating search spaces by
// mapping elites", 2015): a grid over two or three body descriptors
// (common/descriptors.h), each cell holding the best creature found with
// those descriptors. Pure bookkeeping: no physics, no network.
//
// Only OK results enter a cell; a creature takes its cell when the cell is
// empty or when it ranks above the cell's elite (RanksAbove: fitness, then
// genome hash, then id), so the archive after a set of offers does not
// depend on the order they came in.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/descriptors.h"
#include "master/evolution/population.h"

namespace molecube {

// One axis of the grid: `bins` equal bins over [min, max]; a value below
// min goes in the first bin, one above max in the last.
struct ArchiveAxis {
  Descriptor descriptor = Descriptor::kModuleCount;
  int bins = 10;
  double min = 0;
  double max = 1;
  friend bool operator==(const ArchiveAxis&, const ArchiveAxis&) = default;
};
int BinOf(const ArchiveAxis& axis, double value);

class Archive {
 public:
  explicit Archive(std::vector<ArchiveAxis> axes);

  const std::vector<ArchiveAxis>& axes() const { return axes_; }
  size_t cell_count() const { return elites_.size(); }
  // A genome's bin on each axis, and that cell's index (row-major: the
  // last axis varies fastest).
  std::vector<int> BinsOf(const Genome& genome) const;
  size_t CellOf(const Genome& genome) const;
  std::vector<int> BinsOfCell(size_t cell) const;

  // Whether an evaluated creature would take its cell if offered now.
  bool WouldTake(const Individual& individual) const;
  // Offers an evaluated creature; true when it took its cell.
  bool Offer(const Individual& individual);
  const std::optional<Individual>& elite(size_t cell) const { return elites_.at(cell); }
  // The occupied cells, ascending.
  std::vector<size_t> Occupied() const;
  // The share of cells occupied, in [0, 1].
  double Coverage() const;
  // The sum over occupied cells of (fitness - offset): with an offset below
  // every fitness a creature can score, a new elite never lowers it.
  double QdScore(double offset) const;
  // PopulationDigest over the elites in cell order: two archives agree
  // exactly when their digests do.
  std::string Digest() const;

 private:
  bool TakesCell(const Individual& individual, size_t cell) const;

  std::vector<ArchiveAxis> axes_;
  std::vector<std::optional<Individual>> elites_;
};

}  // namespace molecube
