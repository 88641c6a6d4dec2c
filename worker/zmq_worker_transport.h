// The worker's end of the wire over ZeroMQ: one DEALER connected to the
// master's ROUTER for the life of the process. The only file of the worker
// that touches ZeroMQ. libzmq heartbeats the connection (answered by the
// master's I/O thread even while the master is busy breeding or saving),
// drops it when the master stops answering, and reconnects 1 s, 2 s, ...
// 32 s apart; a socket monitor counts every (re)connect, so the service
// can say hello again.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "worker/transport.h"

namespace zmq {
class context_t;
class socket_t;
}  // namespace zmq

namespace molecube {

class ZmqWorkerTransport : public WorkerTransport {
 public:
  // Z85 keys, all three or none (plain).
  struct Curve {
    std::string public_key, secret_key, server_key;
  };
  // Connects (asynchronously: see connections()). `heartbeat` is the
  // connection heartbeat interval, `timeout` how long without traffic
  // before the connection counts as dead. down_since() is by `clock`
  // (the service's), which must outlive the transport.
  ZmqWorkerTransport(std::string endpoint, std::chrono::milliseconds heartbeat,
                     std::chrono::milliseconds timeout, const std::optional<Curve>& curve,
                     const Clock& clock);
  ~ZmqWorkerTransport() override;

  int connections() const override;
  bool connected() const override;
  SteadyTime down_since() const override;
  void Close(std::chrono::milliseconds linger) override;
  bool Send(const v1::Envelope& envelope) override;
  void Wait(std::chrono::milliseconds timeout, int wake_fd) override;
  std::optional<v1::Envelope> Receive() override;

 private:
  class Monitor;
  std::string endpoint_;
  std::unique_ptr<zmq::context_t> context_;
  std::unique_ptr<zmq::socket_t> socket_;
  std::unique_ptr<Monitor> monitor_;
};

}  // namespace molecube
