#include "master/campaign/campaign_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "common/input_error.h"
#include "master/campaign/seed_statistics.h"
#include "master/store/report.h"
#include "master/store/run_store.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

std::string ConfigOf(const std::string& dir_name, const std::string& experiment) {
  const size_t seed = dir_name.rfind("-seed-");
  return seed == std::string::npos ? experiment : dir_name.substr(0, seed);
}

// The figures of one generation across a configuration's seeds.
struct Across {
  int seeds = 0;
  double mean = 0, median = 0;
  Interval ci;
};

Across Summarise(const std::vector<double>& values) {
  return {static_cast<int>(values.size()), Mean(values), Median(values),
          MeanConfidenceInterval(values)};
}

std::vector<double> AtGeneration(const std::vector<CampaignRun>& runs, int generation, bool best) {
  std::vector<double> values;
  for (const CampaignRun& r : runs) {
    const std::vector<double>& series = best ? r.best : r.median;
    if (generation < static_cast<int>(series.size()))
      values.push_back(series[static_cast<size_t>(generation)]);
  }
  return values;
}

std::string Number(double value) {
  return std::isnan(value) ? "" : fmt::format("{:.17g}", value);
}

void WriteCsv(const std::map<std::string, std::vector<CampaignRun>>& campaign,
              const fs::path& path) {
  std::ofstream out(path, std::ios::trunc);
  out << "config,generation,seeds,best_mean,best_median,best_ci_low,best_ci_high,median_mean,"
         "median_median,median_ci_low,median_ci_high\n";
  for (const auto& [config, runs] : campaign) {
    size_t generations = 0;
    for (const CampaignRun& r : runs)
      generations = std::max(generations, r.best.size());
    for (int g = 0; g < static_cast<int>(generations); ++g) {
      const Across best = Summarise(AtGeneration(runs, g, true));
      const Across median = Summarise(AtGeneration(runs, g, false));
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", config, g, best.seeds,
                         Number(best.mean), Number(best.median), Number(best.ci.low),
                         Number(best.ci.high), Number(median.mean), Number(median.median),
                         Number(median.ci.low), Number(median.ci.high));
    }
  }
  if (!out)
    throw std::runtime_error(fmt::format("{}: write failed", path.string()));
}

// One band (the 95% interval of the best's mean) and one line per
// configuration; gnuplot reads the CSV's rows of each in turn.
bool Plot(const std::map<std::string, std::vector<CampaignRun>>& campaign, const fs::path& dir) {
  std::string plots;
  int index = 0;
  for (const auto& [config, runs] : campaign) {
    const int colour = index++ % 8 + 1;
    const std::string rows = fmt::format("(strcol(1) eq \"{}\" ? $", config);
    plots += fmt::format(
        "{}'campaign.csv' every ::1 using 2:{}6 : NaN):{}7 : NaN) with filledcurves "
        "fs transparent solid 0.2 noborder lc {} notitle, "
        "'campaign.csv' every ::1 using 2:{}4 : NaN) with lines lw 2 lc {} title \"{} ({} "
        "seeds)\"",
        plots.empty() ? "" : ", ", rows, rows, colour, rows, colour, config, runs.size());
  }
  std::string escaped;  // inside plot_all's double quotes
  for (const char c : plots)
    escaped += c == '"' ? std::string("\\\"") : std::string(1, c);
  const fs::path script = dir / "campaign.gp";
  {
    std::ofstream out(script, std::ios::trunc);
    out << "set datafile separator ','\nset datafile missing ''\nset key top left noenhanced\n"
        << "set grid\nset xlabel 'generation'\n"
        << "set ylabel 'best fitness: mean over seeds, 95% interval (module lengths)'\n"
        << "plot_all = \"plot " << escaped << "\"\n"
        << "set terminal pngcairo size 900,560\nset output 'campaign.png'\neval plot_all\n"
        << "set terminal svg size 900,560 dynamic\nset output 'campaign.svg'\neval plot_all\n";
  }
  const std::string command = fmt::format("cd '{}' && gnuplot campaign.gp 2>&1", dir.string());
  // NOLINTNEXTLINE(concurrency-mt-unsafe): one thread runs the report
  if (const int rc = std::system(command.c_str()); rc != 0) {
    spdlog::error(
        "gnuplot failed (exit {}) drawing {}/campaign.png; deploy/bootstrap.sh "
        "installs gnuplot-nox",
        rc, dir.string());
    return false;
  }
  return true;
}

