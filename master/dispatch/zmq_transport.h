// The real transport: one ZeroMQ ROUTER that workers connect to, with CURVE
// encryption and an allow-list of worker keys when configured
// (zap_handler.h). With zap_handler.cc, the only ZeroMQ files of the master.
// Not thread-safe: the worker pool's loop owns it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/curve_keys.h"
#include "master/dispatch/transport.h"

namespace zmq {
class context_t;
class socket_t;
}  // namespace zmq

namespace molecube {

// CURVE for the ROUTER: the master's key pair and the workers it admits.
struct CurveServerConfig {
  CurveKeyPair master;
  std::vector<std::string> allowed_worker_keys;
  // Tests (MasterHooks::zap_fail_after): the handler fails after this many
  // requests, to prove that a dead handler admits nobody.
  std::optional<int> fail_after_requests;
};

class ZapHandler;

class ZmqTransport : public Transport {
 public:
  // Binds; throws std::runtime_error naming the endpoint if it cannot.
  explicit ZmqTransport(const std::string& bind_endpoint,
                        const std::optional<CurveServerConfig>& curve = std::nullopt);
  ~ZmqTransport() override;

  const std::string& endpoint() const override { return endpoint_; }
  bool Send(const WorkerKey& peer, const v1::Envelope& envelope) override;
  void Wait(std::chrono::milliseconds timeout, int wake_fd) override;
  std::optional<Incoming> Receive() override;
  TransportCounters counters() const override { return counters_; }
  bool healthy() const override;
  int64_t refused_workers() const;

 private:
  std::string endpoint_;
  std::unique_ptr<zmq::context_t> context_;
  std::unique_ptr<ZapHandler> zap_;
  std::unique_ptr<zmq::socket_t> socket_;
  TransportCounters counters_;
};

}  // namespace molecube
