// `molecube-master report`: a run turned into tables and a figure. Prints
// the per-generation and per-operator tables and writes, into the run dir,
// fitness.csv, fitness.png and fitness.svg (best, mean and median fitness
// over the generations, drawn by gnuplot) and best.pbtxt. Reads the store
// only, so it works on a run that is still going. Exports genomes and
// traces lineages.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace molecube {

struct ReportOptions {
  std::string run_dir;
  // Where the files go (fitness.csv, the plots, best.pbtxt, images/): ""
  // for the run dir. A run dir this user cannot write needs one.
  std::string out_dir;
  std::optional<std::string> export_what;  // a generation number, "best" or "all"
  std::string format = "json";             // of --export: "json" (lines) or "pbtxt"
  std::optional<uint64_t> lineage;         // an individual id
  bool plot = true;                        // run gnuplot
  // An experiment file whose map_elites axes the run's creatures are
  // binned by, also for a GA run: its coverage and QD score, to compare it
  // with MAP-Elites (docs/quality-diversity.md). "": the run's own axes.
  std::string archive_axes;
  // --images: the best of every image_every-th generation drawn into
  // RUN_DIR/images/ with a contact sheet (report_images.h); 0: about 12.
  bool images = false;
  int image_every = 0;
};

// Exit code: 0, 1 (a plot or a picture could not be drawn), 2 (bad run dir or option).
int RunReport(const ReportOptions& options);

// Where a report writes its files: out_dir, made if missing, or the run's
// (or campaign's) own dir when out_dir is "". Throws InputError naming
// --out when the folder cannot be made or this user cannot write it.
std::filesystem::path ReportOutputDir(const std::string& own_dir, const std::string& out_dir);

}  // namespace molecube
