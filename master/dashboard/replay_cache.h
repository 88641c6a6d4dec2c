// Replays of a generation's best creature for the dashboard's 3D view, made
// on demand by a helper process and cached (CacheDirFor says where): the
// master links no Bullet, so `molecube-sim best-G.pbtxt --replay-json
// replay-G.json` (beside this executable) simulates it, the very simulator
// the workers run, and the replay carries its fitness next to the stored one.
#pragma once

#include <filesystem>
#include <string>

#include "common/mutex.h"

namespace molecube {

class ReplayCache {
 public:
  // cache_root: where the replays go (serve --replay-cache); "" for the
  // default, CacheDirFor's.
  ReplayCache(std::string sim_executable, std::string cache_root)
      : sim_(std::move(sim_executable)), cache_root_(std::move(cache_root)) {}

  // Where run_dir's replays are cached: in CACHE_ROOT/NAME-HASH with a cache
  // root; else RUN_DIR/dashboard/ when this user can write the run dir;
  // else the user's cache, $XDG_CACHE_HOME (or ~/.cache)
  // /molecube-evo/replays/NAME-HASH, or the temporary folder's private
  // molecube-evo-replays-UID/NAME-HASH when there is no writable home. NAME
  // is the run dir's name, HASH a hash of its absolute path, its run id and
  // when the run was made: a run made again in the same place gets its own.
  std::filesystem::path CacheDirFor(const std::string& run_dir) const;

  // The replay JSON of `generation`'s best (made first when not cached).
  // Throws InputError for a generation the run does not have, and
  // std::runtime_error when the helper fails.
  std::string Get(const std::string& run_dir, int generation);

 private:
  std::string sim_;
  std::string cache_root_;
  Mutex mutex_;  // one helper at a time: replays are made rarely, never twice at once
};

}  // namespace molecube
