#include "zap_handler.h"

#include <array>
#include <vector>

#include <zmq_addon.hpp>

#include "tankside/core/logging/logger.h"

namespace tankside::net {

ZapHandler::ZapHandler(zmq::context_t& context, std::set<std::string> allowed_z85)
    : socket_(context, zmq::socket_type::rep), allowed_(std::move(allowed_z85)) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.bind("inproc://zeromq.zap.01");
  thread_ = std::thread([this] { run(); });
}

ZapHandler::~ZapHandler() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void ZapHandler::run() {
  while (!stop_) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, std::chrono::milliseconds(50));
      if ((item.revents & ZMQ_POLLIN) == 0) continue;
      std::vector<zmq::message_t> request;
      if (!zmq::recv_multipart(socket_, std::back_inserter(request))) continue;
      // version, request id, domain, address, identity, mechanism, credentials...
      std::string status = "400";
      std::string text = "malformed ZAP request";
      std::string user;
      std::string address = request.size() > 3 ? request[3].to_string() : "?";
      if (request.size() >= 6 && request[0].to_string() == "1.0") {
        const std::string mechanism = request[5].to_string();
        if (mechanism == "CURVE" && request.size() >= 7 && request[6].size() == 32) {
          std::array<char, 41> z85{};
          zmq_z85_encode(z85.data(), static_cast<const std::uint8_t*>(request[6].data()), 32);
          user.assign(z85.data(), 40);
          if (allowed_.count(user) != 0) {
            status = "200";
            text = "OK";
          } else {
            text = "public key not on the vehicle's allow-list";
          }
        } else {
          text = "mechanism " + mechanism + " refused: this vehicle needs CURVE";
        }
      }
      if (status == "200") {
        ++allowed_count_;
        core::processLogger().info("link", "station " + address + " key " + user + " allowed in");
      } else {
        ++refused_count_;
        core::processLogger().logEvery("link.zap", std::chrono::seconds(1), core::LogLevel::kWarning, "link",
                                       "refused station at " + address + (user.empty() ? "" : " key " + user) +
                                           ": " + text);
      }
      const std::string request_id = request.size() > 1 ? request[1].to_string() : "";
      std::array<zmq::const_buffer, 6> reply = {zmq::str_buffer("1.0"), zmq::buffer(request_id),
                                                zmq::buffer(status), zmq::buffer(text),
                                                zmq::buffer(user), zmq::str_buffer("")};
      zmq::send_multipart(socket_, reply);
    } catch (const zmq::error_t& e) {
      if (e.num() == ETERM) return;
      core::processLogger().logEvery("link.zap.error", std::chrono::seconds(1), core::LogLevel::kError, "link",
                                     std::string("authentication handler: ") + e.what());
    }
  }
}

}  // namespace tankside::net
