// The worker's end of the wire, as the service sees it: envelopes to and
// from one master, and the state of the connection. The real one is
// ZmqWorkerTransport (zmq_worker_transport.h); the service's unit tests put
// an in-process fake master behind this interface (tests/worker/fake_master.h).
// Not thread-safe: the service's I/O thread owns it.
#pragma once

#include <chrono>
#include <optional>

#include "common/clock.h"
#include "molecube/v1/wire.pb.h"

namespace molecube {

class WorkerTransport {
 public:
  virtual ~WorkerTransport() = default;

  // Connections made so far (1 after the first connect, +1 per reconnect),
  // whether one is up now, and since when it is down.
  virtual int connections() const = 0;
  virtual bool connected() const = 0;
  virtual SteadyTime down_since() const = 0;

  // Closes the connection, waiting up to `linger` for queued messages to leave.
  virtual void Close(std::chrono::milliseconds linger) = 0;
  // Queues the envelope; false when it cannot be taken now.
  virtual bool Send(const v1::Envelope& envelope) = 0;
  // Waits up to `timeout` for a message or for `wake_fd` to become
  // readable, then takes note of connection events.
  virtual void Wait(std::chrono::milliseconds timeout, int wake_fd) = 0;
  // The next message, if one is waiting; undecodable frames are logged and
  // skipped.
  virtual std::optional<v1::Envelope> Receive() = 0;
};

}  // namespace molecube