void PrintComparison(const std::map<std::string, std::vector<CampaignRun>>& campaign) {
  int last = -1;
  for (const auto& [config, runs] : campaign) {
    for (const CampaignRun& r : runs) {
      const int reached = static_cast<int>(r.best.size()) - 1;
      last = last < 0 ? reached : std::min(last, reached);
    }
  }
  if (last < 0)
    return;
  std::cout << fmt::format("\nBest fitness at generation {} (the last every run reached)\n", last);
  std::cout << fmt::format("{:<24} {:>5} {:>9} {:>9} {:>21}\n", "config", "seeds", "mean", "median",
                           "95% interval of mean");
  for (const auto& [config, runs] : campaign) {
    const Across a = Summarise(AtGeneration(runs, last, true));
    std::cout << fmt::format(
        "{:<24} {:>5} {:>9.3f} {:>9.3f} {:>21}\n", config, a.seeds, a.mean, a.median,
        std::isnan(a.ci.low) ? std::string("(one seed)")
                             : fmt::format("[{:.3f}, {:.3f}]", a.ci.low, a.ci.high));
  }
  struct Pair {
    std::string a, b;
    MannWhitney test;
    double a12;
  };
  std::vector<Pair> pairs;
  for (auto i = campaign.begin(); i != campaign.end(); ++i) {
    for (auto j = std::next(i); j != campaign.end(); ++j) {
      const std::vector<double> x = AtGeneration(i->second, last, true);
      const std::vector<double> y = AtGeneration(j->second, last, true);
      pairs.push_back({i->first, j->first, MannWhitneyU(x, y), VarghaDelaneyA12(x, y)});
    }
  }
  if (pairs.empty())
    return;
  std::vector<double> p;
  for (const Pair& pair : pairs)
    p.push_back(pair.test.p_value);
  const std::vector<double> holm = HolmAdjusted(p);
  const bool adjust = pairs.size() > 1;
  std::cout << fmt::format(
      "\nMann-Whitney U (two-sided) and Vargha-Delaney A12 of the first over "
      "the second{}\n",
      adjust ? "; p Holm-adjusted over the comparisons" : "");
  for (size_t k = 0; k < pairs.size(); ++k) {
    const Pair& pair = pairs[k];
    std::cout << fmt::format("{} vs {}: U = {}, p = {:.4g}{}{}, A12 = {:.3f}\n", pair.a, pair.b,
                             pair.test.u, adjust ? holm[k] : pair.test.p_value,
                             adjust ? fmt::format(" (unadjusted {:.4g})", pair.test.p_value) : "",
                             pair.test.exact ? " exact" : " normal approximation", pair.a12);
  }
}

}  // namespace

std::map<std::string, std::vector<CampaignRun>> LoadCampaign(const std::string& dir) {
  std::map<std::string, std::vector<CampaignRun>> campaign;
  if (fs::is_directory(dir)) {
    std::vector<fs::path> dirs;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (e.is_directory() && fs::exists(RunStore::PathIn(e.path().string())))
        dirs.push_back(e.path());
    }
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& d : dirs) {
      const std::unique_ptr<RunStore> store = RunStore::Open(d.string(), /*read_only=*/true);
      CampaignRun run;
      run.config = ConfigOf(d.filename().string(), store->config().name);
      run.run_dir = d.string();
      run.seed = store->config().seed;
      for (const GenerationRecord& r : store->Generations()) {
        run.best.push_back(r.stats.best);
        run.median.push_back(r.stats.median);
      }
      campaign[run.config].push_back(std::move(run));
    }
  }
  if (campaign.empty()) {
    throw InputError(
        fmt::format("--campaign {}: no run dir in it (folders CONFIG-seed-S with a run.db)", dir));
  }
  for (auto& [config, runs] : campaign) {
    std::sort(runs.begin(), runs.end(), [](const CampaignRun& a, const CampaignRun& b) {
      return a.seed < b.seed;
    });
  }
  return campaign;
}

int RunCampaignReport(const std::string& dir, const std::string& out_dir, bool plot) {
  std::map<std::string, std::vector<CampaignRun>> campaign;
  try {
    campaign = LoadCampaign(dir);
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const StoreError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  for (const auto& [config, runs] : campaign) {
    std::vector<std::string> seeds;
    for (const CampaignRun& r : runs)
      seeds.push_back(fmt::format("{} ({} generations)", r.seed, r.best.size()));
    std::cout << fmt::format("{}: seeds {}\n", config, fmt::join(seeds, ", "));
  }
  fs::path out;
  try {
    out = ReportOutputDir(dir, out_dir);
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  WriteCsv(campaign, out / "campaign.csv");
  PrintComparison(campaign);
  const bool plotted = !plot || Plot(campaign, out);
  std::cout << fmt::format("\nwrote {}/campaign.csv{}\n", out.string(),
                           plot && plotted ? ", campaign.png, campaign.svg" : "");
  return plotted ? 0 : 1;
}

}  // namespace molecube
