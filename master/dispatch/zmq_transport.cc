#include "master/dispatch/zmq_transport.h"

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/wire.h"
#include "master/dispatch/zap_handler.h"

namespace molecube {

// Option 93 is in the draft part of zmq.h; Debian's libzmq 4.3.4 honours it.
#ifndef ZMQ_ZAP_ENFORCE_DOMAIN
#define ZMQ_ZAP_ENFORCE_DOMAIN 93
#endif

ZmqTransport::ZmqTransport(const std::string& bind_endpoint,
                           const std::optional<CurveServerConfig>& curve)
    : context_(std::make_unique<zmq::context_t>(1)) {
  if (curve) {
    zap_ = std::make_unique<ZapHandler>(
        *context_,
        std::set<std::string>(curve->allowed_worker_keys.begin(), curve->allowed_worker_keys.end()),
        curve->fail_after_requests);
  }
  socket_ = std::make_unique<zmq::socket_t>(*context_, zmq::socket_type::router);
  if (curve) {
    socket_->set(zmq::sockopt::curve_server, 1);
    socket_->set(zmq::sockopt::curve_secretkey, curve->master.secret_key);
    socket_->set(zmq::sockopt::zap_domain, kZapDomain);
    // Without this, libzmq admits any key when no handler answers.
    const int enforce = 1;
    if (zmq_setsockopt(socket_->handle(), ZMQ_ZAP_ENFORCE_DOMAIN, &enforce, sizeof enforce) != 0) {
      throw std::runtime_error(
          fmt::format("ZMQ_ZAP_ENFORCE_DOMAIN: {}", zmq_strerror(zmq_errno())));
    }
  }
  socket_->set(zmq::sockopt::linger, 0);
  // Sending to a peer that is gone fails instead of vanishing silently.
  socket_->set(zmq::sockopt::router_mandatory, 1);
  // A hard cap against memory exhaustion; frames between kMaxMessageBytes
  // and this are received and refused with a log line.
  socket_->set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(2 * kMaxMessageBytes));
  socket_->set(zmq::sockopt::sndhwm, 100000);
  socket_->set(zmq::sockopt::rcvhwm, 100000);
  // Connection-level heartbeats close dead TCP connections; worker
  // liveness itself is judged from our own heartbeat messages.
  socket_->set(zmq::sockopt::heartbeat_ivl, 1000);
  socket_->set(zmq::sockopt::heartbeat_timeout, 5000);
  try {
    socket_->bind(bind_endpoint);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error(fmt::format("cannot bind {}: {}", bind_endpoint, e.what()));
  }
  endpoint_ = socket_->get(zmq::sockopt::last_endpoint);
}

bool ZmqTransport::healthy() const {
  return !zap_ || !zap_->failed();
}
int64_t ZmqTransport::refused_workers() const {
  return zap_ ? zap_->refused() : 0;
}

ZmqTransport::~ZmqTransport() {
  socket_.reset();
  zap_.reset();
  context_->close();
  // libzmq leaves an ipc endpoint's socket file behind; it is ours (the run
  // dir is locked to this master), and a stale one only confuses a reader.
  if (endpoint_.starts_with("ipc://")) {
    std::error_code ignored;
    std::filesystem::remove(endpoint_.substr(6), ignored);
  }
}

std::string PeerName(const WorkerKey& peer) {
  std::string hex;
  for (unsigned char c : peer)
    hex += fmt::format("{:02x}", c);
  return hex;
}

bool ZmqTransport::Send(const WorkerKey& peer, const v1::Envelope& envelope) {
  const std::string bytes = EncodeEnvelope(envelope);
  try {
    if (!socket_->send(zmq::buffer(peer), zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
      return false;
    }
    return socket_->send(zmq::buffer(bytes), zmq::send_flags::dontwait).has_value();
  } catch (const zmq::error_t& e) {
    if (e.num() != EHOSTUNREACH)
      spdlog::warn("send to peer {}: {}", PeerName(peer), e.what());
    return false;
  }
}

void ZmqTransport::Wait(std::chrono::milliseconds timeout, int wake_fd) {
  zmq::pollitem_t items[] = {{socket_->handle(), 0, ZMQ_POLLIN, 0},
                             {nullptr, wake_fd, ZMQ_POLLIN, 0}};
  try {
    zmq::poll(items, wake_fd >= 0 ? 2 : 1, timeout);
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR)
      throw;
  }
}

std::optional<ZmqTransport::Incoming> ZmqTransport::Receive() {
  while (true) {
    zmq::message_t identity;
    if (!socket_->recv(identity, zmq::recv_flags::dontwait))
      return std::nullopt;
    Incoming in{identity.to_string(), {}};
    std::vector<zmq::message_t> frames;
    bool more = identity.more();
    while (more) {
      zmq::message_t frame;
      (void)socket_->recv(frame, zmq::recv_flags::dontwait);
      more = frame.more();
      frames.push_back(std::move(frame));
    }
    ++counters_.received;
    if (frames.size() != 1) {
      ++counters_.bad_messages;
      spdlog::warn("dropped a message of {} frames from peer {} (the protocol uses 1)",
                   frames.size(), PeerName(in.peer));
      continue;
    }
    std::string error;
    if (!DecodeEnvelope(frames[0].to_string_view(), &in.envelope, &error)) {
      ++counters_.bad_messages;
      spdlog::warn("dropped {} from peer {}", error, PeerName(in.peer));
      continue;
    }
    if (in.envelope.protocol_version() != kProtocolVersion) {
      ++counters_.bad_messages;
      spdlog::warn("peer {} speaks protocol version {}; this master speaks {}: refused",
                   PeerName(in.peer), in.envelope.protocol_version(), kProtocolVersion);
      v1::Envelope reply;
      reply.mutable_error()->set_code(v1::Error::WRONG_VERSION);
      reply.mutable_error()->set_reason(
          fmt::format("this master speaks protocol version {}, the worker {}", kProtocolVersion,
                      in.envelope.protocol_version()));
      Send(in.peer, reply);
      continue;
    }
    return in;
  }
}

}  // namespace molecube
