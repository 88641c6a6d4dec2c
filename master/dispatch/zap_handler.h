// CURVE authentication of workers: a ZAP handler (ZeroMQ's authentication
// protocol, RFC 27) that admits only the public keys of an allow-list. It
// binds inproc://zeromq.zap.01 in the transport's context before the
// ROUTER binds, answers on its own thread, and logs every refused key with
// the peer's address. The ROUTER sets ZMQ_ZAP_ENFORCE_DOMAIN, so without a
// running handler libzmq admits nobody; a handler that fails marks itself
// failed, and the worker pool ends the run. With transport.cc, the only
// ZeroMQ files of the master.
#pragma once

#include <atomic>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "common/curve_keys.h"

namespace zmq {
class context_t;
}  // namespace zmq

namespace molecube {

inline constexpr const char* kZapDomain = "molecube";

class ZapHandler {
 public:
  // fail_after_requests (tests only): fail after this many requests.
  ZapHandler(zmq::context_t& context, std::set<std::string> allowed_z85_keys,
             std::optional<int> fail_after_requests = std::nullopt);
  ~ZapHandler();  // stops the thread
  ZapHandler(const ZapHandler&) = delete;
  ZapHandler& operator=(const ZapHandler&) = delete;

  bool failed() const { return failed_; }
  int64_t refused() const { return refused_; }

 private:
  void Serve(zmq::context_t& context);
  std::set<std::string> allowed_;
  std::optional<int> fail_after_requests_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::atomic<bool> bound_{false};
  std::atomic<int64_t> refused_{0};
  std::thread thread_;
};

// Makes a new key pair (zmq_curve_keypair); throws std::runtime_error when
// libzmq has no CURVE.
CurveKeyPair NewCurveKeyPair();

}  // namespace molecube
