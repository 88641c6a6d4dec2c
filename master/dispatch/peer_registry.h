// Who the worker pool is talking to: the connected workers (by transport
// key), when each was last heard, and the verdicts against worker ids that
// outlive a connection (strikes from verification, bans). Pure bookkeeping:
// the caller passes `now` and acts on what it returns.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/evaluation.h"
#include "master/dispatch/scheduler.h"
#include "molecube/v1/wire.pb.h"

namespace molecube {

class PeerRegistry {
 public:
  static constexpr int kStrikesToBan = 2;

  struct Peer {
    std::string worker_id;
    SteadyTime last_heard;
    std::set<uint64_t> sim_configs_sent;  // hashes of the sim configs it was sent
    int capacity = 0;
    // Until its calibration agrees with the run's physics (physics_check.h)
    // a peer is not in the scheduler: the credit it grants waits here.
    bool admitted = false;
    int pending_credit = 0;
    // Per calibration item, every run's in turn (a campaign calibrates for each).
    std::vector<std::optional<EvaluationResult>> calibration;
  };

  // Why a hello cannot be admitted, if it cannot: the error to send.
  struct Refusal {
    v1::Error::Code code;
    std::string reason;
  };
  std::optional<Refusal> CheckHello(const v1::Hello& hello) const;

  // The peer joins, not admitted yet (or says hello again, and starts
  // over: the result is false then).
  bool Join(const WorkerKey& key, const std::string& worker_id, int capacity, SteadyTime now);
  Peer* Find(const WorkerKey& key);
  void Heard(const WorkerKey& key, SteadyTime now);
  void Remove(const WorkerKey& key) { peers_.erase(key); }
  const std::map<WorkerKey, Peer>& peers() const { return peers_; }
  bool empty() const { return peers_.empty(); }

  // Peers not heard for longer than `liveness`, with their silence in s.
  std::vector<std::pair<WorkerKey, double>> Silent(SteadyTime now,
                                                   std::chrono::milliseconds liveness) const;
  // The connections of a worker id (a worker may reconnect under a new key).
  std::vector<WorkerKey> KeysOf(const std::string& worker_id) const;

  // A strike against a worker id; returns its strikes so far. At
  // kStrikesToBan it is banned: CheckHello refuses it from then on.
  int Strike(const std::string& worker_id);
  bool banned(const std::string& worker_id) const { return banned_.contains(worker_id); }
  // Worker ids with at least one strike.
  int suspects() const { return static_cast<int>(strikes_.size()); }

 private:
  std::map<WorkerKey, Peer> peers_;
  std::map<std::string, int> strikes_;
  std::set<std::string> banned_;
};

}  // namespace molecube
