// Replays of a generation's best creature for the dashboard's 3D view, made
// on demand by a helper process and cached in RUN_DIR/dashboard/: the
// master links no Bullet, so `molecube-sim best-G.pbtxt --replay-json
// replay-G.json` (beside this executable) simulates it, the very simulator
// the workers run, and the replay carries its fitness next to the stored one.
#pragma once

#include <mutex>
#include <string>

namespace molecube {

class ReplayCache {
 public:
  explicit ReplayCache(std::string sim_executable) : sim_(std::move(sim_executable)) {}

  // The replay JSON of `generation`'s best (made first when not cached).
  // Throws InputError for a generation the run does not have, and
  // std::runtime_error when the helper fails.
  std::string Get(const std::string& run_dir, int generation);

 private:
  std::string sim_;
  std::mutex mutex_;  // one helper at a time: replays are made rarely, never twice at once
};

}  // namespace molecube
