#include "master/store/archive_report.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "master/evolution/map_elites.h"

namespace molecube {

namespace fs = std::filesystem;

namespace {

// The lower edge of a bin.
double BinLow(const ArchiveAxis& axis, int bin) {
  return axis.min + (axis.max - axis.min) * bin / axis.bins;
}

void WriteArchiveCsv(const Archive& archive, const fs::path& path) {
  std::ofstream out(path, std::ios::trunc);
  out << "cell";
  for (const ArchiveAxis& axis : archive.axes()) {
    const std::string_view name = DescriptorName(axis.descriptor);
    out << fmt::format(",{0}_bin,{0}_low,{0}_high,{0}", name);
  }
  out << ",id,fitness,modules,genome_hash\n";
  for (size_t cell : archive.Occupied()) {
    const Individual& e = *archive.elite(cell);
    const std::vector<int> bins = archive.BinsOfCell(cell);
    out << cell;
    for (size_t k = 0; k < bins.size(); ++k) {
      const ArchiveAxis& axis = archive.axes()[k];
      out << fmt::format(",{},{:.6g},{:.6g},{:.17g}", bins[k], BinLow(axis, bins[k]),
                         BinLow(axis, bins[k] + 1), DescriptorValue(axis.descriptor, e.genome));
    }
    out << fmt::format(",{},{:.17g},{},{:016x}\n", e.id, e.result->fitness, e.genome.modules.size(),
                       e.hash);
  }
  if (!out)
    throw StoreError(fmt::format("{}: write failed", path.string()));
}

void WriteQdCsv(const std::vector<ArchiveFigures>& per_batch, const fs::path& path) {
  std::ofstream out(path, std::ios::trunc);
  out << "batch,occupied,cells,coverage,qd_score\n";
  for (size_t b = 0; b < per_batch.size(); ++b) {
    const ArchiveFigures& f = per_batch[b];
    out << fmt::format("{},{},{},{:.17g},{:.17g}\n", b, f.occupied, f.cells, f.coverage,
                       f.qd_score);
  }
  if (!out)
    throw StoreError(fmt::format("{}: write failed", path.string()));
}

// gnuplot's `matrix` layout: one row per bin of the second axis, one column
// per bin of the first, NaN where no cell is occupied.
bool PlotHeatmap(const Archive& archive, const fs::path& dir, const std::string& title) {
  const std::vector<ArchiveAxis>& axes = archive.axes();
  const ArchiveAxis x = axes[0];
  const ArchiveAxis y = axes.size() > 1 ? axes[1] : ArchiveAxis{x.descriptor, 1, 0, 1};
  std::vector<double> best(static_cast<size_t>(x.bins * y.bins),
                           std::numeric_limits<double>::quiet_NaN());
  for (size_t cell : archive.Occupied()) {
    const std::vector<int> bins = archive.BinsOfCell(cell);
    double& b =
        best[static_cast<size_t>(bins.size() > 1 ? bins[1] : 0) * static_cast<size_t>(x.bins) +
             static_cast<size_t>(bins[0])];
    const double f = archive.elite(cell)->result->fitness;
    if (std::isnan(b) || f > b)
      b = f;
  }
  {
    std::ofstream data(dir / "archive.dat", std::ios::trunc);
    for (int j = 0; j < y.bins; ++j) {
      for (int i = 0; i < x.bins; ++i) {
        const double b =
            best[static_cast<size_t>(j) * static_cast<size_t>(x.bins) + static_cast<size_t>(i)];
        data << (i ? " " : "") << (std::isnan(b) ? std::string("NaN") : fmt::format("{:.6g}", b));
      }
      data << "\n";
    }
  }
  {
    std::ofstream gp(dir / "archive.gp", std::ios::trunc);
    // Bin i is drawn over [low_i, low_i + width]: matrix column i at its centre.
    const double wx = (x.max - x.min) / x.bins, wy = (y.max - y.min) / y.bins;
    gp << "set terminal pngcairo size 800,600\nset output 'archive.png'\n"
       << fmt::format("set title \"{}: best fitness per cell\" noenhanced\n", title)
       << fmt::format("set xlabel '{}' noenhanced\n", DescriptorName(x.descriptor))
       << fmt::format("set ylabel '{}' noenhanced\n",
                      axes.size() > 1 ? std::string(DescriptorName(y.descriptor)) : "")
       << "set cblabel 'fitness (module lengths)'\nset palette rgb 33,13,10\n"
       << "set datafile missing 'NaN'\nset style fill solid\n"
       << fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", x.min, x.max, y.min, y.max)
       << fmt::format(
              "plot 'archive.dat' matrix using ({}+($1+0.5)*{}):({}+($2+0.5)*{}):3 "
              "with image notitle\n",
              x.min, wx, y.min, wy);
  }
  const std::string command = fmt::format("cd '{}' && gnuplot archive.gp 2>&1", dir.string());
  // NOLINTNEXTLINE(concurrency-mt-unsafe): one thread runs the report
  if (const int rc = std::system(command.c_str()); rc != 0) {
    spdlog::error("gnuplot failed (exit {}) drawing {}/archive.png", rc, dir.string());
    return false;
  }
  return true;
}

}  // namespace

ArchiveHistory ReplayArchiveHistory(const RunStore& store, int last, const ExperimentConfig& grid) {
  ArchiveHistory h{Archive(grid.algorithm.Get<MapElitesConfig>().axes), {}};
  for (int g = 0; g <= last; ++g) {
    // A GA generation holds its kept creatures again: offering them twice
    // changes nothing.
    for (const Individual& i : store.LoadGeneration(g).individuals)
      h.archive.Offer(i);
    h.per_batch.push_back(FiguresOf(h.archive, grid));
  }
  return h;
}

bool WriteArchiveReport(const ArchiveHistory& h, const RunStore& store,
                        const ExperimentConfig& grid, const fs::path& dir, bool plot) {
  const bool own = store.config().algorithm == grid.algorithm;
  std::cout << fmt::format("\n{} ({} cells; QD score offset {}):\n",
                           own ? "MAP-Elites archive" : "the run's creatures binned as an archive",
                           h.archive.cell_count(), grid.algorithm.Get<MapElitesConfig>().qd_offset)
            << fmt::format("{:>5} {:>8} {:>9} {:>11}\n", "batch", "occupied", "coverage",
                           "qd_score");
  for (size_t b = 0; b < h.per_batch.size(); ++b) {
    const ArchiveFigures& f = h.per_batch[b];
    std::cout << fmt::format("{:>5} {:>8} {:>8.1f}% {:>11.3f}\n", b, f.occupied, 100 * f.coverage,
                             f.qd_score);
  }
  WriteArchiveCsv(h.archive, dir / "archive.csv");
  WriteQdCsv(h.per_batch, dir / "qd.csv");
  return !plot || PlotHeatmap(h.archive, dir, store.run_id());
}

}  // namespace molecube
