// Run.archive(): a MAP-Elites run's archive, rebuilt from its stored
// batches by the code `molecube-master report` uses
// (master/store/archive_report.h), read only.
#include <optional>
#include <string>

#include "python/bindings/bindings.h"
#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "common/descriptors.h"
#include "common/hash.h"
#include "common/input_error.h"
#include "common/proto_codec.h"
#include "master/store/archive_report.h"
#include "master/store/migrations.h"
#include "master/store/run_store.h"
#include "master/store/sqlite.h"
#include "molecube/v1/genome.pb.h"

namespace py = pybind11;

namespace molecube::python {

namespace {

// (cells, per_batch): each occupied cell with its bins and its elite, and
// the archive's figures after every batch.
py::tuple ReplayArchive(const std::string& run_dir) {
  std::unique_ptr<RunStore> store;
  try {
    store = RunStore::Open(run_dir, /*read_only=*/true);
  } catch (const StoreError& e) {
    throw InputError(e.what());
  }
  const ExperimentConfig& config = store->config();
  if (config.algorithm.kind() != MapElitesConfig::kKind) {
    throw InputError(fmt::format("{}: a {} run has no archive (only MAP_ELITES runs do)", run_dir,
                                 config.algorithm.kind()));
  }
  const std::optional<int> last = store->LastGeneration();
  if (!last)
    throw InputError(fmt::format("{}: no batch is complete yet", run_dir));
  std::optional<ArchiveHistory> history;
  {
    py::gil_scoped_release unlocked;
    history.emplace(ReplayArchiveHistory(*store, *last, config));
  }
  const Archive& archive = history->archive;
  py::list cells;
  for (size_t cell : archive.Occupied()) {
    const Individual& elite = *archive.elite(cell);
    py::dict row;
    row["cell"] = cell;
    const std::vector<int> bins = archive.BinsOfCell(cell);
    for (size_t a = 0; a < bins.size(); ++a)
      row[py::str(fmt::format("bin_{}", DescriptorName(archive.axes()[a].descriptor)))] = bins[a];
    row["id"] = elite.id;
    row["born"] = elite.born;
    row["fitness"] = elite.result ? elite.result->fitness : 0.0;
    row["modules"] = elite.genome.modules.size();
    row["hash"] = HashToHex(elite.hash);
    std::string bytes;
    GenomeToProto(elite.genome).SerializeToString(&bytes);
    row["genome"] = py::bytes(bytes);
    cells.append(row);
  }
  py::list per_batch;
  for (size_t b = 0; b < history->per_batch.size(); ++b) {
    const ArchiveFigures& f = history->per_batch[b];
    py::dict row;
    row["generation"] = b;
    row["occupied"] = f.occupied;
    row["cells"] = f.cells;
    row["coverage"] = f.coverage;
    row["qd_score"] = f.qd_score;
    row["digest"] = f.digest;
    per_batch.append(row);
  }
  return py::make_tuple(cells, per_batch);
}

}  // namespace

void BindArchive(py::module_& m) {
  m.def("_replay_archive", &ReplayArchive, py::arg("run_dir"));
  // The run.db schema the package's Run reads (master/store/migrations.h).
  m.attr("_RUN_SCHEMA_VERSION") = kSchemaVersion;
}

}  // namespace molecube::python
