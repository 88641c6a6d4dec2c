#include "master/store/report.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/genome_file.h"
#include "common/input_error.h"
#include "common/physics_version.h"
#include "common/trials.h"
#include "master/evolution/map_elites.h"
#include "master/evolution/search.h"
#include "master/store/archive_report.h"
#include "master/store/report_images.h"
#include "master/store/run_store.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

void PrintGenerations(const std::vector<GenerationRecord>& history) {
  // spread: the mean over the kept set of the standard deviation of its
  // trials' fitnesses (robust fitness; 0 with one trial).
  std::cout << fmt::format(
      "{:>5} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7} {:>5} {:>8} {:>7} {:>9} "
      "{:>5} {:>8} {:>7}\n",
      "gen", "best", "mean", "median", "worst", "spread", "modules", "ok", "unstable", "invalid",
      "simulated", "kept", "requeued", "wall s");
  for (const GenerationRecord& r : history) {
    const GenerationStats& s = r.stats;
    std::cout << fmt::format(
        "{:>5} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>7.3f} {:>7} {:>5} {:>8} "
        "{:>7} {:>9} {:>5} {:>8} {:>7.1f}\n",
        s.generation, s.best, s.mean, s.median, s.worst, r.kept_spread, s.best_modules, s.ok,
        s.unstable, s.invalid, r.simulations, s.elites_reused, r.requeued, r.wall_seconds);
  }
}

void PrintOperators(const std::vector<GenerationRecord>& history) {
  const std::array<OperatorStats, kOperatorCount> total = OperatorTotals(history);
  int fallback_kept = 0;
  for (const GenerationRecord& r : history)
    fallback_kept += r.stats.fallback_kept;
  auto percent = [](int part, int whole) {
    return whole > 0 ? fmt::format("{:.1f}%", 100.0 * part / whole) : std::string("-");
  };
  std::cout << "\nOperators over all generations (kept: the child entered the kept set)\n";
  std::cout << fmt::format("{:<20} {:>8} {:>9} {:>9} {:>7} {:>7}\n", "operator", "applied",
                           "fallbacks", "fallback", "kept", "kept");
  int fallbacks = 0;
  for (int i = 0; i < kOperatorCount; ++i) {
    const OperatorStats& o = total[static_cast<size_t>(i)];
    fallbacks += o.fallbacks;
    std::cout << fmt::format("{:<20} {:>8} {:>9} {:>9} {:>7} {:>7}\n", OperatorName(OperatorAt(i)),
                             o.applied, o.fallbacks, percent(o.fallbacks, o.applied), o.kept,
                             percent(o.kept, o.applied - o.fallbacks));
  }
  std::cout << fmt::format("{:<20} {:>8} {:>9} {:>9} {:>7} {:>7}\n", "(directive fallback)",
                           fallbacks, "", "", fallback_kept, percent(fallback_kept, fallbacks));
}

void WriteCsv(const std::vector<GenerationRecord>& history, const fs::path& path) {
  std::ofstream out(path, std::ios::trunc);
  out << "generation,best,mean,median,worst,best_modules,ok,unstable,invalid,simulations,"
         "elites_reused,requeued,wall_seconds,kept_spread\n";
  for (const GenerationRecord& r : history) {
    const GenerationStats& s = r.stats;
    // 17 significant digits: the CSV holds the stored doubles exactly.
    out << fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{},{},{},{},{},{},{},{:.3f},{:.17g}\n",
                       s.generation, s.best, s.mean, s.median, s.worst, s.best_modules, s.ok,
                       s.unstable, s.invalid, r.simulations, s.elites_reused, r.requeued,
                       r.wall_seconds, r.kept_spread);
  }
  if (!out)
    throw StoreError(fmt::format("{}: write failed", path.string()));
}

