// The master's end of the wire: one ZeroMQ ROUTER that workers connect to,
// with CURVE encryption and an allow-list of worker keys when configured
// (zap_handler.h). With zap_handler.cc, the only ZeroMQ files of the master. Frames that are not one
// well-formed envelope of our version are logged with the peer and dropped
// here (a wrong version is answered); the dispatcher only sees good ones.
// Not thread-safe: the dispatcher's loop owns it.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "common/curve_keys.h"
#include "master/dispatch/scheduler.h"
#include "molecube/v1/wire.pb.h"

namespace zmq {
class context_t;
class socket_t;
}  // namespace zmq

namespace molecube {

struct TransportCounters {
  int64_t received = 0;
  int64_t bad_messages = 0;  // malformed, oversized, multi-frame, wrong version
};

// CURVE for the ROUTER: the master's key pair and the workers it admits.
struct CurveServerConfig {
  CurveKeyPair master;
  std::vector<std::string> allowed_worker_keys;
  // Tests (MasterHooks::zap_fail_after): the handler fails after this many
  // requests, to prove that a dead handler admits nobody.
  std::optional<int> fail_after_requests;
};

class ZapHandler;

class MasterTransport {
 public:
  // Binds; throws std::runtime_error naming the endpoint if it cannot.
  explicit MasterTransport(const std::string& bind_endpoint,
                           const std::optional<CurveServerConfig>& curve = std::nullopt);
  ~MasterTransport();

  // What was actually bound (a "*" port resolved), for workers to connect to.
  const std::string& endpoint() const { return endpoint_; }

  // False when the peer is gone (the caller forgets it) or cannot take more.
  bool Send(const WorkerKey& peer, const v1::Envelope& envelope);

  // Waits up to `timeout` for a frame or for `wake_fd` (if >= 0).
  void Wait(std::chrono::milliseconds timeout, int wake_fd);

  struct Incoming {
    WorkerKey peer;
    v1::Envelope envelope;
  };
  // The next good envelope, if one is waiting.
  std::optional<Incoming> Receive();

  const TransportCounters& counters() const { return counters_; }
  // False once the CURVE handler has failed: the run must stop.
  bool healthy() const;
  int64_t refused_workers() const;
  // A printable name of a peer for the logs (its routing id in hex).
  static std::string PeerName(const WorkerKey& peer);

 private:
  std::string endpoint_;
  std::unique_ptr<zmq::context_t> context_;
  std::unique_ptr<ZapHandler> zap_;
  std::unique_ptr<zmq::socket_t> socket_;
  TransportCounters counters_;
};

}  // namespace molecube
