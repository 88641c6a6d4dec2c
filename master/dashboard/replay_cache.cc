#include "master/dashboard/replay_cache.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/genome_file.h"
#include "common/input_error.h"
#include "common/run_program.h"
#include "master/store/run_store.h"

namespace molecube {

namespace fs = std::filesystem;

std::string ReplayCache::Get(const std::string& run_dir, int generation) {
  std::lock_guard lock(mutex_);
  const fs::path dir = fs::path(run_dir) / "dashboard";
  const fs::path replay = dir / fmt::format("replay-{}.json", generation);
  if (!fs::exists(replay)) {
    const std::unique_ptr<RunStore> store = RunStore::Open(run_dir, /*read_only=*/true);
    const std::optional<int> last = store->LastGeneration();
    if (generation < 0 || !last || generation > *last) {
      throw InputError(fmt::format("{} has no generation {} (its generations: {})", run_dir,
                                   generation, last ? fmt::format("0 to {}", *last) : "none yet"));
    }
    const Population ranked = store->LoadGeneration(generation);
    const Individual& best = ranked.individuals.front();
    fs::create_directories(dir);
    const fs::path creature = dir / fmt::format("best-{}.pbtxt", generation);
    {
      std::ofstream out(creature, std::ios::trunc);
      out << fmt::format("# {} individual {}, generation {}: the dashboard's replay\n",
                         store->run_id(), best.id, generation)
          << CreatureToText(best.genome, store->config().sim, *best.result,
                            store->physics_version());
    }
    const std::string log = (dir / fmt::format("replay-{}.log", generation)).string();
    spdlog::info("dashboard: recording generation {}'s best ({})", generation, creature.string());
    const int rc = RunProgram(
        {sim_, creature.string(), "--replay-json", replay.string(), "--log-level", "warn"}, log);
    if (rc != 0 || !fs::exists(replay)) {
      throw std::runtime_error(fmt::format("{} could not record {} (exit {}; its output: {})", sim_,
                                           creature.string(), rc, log));
    }
  }
  std::ifstream in(replay);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace molecube
