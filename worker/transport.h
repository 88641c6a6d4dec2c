// The worker's end of the wire: one ZeroMQ DEALER connected to the master's
// ROUTER for the life of the process. The only file of the worker that
// touches ZeroMQ. libzmq heartbeats the connection (answered by the
// master's I/O thread even while the master is busy breeding or saving),
// drops it when the master stops answering, and reconnects 1 s, 2 s, ...
// 32 s apart; a socket monitor tells the service about every (re)connect,
// so it can say hello again. Not thread-safe: the service's I/O thread owns it.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "molecube/v1/wire.pb.h"

namespace zmq {
class context_t;
class socket_t;
}  // namespace zmq

namespace molecube {

class WorkerTransport {
 public:
  // Connects (asynchronously: see connections()). `heartbeat` is the
  // connection heartbeat interval, `timeout` how long without traffic
  // before the connection counts as dead.
  // curve_*: Z85 keys, all three or none (plain).
  struct Curve {
    std::string public_key, secret_key, server_key;
  };
  WorkerTransport(std::string endpoint, std::chrono::milliseconds heartbeat,
                  std::chrono::milliseconds timeout, const std::optional<Curve>& curve);
  ~WorkerTransport();

  const std::string& endpoint() const { return endpoint_; }
  // Connections made so far (1 after the first connect, +1 per reconnect),
  // whether one is up now, and since when it is down.
  int connections() const;
  bool connected() const;
  std::chrono::steady_clock::time_point down_since() const;

  // Closes the socket, waiting up to `linger` for queued messages to leave.
  void Close(std::chrono::milliseconds linger);
  // Queues the envelope; false when the socket cannot take it now.
  bool Send(const v1::Envelope& envelope);

  // Waits up to `timeout` for a frame or for `wake_fd` to become readable,
  // then takes note of connection events.
  void Wait(std::chrono::milliseconds timeout, int wake_fd);
  // One frame, if there is one, decoded; undecodable frames are logged and
  // skipped.
  std::optional<v1::Envelope> Receive();

 private:
  class Monitor;
  std::string endpoint_;
  std::unique_ptr<zmq::context_t> context_;
  std::unique_ptr<zmq::socket_t> socket_;
  std::unique_ptr<Monitor> monitor_;
};

}  // namespace molecube