// gnuplot draws both figures from the CSV, like the paper's Figures 8 and 9.
bool Plot(const fs::path& dir, const std::string& title) {
  const fs::path script = dir / "fitness.gp";
  {
    std::ofstream out(script, std::ios::trunc);
    out << "set datafile separator ','\n"
        << "set key top left\n"
        << "set grid\n"
        << "set xlabel 'generation'\n"
        << "set ylabel 'fitness (module lengths)'\n"
        << fmt::format("set title \"{}\" noenhanced\n", title)
        << "plot_all = \"plot 'fitness.csv' using 1:2 with lines lw 2 title 'best', "
           "'' using 1:3 with lines lw 2 title 'mean', '' using 1:4 with lines lw 2 title "
           "'median'\"\n"
        << "set terminal pngcairo size 900,560\nset output 'fitness.png'\neval plot_all\n"
        << "set terminal svg size 900,560 dynamic\nset output 'fitness.svg'\neval plot_all\n";
  }
  const std::string command = fmt::format("cd '{}' && gnuplot fitness.gp 2>&1", dir.string());
  // NOLINTNEXTLINE(concurrency-mt-unsafe): one thread runs the report
  const int rc = std::system(command.c_str());
  if (rc != 0) {
    spdlog::error(
        "gnuplot failed (exit {}) drawing {}/fitness.png and fitness.svg; is it "
        "installed? deploy/bootstrap.sh installs gnuplot-nox",
        rc, dir.string());
    return false;
  }
  return true;
}

nlohmann::json IndividualJson(const Individual& i, int generation, int rank,
                              const std::vector<nlohmann::json>& perturbations) {
  nlohmann::json trials = nlohmann::json::array();
  for (size_t k = 0; k < i.result->trials.size(); ++k) {
    const EvaluationResult& t = i.result->trials[k];
    nlohmann::json trial = {{"trial", k},
                            {"fitness", t.fitness},
                            {"status", StatusName(t.status)},
                            {"worker", t.worker}};
    // The task's metrics (locomotion: dx_modules, dy_modules) as keys of their own.
    trial.update(MetricsJson(t.metrics));
    if (k < perturbations.size())
      trial["perturbation"] = perturbations[k];
    trials.push_back(std::move(trial));
  }
  return {{"id", i.id},
          {"generation", generation},
          {"rank", rank},
          {"born", i.born},
          {"fitness", i.result->fitness},
          {"spread", TrialSpread(*i.result)},
          {"status", StatusName(i.result->status)},
          {"modules", i.genome.modules.size()},
          {"genome", GenomeToJson(i.genome)},
          {"trials", trials}};
}

std::vector<nlohmann::json> Perturbations(const RunStore& store) {
  std::vector<nlohmann::json> out;
  for (const std::string& text : store.TrialPerturbations()) {
    try {
      out.push_back(nlohmann::json::parse(text));
    } catch (const nlohmann::json::exception& e) {
      throw StoreError(
          fmt::format("run.db trial {}: the perturbation is not JSON: {}", out.size(), e.what()));
    }
  }
  return out;
}

