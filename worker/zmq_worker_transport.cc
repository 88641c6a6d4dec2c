#include "worker/zmq_worker_transport.h"

#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/wire.h"

namespace molecube {

class ZmqWorkerTransport::Monitor : public zmq::monitor_t {
 public:
  explicit Monitor(const Clock& clock) : clock_(clock), down_since(clock.Now()) {}
  const Clock& clock_;
  int connections = 0;
  bool connected = false;
  SteadyTime down_since;

 private:
  void on_event_connected(const zmq_event_t&, const char*) override {
    ++connections;
    connected = true;
  }
  void on_event_disconnected(const zmq_event_t&, const char*) override {
    connected = false;
    down_since = clock_.Now();
  }
};

ZmqWorkerTransport::ZmqWorkerTransport(std::string endpoint, std::chrono::milliseconds heartbeat,
                                       std::chrono::milliseconds timeout,
                                       const std::optional<Curve>& curve, const Clock& clock)
    : endpoint_(std::move(endpoint)), context_(std::make_unique<zmq::context_t>(1)) {
  socket_ = std::make_unique<zmq::socket_t>(*context_, zmq::socket_type::dealer);
  if (curve) {
    socket_->set(zmq::sockopt::curve_serverkey, curve->server_key);
    socket_->set(zmq::sockopt::curve_publickey, curve->public_key);
    socket_->set(zmq::sockopt::curve_secretkey, curve->secret_key);
  }
  // Never block exit on unsent messages: the master re-queues what is lost.
  socket_->set(zmq::sockopt::linger, 0);
  // libzmq drops a peer that sends more than this; our own check logs.
  socket_->set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(2 * kMaxMessageBytes));
  socket_->set(zmq::sockopt::reconnect_ivl, 1000);
  socket_->set(zmq::sockopt::reconnect_ivl_max, 32000);
  socket_->set(zmq::sockopt::heartbeat_ivl, static_cast<int>(heartbeat.count()));
  socket_->set(zmq::sockopt::heartbeat_timeout, static_cast<int>(timeout.count()));
  socket_->set(zmq::sockopt::sndhwm, 10000);
  socket_->set(zmq::sockopt::rcvhwm, 10000);
  monitor_ = std::make_unique<Monitor>(clock);
  monitor_->init(*socket_, "inproc://worker-connection-monitor",
                 ZMQ_EVENT_CONNECTED | ZMQ_EVENT_DISCONNECTED);
  socket_->connect(endpoint_);
}

ZmqWorkerTransport::~ZmqWorkerTransport() {
  monitor_.reset();
  socket_.reset();
  context_->close();
}

int ZmqWorkerTransport::connections() const {
  return monitor_->connections;
}
bool ZmqWorkerTransport::connected() const {
  return monitor_->connected;
}
SteadyTime ZmqWorkerTransport::down_since() const {
  return monitor_->down_since;
}

void ZmqWorkerTransport::Close(std::chrono::milliseconds linger) {
  if (!socket_)
    return;
  socket_->set(zmq::sockopt::linger, static_cast<int>(linger.count()));
  monitor_->abort();
  socket_->close();
}

bool ZmqWorkerTransport::Send(const v1::Envelope& envelope) {
  const std::string bytes = EncodeEnvelope(envelope);
  try {
    return socket_->send(zmq::buffer(bytes), zmq::send_flags::dontwait).has_value();
  } catch (const zmq::error_t& e) {
    spdlog::warn("send to {} failed: {}", endpoint_, e.what());
    return false;
  }
}

void ZmqWorkerTransport::Wait(std::chrono::milliseconds timeout, int wake_fd) {
  zmq::pollitem_t items[] = {{socket_->handle(), 0, ZMQ_POLLIN, 0},
                             {nullptr, wake_fd, ZMQ_POLLIN, 0}};
  try {
    zmq::poll(items, 2, timeout);
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR)
      throw;  // a signal: the service checks its flags
  }
  while (monitor_->check_event(0)) {
  }
}

std::optional<v1::Envelope> ZmqWorkerTransport::Receive() {
  while (true) {
    zmq::message_t frame;
    if (!socket_->recv(frame, zmq::recv_flags::dontwait))
      return std::nullopt;
    bool more = frame.more();
    while (more) {  // our protocol is one frame; drain and drop the rest
      zmq::message_t extra;
      (void)socket_->recv(extra, zmq::recv_flags::dontwait);
      more = extra.more();
    }
    v1::Envelope envelope;
    std::string error;
    if (DecodeEnvelope(frame.to_string_view(), &envelope, &error))
      return envelope;
    spdlog::warn("dropped a message from the master at {}: {}", endpoint_, error);
  }
}

}  // namespace molecube
