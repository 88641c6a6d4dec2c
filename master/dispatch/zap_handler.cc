#include "master/dispatch/zap_handler.h"

#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "common/curve_keys.h"

namespace molecube {

ZapHandler::ZapHandler(zmq::context_t& context, std::set<std::string> allowed_z85_keys,
                       std::optional<int> fail_after_requests)
    : allowed_(std::move(allowed_z85_keys)), fail_after_requests_(fail_after_requests) {
  thread_ = std::thread([this, &context] {
    Serve(context);
  });
  // The handler must be bound before the ROUTER binds (RFC 27).
  while (!bound_ && !failed_)
    std::this_thread::yield();
  if (failed_) {
    thread_.join();
    throw std::runtime_error("the CURVE authentication handler could not start");
  }
}

ZapHandler::~ZapHandler() {
  stop_ = true;
  if (thread_.joinable())
    thread_.join();
}

void ZapHandler::Serve(zmq::context_t& context) {
  try {
    zmq::socket_t socket(context, zmq::socket_type::rep);
    socket.set(zmq::sockopt::linger, 0);
    socket.bind("inproc://zeromq.zap.01");
    bound_ = true;
    int64_t requests = 0;
    while (!stop_) {
      zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, std::chrono::milliseconds(100));
      if (!(item.revents & ZMQ_POLLIN))
        continue;
      std::vector<zmq::message_t> request;
      (void)zmq::recv_multipart(socket, std::back_inserter(request));
      if (fail_after_requests_ && ++requests > *fail_after_requests_) {
        throw std::runtime_error("failing as told (fail_after_requests)");
      }
      // version, request id, domain, address, identity, mechanism, credentials...
      if (request.size() < 6)
        throw std::runtime_error("a malformed ZAP request");
      const std::string domain = request[2].to_string();
      const std::string address = request[3].to_string();
      const std::string mechanism = request[5].to_string();
      std::string key = "(none)";
      bool allowed = false;
      if (mechanism == "CURVE" && request.size() >= 7 && request[6].size() == 32) {
        char z85[41] = {};
        zmq_z85_encode(z85, static_cast<const uint8_t*>(request[6].data()), 32);
        key = z85;
        allowed = domain == kZapDomain && allowed_.contains(key);
      }
      if (!allowed) {
        ++refused_;
        spdlog::warn("refused a worker from {} with key {} ({}): not in the allow-list", address,
                     key, mechanism);
      }
      const std::string user = allowed ? key : "";
      std::array<zmq::const_buffer, 6> reply = {
          zmq::buffer(std::string_view("1.0")),
          zmq::buffer(request[1].data(), request[1].size()),
          zmq::buffer(std::string_view(allowed ? "200" : "400")),
          zmq::buffer(std::string_view(allowed ? "OK" : "key not allowed")),
          zmq::buffer(user),
          zmq::const_buffer()};
      zmq::send_multipart(socket, reply);
    }
  } catch (const std::exception& e) {
    spdlog::critical(
        "the CURVE authentication handler failed: {}; no worker is admitted from now "
        "on, and the run stops",
        e.what());
    failed_ = true;
  }
}

CurveKeyPair NewCurveKeyPair() {
  if (!zmq_has("curve"))
    throw std::runtime_error("this libzmq has no CURVE support");
  char public_key[41] = {}, secret_key[41] = {};
  if (zmq_curve_keypair(public_key, secret_key) != 0) {
    throw std::runtime_error(fmt::format("zmq_curve_keypair: {}", zmq_strerror(zmq_errno())));
  }
  return {public_key, secret_key};
}

}  // namespace molecube
