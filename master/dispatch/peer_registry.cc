#include "master/dispatch/peer_registry.h"

#include <fmt/format.h>

#include "common/wire.h"

namespace molecube {

std::optional<PeerRegistry::Refusal> PeerRegistry::CheckHello(const v1::Hello& hello) const {
  if (hello.protocol_version() != kProtocolVersion) {
    return Refusal{v1::Error::WRONG_VERSION,
                   fmt::format("this master speaks protocol version {}, the worker's hello says {}",
                               kProtocolVersion, hello.protocol_version())};
  }
  if (hello.capacity() < 1 || hello.capacity() > 100000 || hello.threads() < 1) {
    return Refusal{v1::Error::BAD_MESSAGE,
                   fmt::format("capacity must be in [1, 100000] and threads >= 1; the hello says "
                               "capacity {}, {} threads",
                               hello.capacity(), hello.threads())};
  }
  if (banned(hello.worker_id())) {
    return Refusal{v1::Error::BAD_MESSAGE,
                   "this worker was dropped from the run: its results were contradicted by others"};
  }
  return std::nullopt;
}

bool PeerRegistry::Join(const WorkerKey& key, const std::string& worker_id, int capacity,
                        SteadyTime now) {
  const bool fresh = !peers_.contains(key);
  Peer peer;
  peer.worker_id = worker_id;
  peer.last_heard = now;
  peer.capacity = capacity;
  peers_[key] = std::move(peer);
  return fresh;
}

PeerRegistry::Peer* PeerRegistry::Find(const WorkerKey& key) {
  auto it = peers_.find(key);
  return it == peers_.end() ? nullptr : &it->second;
}

void PeerRegistry::Heard(const WorkerKey& key, SteadyTime now) {
  if (Peer* peer = Find(key))
    peer->last_heard = now;
}

std::vector<std::pair<WorkerKey, double>> PeerRegistry::Silent(
    SteadyTime now, std::chrono::milliseconds liveness) const {
  std::vector<std::pair<WorkerKey, double>> silent;
  for (const auto& [key, peer] : peers_) {
    if (now - peer.last_heard > liveness) {
      silent.emplace_back(key, std::chrono::duration<double>(now - peer.last_heard).count());
    }
  }
  return silent;
}

std::vector<WorkerKey> PeerRegistry::KeysOf(const std::string& worker_id) const {
  std::vector<WorkerKey> keys;
  for (const auto& [key, peer] : peers_) {
    if (peer.worker_id == worker_id)
      keys.push_back(key);
  }
  return keys;
}

int PeerRegistry::Strike(const std::string& worker_id) {
  const int strikes = ++strikes_[worker_id];
  if (strikes >= kStrikesToBan)
    banned_.insert(worker_id);
  return strikes;
}

}  // namespace molecube
