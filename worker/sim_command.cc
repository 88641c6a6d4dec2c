#include "worker/sim_command.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <filesystem>
#include <fstream>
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
#include "common/trials.h"
#include "worker/sim/export/export_formats.h"
#include "worker/sim/replay/recording.h"
#include "worker/sim/replay/replay_json.h"
#include "worker/sim/simulator.h"

namespace {

using molecube::EvalStatus;
using molecube::EvaluationResult;

nlohmann::json TrialsJson(const EvaluationResult& r, const molecube::Genome& genome,
                          const molecube::SimConfig& config) {
  nlohmann::json trials = nlohmann::json::array();
  const int modules = static_cast<int>(genome.modules.size());
  for (size_t k = 0; k < r.trials.size(); ++k) {
    const EvaluationResult& t = r.trials[k];
    nlohmann::json trial = {
        {"trial", k},
        {"fitness", t.fitness},
        {"status", molecube::StatusName(t.status)},
        {"reason", t.reason},
        {"steps", t.steps},
        {"perturbation",
         molecube::PerturbationJson(molecube::DrawTrial(config, static_cast<int>(k)), modules)}};
    // The task's metrics (locomotion: dx_modules, dy_modules) as keys of their own.
    trial.update(molecube::MetricsJson(t.metrics));
    trials.push_back(std::move(trial));
  }
  return trials;
}

nlohmann::json ResultJson(const EvaluationResult& r, const molecube::Genome& genome,
                          const molecube::SimConfig& config) {
  nlohmann::json json = {{"fitness", r.fitness},
                         {"task", config.task.kind()},
                         {"aggregate", molecube::AggregateName(config.trials.aggregate)},
                         {"spread", molecube::TrialSpread(r)},
                         {"trials", TrialsJson(r, genome, config)},
                         {"status", molecube::StatusName(r.status)},
                         {"reason", r.reason},
                         {"modules", genome.modules.size()},
                         {"steps", r.steps},
                         {"wall_ms", r.wall_ms},
                         {"genome_hash", molecube::HashToHex(molecube::GenomeHash(genome))}};
  json.update(molecube::MetricsJson(r.metrics));
  // With connectors: their events, every trial's (docs/reconfiguration.md).
  if (config.connectors.enabled)
    json["welds"] = molecube::WeldsJson(r.welds);
  return json;
}

std::string ResultLine(const EvaluationResult& r, const molecube::Genome& genome) {
  std::string line = fmt::format("{} fitness {} modules {} steps {} wall {:.1f} ms",
                                 molecube::StatusName(r.status), r.fitness, genome.modules.size(),
                                 r.steps, r.wall_ms);
  if (r.trials.size() > 1) {
    line += fmt::format(" ({} trials, spread {:.3f}:", r.trials.size(), molecube::TrialSpread(r));
    for (const EvaluationResult& t : r.trials) {
      line += t.status == EvalStatus::kOk ? fmt::format(" {:.3f}", t.fitness)
                                          : fmt::format(" {}", molecube::StatusName(t.status));
    }
    line += ")";
  }
  if (!r.reason.empty())
    line += " (" + r.reason + ")";
  return line;
}

double Median(std::vector<double> values) {
  if (values.empty())
    return 0.0;
  std::sort(values.begin(), values.end());
  const size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : (values[mid - 1] + values[mid]) / 2;
}

// The nominal trial again, recorded (the same simulation: its fitness is
// trial 0's bit for bit), with the whole evaluation's fitness beside it.
void WriteReplay(const std::string& path, const molecube::Genome& genome,
                 const molecube::SimConfig& config, const EvaluationResult& result,
                 std::optional<double> stored) {
  const molecube::replay::Recording recording = molecube::replay::Record(genome, config, 0);
  nlohmann::json replay = molecube::replay::ReplayJson(recording, 30);
  const double trial0 = result.trials.empty() ? result.fitness : result.trials.front().fitness;
  replay["matches_trial"] =
      std::bit_cast<uint64_t>(recording.result.fitness) == std::bit_cast<uint64_t>(trial0);
  replay["evaluation_fitness"] = result.fitness;
  replay["trials"] = std::max<size_t>(1, result.trials.size());
  replay["aggregate"] = molecube::AggregateName(config.trials.aggregate);
  replay["stored_fitness"] = stored ? nlohmann::json(*stored) : nlohmann::json(nullptr);
  replay["matches_stored"] =
      stored && std::bit_cast<uint64_t>(*stored) == std::bit_cast<uint64_t>(result.fitness);
  // Written whole, then renamed: a reader never sees half a replay.
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::trunc);
    out << replay.dump();
    if (!out)
      throw std::runtime_error(fmt::format("cannot write {}", partial));
  }
  std::filesystem::rename(partial, path);
}

