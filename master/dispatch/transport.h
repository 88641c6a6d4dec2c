// The master's end of the wire, as the worker pool sees it: envelopes to and
// from workers named by a WorkerKey. The real one is ZmqTransport
// (zmq_transport.h); unit tests put an in-process fake behind this interface
// (tests/master/fake_transport.h), so the pool's logic is tested
// without sockets. Frames that are not one well-formed envelope of our
// version never reach the pool: the transport drops them (counted).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "master/dispatch/scheduler.h"
#include "molecube/v1/wire.pb.h"

namespace molecube {

struct TransportCounters {
  int64_t received = 0;
  int64_t bad_messages = 0;  // malformed, oversized, multi-frame, wrong version
};

class Transport {
 public:
  virtual ~Transport() = default;

  // Where workers connect to (a "*" port resolved).
  virtual const std::string& endpoint() const = 0;
  // False when the peer is gone (the caller forgets it) or cannot take more.
  virtual bool Send(const WorkerKey& peer, const v1::Envelope& envelope) = 0;
  // Waits up to `timeout` for a message or for `wake_fd` (if >= 0).
  virtual void Wait(std::chrono::milliseconds timeout, int wake_fd) = 0;
  struct Incoming {
    WorkerKey peer;
    v1::Envelope envelope;
  };
  // The next good envelope, if one is waiting.
  virtual std::optional<Incoming> Receive() = 0;

  virtual TransportCounters counters() const = 0;
  // False once the transport can no longer tell who is admitted (the CURVE
  // handler failed): the run must stop.
  virtual bool healthy() const = 0;
};

// A printable name of a peer for the logs (its routing id in hex).
std::string PeerName(const WorkerKey& peer);

}  // namespace molecube
