#include "worker/transport.h"

#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/wire.h"

namespace molecube {

WorkerTransport::WorkerTransport(std::string endpoint)
    : endpoint_(std::move(endpoint)), context_(std::make_unique<zmq::context_t>(1)) {}

WorkerTransport::~WorkerTransport() {
  socket_.reset();
  context_->close();
}

void WorkerTransport::Reconnect() {
  socket_ = std::make_unique<zmq::socket_t>(*context_, zmq::socket_type::dealer);
  // Never block exit on unsent messages: the master re-queues what is lost.
  socket_->set(zmq::sockopt::linger, 0);
  // libzmq drops a peer that sends more than this; our own check logs.
  socket_->set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(2 * kMaxMessageBytes));
  // The service reconnects with its own back-off; libzmq's own reconnect
  // of a socket stays quick for a brief glitch.
  socket_->set(zmq::sockopt::reconnect_ivl, 100);
  socket_->set(zmq::sockopt::reconnect_ivl_max, 1000);
  socket_->set(zmq::sockopt::sndhwm, 10000);
  socket_->set(zmq::sockopt::rcvhwm, 10000);
  socket_->connect(endpoint_);
}

void WorkerTransport::Close(std::chrono::milliseconds linger) {
  if (!socket_) return;
  socket_->set(zmq::sockopt::linger, static_cast<int>(linger.count()));
  socket_.reset();
}

bool WorkerTransport::Send(const v1::Envelope& envelope) {
  const std::string bytes = EncodeEnvelope(envelope);
  try {
    return socket_->send(zmq::buffer(bytes), zmq::send_flags::dontwait).has_value();
  } catch (const zmq::error_t& e) {
    spdlog::warn("send to {} failed: {}", endpoint_, e.what());
    return false;
  }
}

WorkerTransport::Event WorkerTransport::Wait(std::chrono::milliseconds timeout, int wake_fd) {
  zmq::pollitem_t items[] = {{socket_->handle(), 0, ZMQ_POLLIN, 0}, {nullptr, wake_fd, ZMQ_POLLIN, 0}};
  try {
    zmq::poll(items, 2, timeout);
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
    return Event::kWake;  // a signal: the service checks its flags
  }
  if (items[1].revents & ZMQ_POLLIN) return Event::kWake;
  if (items[0].revents & ZMQ_POLLIN) return Event::kMessage;
  return Event::kTimeout;
}

std::optional<v1::Envelope> WorkerTransport::Receive() {
  while (true) {
    zmq::message_t frame;
    if (!socket_->recv(frame, zmq::recv_flags::dontwait)) return std::nullopt;
    bool more = frame.more();
    while (more) {  // our protocol is one frame; drain and drop the rest
      zmq::message_t extra;
      (void)socket_->recv(extra, zmq::recv_flags::dontwait);
      more = extra.more();
    }
    v1::Envelope envelope;
    std::string error;
    if (DecodeEnvelope(frame.to_string_view(), &envelope, &error)) return envelope;
    spdlog::warn("dropped a message from the master at {}: {}", endpoint_, error);
  }
}

}  // namespace molecube
