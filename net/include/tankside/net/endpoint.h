#pragma once
// Addresses of the vehicle link. The link speaks ZeroMQ over TCP; an endpoint is written as
// the user types it ("tcp://192.168.2.2:5600", "localhost:5600", or a bare port "5600") and
// is checked here before any socket exists, so a typo is reported, not retried forever.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tankside::net {

class EndpointError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Endpoint {
  std::string host;  // name or IPv4/IPv6 literal (without brackets); "*" when binding to all
  std::uint16_t port = 0;

  // "tcp://HOST:PORT", IPv6 literals in brackets, as ZeroMQ expects it.
  std::string toZmqAddress() const;
  bool operator==(const Endpoint&) const = default;
};

// Accepts "tcp://host:port", "host:port", "[v6]:port" and "port" (host defaults to
// `default_host`). Throws EndpointError naming the text and what is wrong with it.
Endpoint parseEndpoint(std::string_view text, std::string_view default_host = "localhost");

}  // namespace tankside::net
