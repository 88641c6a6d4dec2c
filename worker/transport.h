// The worker's end of the wire: one ZeroMQ DEALER connected to the master's
// ROUTER. The only file of the worker that touches ZeroMQ. Reconnecting
// means a new socket (a new connection and routing id at the master), which
// the service does with back-off. Not thread-safe: the service's I/O thread
// owns it.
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
  explicit WorkerTransport(std::string endpoint);
  ~WorkerTransport();

  const std::string& endpoint() const { return endpoint_; }
  // Closes the current socket, if any, and connects a new one.
  void Reconnect();
  // Closes the socket, waiting up to `linger` for queued messages to leave.
  void Close(std::chrono::milliseconds linger);
  // Queues the envelope; false when the socket cannot take it now.
  bool Send(const v1::Envelope& envelope);

  enum class Event { kTimeout, kMessage, kWake };
  // Waits up to `timeout` for a frame or for `wake_fd` to become readable.
  Event Wait(std::chrono::milliseconds timeout, int wake_fd);
  // One frame, if there is one, decoded; undecodable frames are logged and
  // skipped.
  std::optional<v1::Envelope> Receive();

 private:
  std::string endpoint_;
  std::unique_ptr<zmq::context_t> context_;
  std::unique_ptr<zmq::socket_t> socket_;
};

}  // namespace molecube