int Export(const RunStore& store, const ReportOptions& options, int last) {
  std::vector<int> generations;
  const std::string& what = *options.export_what;
  if (what == "all") {
    for (int g = 0; g <= last; ++g)
      generations.push_back(g);
  } else if (what == "best") {
    generations.push_back(last);
  } else {
    int g = -1;
    try {
      size_t used = 0;
      g = std::stoi(what, &used);
      if (used != what.size())
        g = -1;
    } catch (const std::exception&) {
    }
    if (g < 0 || g > last) {
      spdlog::error("--export {}: not a completed generation (0-{}), 'best' or 'all'", what, last);
      return 2;
    }
    generations.push_back(g);
  }
  // pbtxt: creature files, as best.pbtxt is, so that each carries the
  // simulation config it was evaluated under and its stored fitness.
  const bool creatures = options.format == "pbtxt";
  if (creatures && options.out_dir.empty()) {
    spdlog::error(
        "--export {} --format pbtxt writes one creature file per individual: give -o DIR for "
        "them (--format json prints JSON lines instead)",
        what);
    return 2;
  }
  if (std::error_code ec; creatures && !fs::create_directories(options.out_dir, ec) && ec) {
    spdlog::error("-o {}: cannot create it: {}", options.out_dir, ec.message());
    return 2;
  }
  const std::vector<nlohmann::json> perturbations = Perturbations(store);
  int written = 0;
  for (int g : generations) {
    const Population p = store.LoadGeneration(g);
    const size_t count = what == "best" ? 1 : p.individuals.size();
    for (size_t rank = 0; rank < count; ++rank) {
      const Individual& i = p.individuals[rank];
      if (!creatures) {
        std::cout << IndividualJson(i, g, static_cast<int>(rank), perturbations).dump() << "\n";
        continue;
      }
      const fs::path file =
          fs::path(options.out_dir) / fmt::format("gen-{:04}-rank-{:03}.pbtxt", g, rank);
      std::ofstream out(file, std::ios::trunc);
      out << fmt::format(
                 "# {} individual {}, generation {}, rank {}: fitness {:.17g} ({}), {} trial(s)\n"
                 "# molecube-sim FILE reproduces it; molecube-view FILE shows it\n",
                 store.run_id(), i.id, g, rank, i.result->fitness, StatusName(i.result->status),
                 store.config().sim.trials.count)
          << CreatureToText(i.genome, store.config().sim, *i.result, store.physics_version());
      if (!out) {
        spdlog::error("{}: cannot write it", file.string());
        return 1;
      }
      ++written;
    }
  }
  if (creatures)
    std::cout << fmt::format("wrote {} creature file(s) to {}\n", written, options.out_dir);
  return 0;
}

int Lineage(const RunStore& store, IndividualId id) {
  std::optional<Individual> current = store.FindIndividual(id);
  if (!current) {
    spdlog::error("no individual {} in this run", id);
    return 2;
  }
  std::cout << fmt::format("{:>12} {:>4} {:<20} {:>9} {:>7} {:>12}\n", "id", "born", "made by",
                           "fitness", "modules", "donor");
  while (current) {
    const Origin& o = current->origin;
    const std::string made_by = !o.op        ? "random"
                                : o.fallback ? fmt::format("{} (fallback)", OperatorName(*o.op))
                                             : std::string(OperatorName(*o.op));
    std::cout << fmt::format("{:>12} {:>4} {:<20} {:>9.3f} {:>7} {:>12}\n", current->id,
                             current->born, made_by, current->result->fitness,
                             current->genome.modules.size(),
                             o.parent_b ? std::to_string(*o.parent_b) : "");
    if (!o.parent_a)
      break;
    current = store.FindIndividual(*o.parent_a);
  }
  return 0;
}

}  // namespace

fs::path ReportOutputDir(const std::string& own_dir, const std::string& out_dir) {
  const fs::path dir(out_dir.empty() ? own_dir : out_dir);
  if (std::error_code ec; !fs::create_directories(dir, ec) && ec)
    throw InputError(fmt::format("--out {}: cannot create it: {}", dir.string(), ec.message()));
  if (access(dir.c_str(), W_OK) != 0) {
    throw InputError(
        fmt::format("{}: cannot write the report's files here ({}); give --out DIR for them",
                    dir.string(), out_dir.empty() ? "read-only for this user" : "not writable"));
  }
  return dir;
}

