// molecube-sim: evaluates genomes in this process, the quick way to look at
// one creature's fitness or to size a machine (--random).
#include <algorithm>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "common/config.h"
#include "common/genome_file.h"
#include "common/hash.h"
#include "common/logging.h"
#include "common/random_creature.h"
#include "common/text_format.h"
#include "worker/sim/simulator.h"

namespace {

using molecube::EvalStatus;
using molecube::EvaluationResult;

nlohmann::json ResultJson(const EvaluationResult& r, const molecube::Genome& genome) {
  return {{"fitness", r.fitness},
          {"status", molecube::StatusName(r.status)},
          {"reason", r.reason},
          {"modules", genome.modules.size()},
          {"steps", r.steps},
          {"wall_ms", r.wall_ms},
          {"dx_modules", r.dx_modules},
          {"dy_modules", r.dy_modules},
          {"genome_hash", molecube::HashToHex(molecube::GenomeHash(genome))}};
}

std::string ResultLine(const EvaluationResult& r, const molecube::Genome& genome) {
  std::string line = fmt::format("{} fitness {} modules {} steps {} wall {:.1f} ms",
                                 molecube::StatusName(r.status), r.fitness,
                                 genome.modules.size(), r.steps, r.wall_ms);
  if (!r.reason.empty()) line += " (" + r.reason + ")";
  return line;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : (values[mid - 1] + values[mid]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluates molecube creatures in this process: builds each in Bullet, rests 5 s, moves\n"
      "15 s, and prints fitness (paper eq. 2, module units), status, modules, steps, wall time."};
  std::string genome_path, sim_config_path, log_level;
  bool json = false;
  std::optional<int> random_modules;
  int count = 10;
  uint64_t seed = 1;
  app.add_option("genome", genome_path,
                 "genome file: protobuf text format (molecube.v1.Genome) or JSON "
                 "{\"body\": hex, \"directives\": [...]}");
  app.add_option("--sim-config", sim_config_path,
                 "simulation config (molecube.v1.SimConfig, text format); defaults otherwise")
      ->check(CLI::ExistingFile);
  app.add_flag("--json", json, "print one JSON object instead of text");
  app.add_option("--random", random_modules,
                 "evaluate random valid creatures of exactly this many modules")
      ->check(CLI::Range(1, 64));
  app.add_option("--count", count, "with --random: how many creatures")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", seed, "with --random: the seed of the creatures");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  CLI11_PARSE(app, argc, argv);

  try {
    molecube::SetUpLogging(log_level);
    const molecube::SimConfig config = sim_config_path.empty()
                                           ? molecube::SimConfig{}
                                           : molecube::LoadSimConfigFile(sim_config_path);
    if (random_modules.has_value() == !genome_path.empty()) {
      std::cerr << "molecube-sim: give either a GENOME file or --random N (see --help)\n";
      return 2;
    }
    if (!genome_path.empty()) {
      const molecube::Genome genome = molecube::LoadGenomeFile(genome_path, config.max_modules);
      const EvaluationResult result = molecube::sim::Evaluate(genome, config);
      if (json) {
        nlohmann::json out = ResultJson(result, genome);
        out["genome"] = genome_path;
        std::cout << out.dump() << "\n";
      } else {
        std::cout << genome_path << ": " << ResultLine(result, genome) << "\n";
      }
      if (result.status == EvalStatus::kInvalid) {
        std::cerr << "molecube-sim: " << genome_path << ": invalid genome: " << result.reason << "\n";
        return 1;
      }
      return 0;
    }

    if (*random_modules > config.max_modules) {
      std::cerr << fmt::format("molecube-sim: --random {} is above max_modules {} of the sim config\n",
                               *random_modules, config.max_modules);
      return 2;
    }
    molecube::RandomCreatureOptions options;
    options.limits = config.Limits();
    options.directives = config.directives;
    molecube::Rng rng = molecube::Rng::ForStream(seed, 0);
    std::vector<double> wall_ms;
    nlohmann::json results = nlohmann::json::array();
    for (int i = 0; i < count; ++i) {
      const molecube::Genome genome = molecube::RandomCreature(*random_modules, options, rng);
      const EvaluationResult result = molecube::sim::Evaluate(genome, config);
      wall_ms.push_back(result.wall_ms);
      if (json) {
        results.push_back(ResultJson(result, genome));
      } else {
        std::cout << fmt::format("creature {:>3}: ", i) << ResultLine(result, genome) << "\n";
      }
    }
    if (json) {
      std::cout << nlohmann::json{{"modules", *random_modules},
                                  {"count", count},
                                  {"seed", seed},
                                  {"results", results},
                                  {"median_wall_ms", Median(wall_ms)}}
                       .dump()
                << "\n";
    } else {
      std::cout << fmt::format("median_wall_ms {:.1f} ({} creatures of {} modules, one core)\n",
                               Median(wall_ms), count, *random_modules);
    }
    return 0;
  } catch (const molecube::InputError& e) {
    std::cerr << "molecube-sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "molecube-sim: " << e.what() << "\n";
    return 2;
  }
}
