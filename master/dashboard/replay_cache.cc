#include "master/dashboard/replay_cache.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/genome_file.h"
#include "common/hash.h"
#include "common/input_error.h"
#include "common/run_program.h"
#include "master/store/run_store.h"

namespace molecube {

namespace fs = std::filesystem;

namespace {

bool Writable(const fs::path& dir) {
  return access(dir.c_str(), W_OK) == 0;
}

// The user's own cache root, or "" when there is none to write.
fs::path UserCacheRoot() {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): no setenv
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  // NOLINTNEXTLINE(concurrency-mt-unsafe): no setenv
  const char* home = std::getenv("HOME");
  fs::path root;
  if (xdg && *xdg)
    root = fs::path(xdg);
  else if (home && *home)
    root = fs::path(home) / ".cache";
  if (!root.empty()) {
    std::error_code ec;
    fs::create_directories(root, ec);
    if (Writable(root))
      return root / "molecube-evo" / "replays";
  }
  return "";
}

// The temporary folder's molecube-evo-replays-UID: made here with mode
// 0700, or taken only if it is this user's and no one else's (a name
// anyone can predict must not let another user plant replays).
fs::path PrivateTemporaryRoot() {
  const fs::path root =
      fs::temp_directory_path() / fmt::format("molecube-evo-replays-{}", getuid());
  mkdir(root.c_str(), 0700);
  struct stat info {};
  if (lstat(root.c_str(), &info) != 0 || !S_ISDIR(info.st_mode) || info.st_uid != getuid() ||
      (info.st_mode & 0077) != 0) {
    throw std::runtime_error(fmt::format(
        "{} is not a private folder of this user: no replay cache (serve --replay-cache DIR "
        "chooses one)",
        root.string()));
  }
  return root;
}

}  // namespace

fs::path ReplayCache::CacheDirFor(const std::string& run_dir) const {
  const fs::path own = fs::path(run_dir) / "dashboard";
  if (cache_root_.empty() && (fs::exists(own) ? Writable(own) : Writable(run_dir)))
    return own;  // deleted with the run dir, so it never outlives its run
  // Elsewhere, the folder is the run's, not only its path's: a run dir
  // deleted and run again in the same place gets a new one.
  const std::unique_ptr<RunStore> store =
      RunStore::Open(run_dir, /*read_only=*/true, RunStore::Check::kSchemaOnly);
  const fs::path absolute = fs::weakly_canonical(fs::absolute(run_dir));
  const std::string identity =
      absolute.string() + "\n" + store->run_id() + "\n" + store->started_at();
  const std::string name =
      fmt::format("{}-{:08x}", absolute.filename().string(),
                  static_cast<uint32_t>(HashBytes(std::span(
                      reinterpret_cast<const uint8_t*>(identity.data()), identity.size()))));
  if (!cache_root_.empty())
    return fs::path(cache_root_) / name;
  const fs::path user = UserCacheRoot();
  return (user.empty() ? PrivateTemporaryRoot() : user) / name;
}

std::string ReplayCache::Get(const std::string& run_dir, int generation) {
  MutexLock lock(mutex_);
  const fs::path dir = CacheDirFor(run_dir);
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
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !Writable(dir)) {
      throw std::runtime_error(fmt::format(
          "cannot cache the replay of {} in {}: {} (serve --replay-cache DIR chooses another "
          "folder)",
          run_dir, dir.string(), ec ? ec.message() : "not writable"));
    }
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