// The report of a run with `last` complete generations: the tables,
// fitness.csv, the archive's files when it keeps one, best.pbtxt, the
// plots and the images.
int WriteReport(RunStore& store, const ReportOptions& options, int last) {
  const fs::path dir = ReportOutputDir(options.run_dir, options.out_dir);
  const std::vector<GenerationRecord> history = store.Generations();
  PrintGenerations(history);
  PrintOperators(history);
  std::cout << fmt::format("\n{}: physics version {}{}\n", store.run_id(), store.physics_version(),
                           store.physics_version() == kPhysicsVersion
                               ? ""
                               : fmt::format(" (this build simulates version {}: a replay or "
                                             "molecube-sim gives other fitnesses)",
                                             kPhysicsVersion));
  WriteCsv(history, dir / "fitness.csv");
  // The archive's axes: another experiment's (--archive-axes), or the
  // run's own when its algorithm keeps an archive.
  std::optional<ExperimentConfig> grid;
  if (!options.archive_axes.empty()) {
    grid = LoadExperimentConfigFile(options.archive_axes);
    if (!grid->algorithm.Holds<MapElitesConfig>()) {
      throw InputError(
          fmt::format("--archive-axes {}: it has no map_elites axes (algorithm "
                      "is not MAP_ELITES)",
                      options.archive_axes));
    }
  } else if (store.config().algorithm.Holds<MapElitesConfig>()) {
    grid = store.config();
  }
  std::optional<ArchiveHistory> archive;
  if (grid)
    archive = ReplayArchiveHistory(store, last, *grid);
  // The best as the run's algorithm ranks it at its end (MAP-Elites: its
  // archive's elites, not the last batch). When the archive just replayed
  // is the run's own, its elites are that end: one replay of the stored
  // batches, not two.
  const bool own_archive =
      grid && grid->algorithm == store.config().algorithm && !archive->archive.Occupied().empty();
  const Population best = own_archive ? RankedElites(archive->archive, last)
                                      : AlgorithmOf(store.config())
                                            .Ended(store.config(), store.LoadGeneration(last),
                                                   history.back().stats, StopReason::kNotYet,
                                                   [&](int g) {
                                                     return store.LoadGeneration(g);
                                                   })
                                            .final_ranked;
  const bool map_elites = grid.has_value();
  const bool archive_plotted =
      !map_elites || WriteArchiveReport(*archive, store, *grid, dir, options.plot);
  {
    std::ofstream out(dir / "best.pbtxt", std::ios::trunc);
    const Individual& b = best.individuals.front();
    // A creature file: molecube-sim and molecube-view need nothing else.
    out << fmt::format(
               "# {} individual {}, generation {}: fitness {:.17g} ({}), {} trial(s)\n"
               "# molecube-sim best.pbtxt reproduces it; molecube-view best.pbtxt shows it\n",
               store.run_id(), b.id, last, b.result->fitness, StatusName(b.result->status),
               store.config().sim.trials.count)
        << CreatureToText(b.genome, store.config().sim, *b.result, store.physics_version());
  }
  const bool plotted = (!options.plot || Plot(dir, store.run_id())) && archive_plotted;
  std::cout << fmt::format("\nwrote {}/fitness.csv{}, best.pbtxt{}\n", dir.string(),
                           options.plot && plotted ? ", fitness.png, fitness.svg" : "",
                           map_elites ? fmt::format(", archive.csv, qd.csv{}",
                                                    options.plot && plotted ? ", archive.png" : "")
                                      : "");
  const bool drawn =
      !options.images || WriteImages(options.run_dir, dir.string(), last, options.image_every);
  return plotted && drawn ? 0 : 1;
}

int RunReport(const ReportOptions& options) {
  std::unique_ptr<RunStore> store;
  try {
    store = RunStore::Open(options.run_dir, /*read_only=*/true);
  } catch (const StoreError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const std::optional<int> last = store->LastGeneration();
  if (!last) {
    spdlog::error("{}: no generation is complete yet", options.run_dir);
    return 2;
  }
  try {
    if (options.lineage)
      return Lineage(*store, *options.lineage);
    if (options.export_what)
      return Export(*store, options, *last);

    return WriteReport(*store, options, *last);
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const StoreError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}

}  // namespace molecube