// One genome or creature file: evaluated (every trial), printed, checked
// against the fitness a creature file stored; with replay_path, the nominal
// trial recorded as the dashboard's replay JSON (viewer/replay_json.h).
int EvaluateFile(const std::string& genome_path, molecube::SimConfig config, bool config_given,
                 bool json, const std::string& replay_path) {
  const molecube::CreatureFile file = molecube::LoadCreatureFile(genome_path, config.max_modules);
  if (!config_given && file.sim_config) {
    config = *file.sim_config;
  } else if (file.sim_config) {
    spdlog::info("{} carries a sim config; --sim-config overrides it", genome_path);
  }
  const molecube::Genome& genome = file.genome;
  const EvaluationResult result = molecube::sim::EvaluateTrials(genome, config);
  // A creature file says what its run stored: the replay must match it.
  const bool check = file.fitness && !config_given;
  const bool matches =
      check && std::bit_cast<uint64_t>(*file.fitness) == std::bit_cast<uint64_t>(result.fitness);
  if (json) {
    nlohmann::json out = ResultJson(result, genome, config);
    out["genome"] = genome_path;
    if (check) {
      out["stored_fitness"] = *file.fitness;
      out["matches_stored"] = matches;
      out["stored_physics_version"] = file.physics_version;
    }
    std::cout << out.dump() << "\n";
  } else {
    std::cout << genome_path << ": " << ResultLine(result, genome) << "\n";
    if (check) {
      std::cout << (matches ? "the fitness matches the stored one bit for bit\n"
                            : fmt::format("THE FITNESS DIFFERS from the stored {} ({})\n",
                                          *file.fitness,
                                          molecube::StoredFitnessMismatch(file.physics_version)));
    }
  }
  if (result.status == EvalStatus::kInvalid) {
    std::cerr << "molecube-sim: " << genome_path << ": invalid genome: " << result.reason << "\n";
    return 1;
  }
  if (!replay_path.empty())
    WriteReplay(replay_path, genome, config, result, check ? file.fitness : std::nullopt);
  return 0;
}

// --export: the creature file's creature (under its own sim config unless
// --sim-config is given) written for another simulator.
int ExportFile(const std::string& genome_path, molecube::SimConfig config, bool config_given,
               const std::string& format_name, const std::string& path) {
  const molecube::CreatureFile file = molecube::LoadCreatureFile(genome_path, config.max_modules);
  if (!config_given && file.sim_config)
    config = *file.sim_config;
  const auto format = molecube::sim::ParseExportFormat(format_name);
  if (!format)
    throw molecube::InputError(fmt::format("--export {}: not urdf, mjcf or sdf", format_name));
  // The file's stem names the robot, as far as XML names and comments allow.
  std::string name = std::filesystem::path(path).stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      c = '_';
  }
  const molecube::sim::ExportModel model =
      molecube::sim::BuildExportModel(file.genome, config, name);
  const molecube::sim::ExportedFiles files = molecube::sim::WriteExport(model, *format, path);
  std::cout << fmt::format("{}: {} links, {} joints, {} meshes in {}, sidecar {}\n", files.model,
                           model.links.size(), model.joints.size(), files.meshes.size(),
                           files.mesh_dir, files.sidecar);
  return 0;
}

}  // namespace

void molecube::AddSimOptions(CLI::App& app, SimOptions* o) {
  app.add_option(
      "genome", o->genome_path,
      "genome file: protobuf text format (molecube.v1.Genome), JSON "
      "{\"body\": hex, \"directives\": [...]} (SINE) or {\"controller\": \"NEURAL\", "
      "\"body\": hex, \"genes\": [...]}, or a creature file (molecube.v1.Creature: genome "
      "and sim config, as report's best.pbtxt); the genome's controller must be the sim "
      "config's");
  app.add_option("--sim-config", o->sim_config_path,
                 "simulation config (molecube.v1.SimConfig, text format); default: the creature "
                 "file's, else the defaults")
      ->check(CLI::ExistingFile);
  app.add_flag("--json", o->json, "print one JSON object instead of text");
  app.add_option("--replay-json", o->replay_path,
                 "also record the nominal trial into this file as a replay for the dashboard's "
                 "browser view (every part's triangles, each group's pose at 30 frames/s)");
  app.add_option("--export", o->export_format,
                 "instead of evaluating, write the creature as the simulator builds it (its "
                 "assembled pose) for another simulator: urdf, mjcf (MuJoCo) or sdf (Gazebo), "
                 "into -o FILE, its meshes into STEM_meshes/ and what the format cannot hold "
                 "(controller, genes, control rate, motor) into STEM.molecube.json beside it "
                 "(docs/export.md)")
      ->check(CLI::IsMember({"urdf", "mjcf", "sdf"}));
  app.add_option("-o,--output", o->export_path, "with --export: the file to write");
  app.add_option("--random", o->random_modules,
                 "evaluate random valid creatures of exactly this many modules")
      ->check(CLI::Range(1, 64));
  app.add_option("--count", o->count, "with --random: how many creatures")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--seed", o->seed, "with --random: the seed of the creatures");
  app.add_option("--log-level", o->log_level, "trace, debug, info, warn, error, off");
}

namespace {

// --random N: random valid creatures of N modules, timed.
int EvaluateRandom(const molecube::SimOptions& o, const molecube::SimConfig& config) {
  const int modules = *o.random_modules;
  if (modules > config.max_modules) {
    throw molecube::InputError(fmt::format("--random {} is above max_modules {} of the sim config",
                                           modules, config.max_modules));
  }
  molecube::RandomCreatureOptions options;
  options.limits = config.Limits();
  options.controller = config.controller;
  molecube::Rng rng = molecube::Rng::ForStream(o.seed, 0);
  std::vector<double> wall_ms;
  nlohmann::json results = nlohmann::json::array();
  for (int i = 0; i < o.count; ++i) {
    const molecube::Genome genome = molecube::RandomCreature(modules, options, rng);
    const EvaluationResult result = molecube::sim::EvaluateTrials(genome, config);
    wall_ms.push_back(result.wall_ms);
    if (o.json) {
      results.push_back(ResultJson(result, genome, config));
    } else {
      std::cout << fmt::format("creature {:>3}: ", i) << ResultLine(result, genome) << "\n";
    }
  }
  if (o.json) {
    std::cout << nlohmann::json{{"modules", modules},
                                {"count", o.count},
                                {"seed", o.seed},
                                {"results", results},
                                {"median_wall_ms", Median(wall_ms)}}
                     .dump()
              << "\n";
  } else {
    std::cout << fmt::format("median_wall_ms {:.1f} ({} creatures of {} modules, one core)\n",
                             Median(wall_ms), o.count, modules);
  }
  return 0;
}

}  // namespace

int molecube::RunSim(const SimOptions& o) {
  try {
    molecube::SetUpLogging(o.log_level);
    const molecube::SimConfig config = o.sim_config_path.empty()
                                           ? molecube::SimConfig{}
                                           : molecube::LoadSimConfigFile(o.sim_config_path);
    if (o.random_modules.has_value() == !o.genome_path.empty())
      throw molecube::InputError("give either a GENOME file or --random N (see --help)");
    if (!o.replay_path.empty() && o.genome_path.empty())
      throw molecube::InputError("--replay-json records a GENOME file's creature, not --random");
    if (o.export_format.empty() != o.export_path.empty())
      throw molecube::InputError("--export FORMAT and -o FILE go together (see --help)");
    if (!o.export_format.empty()) {
      if (o.genome_path.empty())
        throw molecube::InputError("--export writes a GENOME file's creature, not --random");
      return ExportFile(o.genome_path, config, !o.sim_config_path.empty(), o.export_format,
                        o.export_path);
    }
    if (!o.genome_path.empty())
      return EvaluateFile(o.genome_path, config, !o.sim_config_path.empty(), o.json, o.replay_path);
    return EvaluateRandom(o, config);
  } catch (const molecube::InputError& e) {
    std::cerr << "molecube-sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // not the input's fault: a runtime failure
    std::cerr << "molecube-sim: " << e.what() << "\n";
    return 1;
  }
}
