#include "tankside/net/endpoint.h"

#include <charconv>

namespace tankside::net {

namespace {

bool isHostCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '.' || c == '_';
}

std::uint16_t parsePort(std::string_view digits, std::string_view whole) {
  unsigned value = 0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (digits.empty() || ec != std::errc() || ptr != end || value == 0 || value > 65535) {
    throw EndpointError("endpoint '" + std::string(whole) + "': port '" + std::string(digits) +
                        "' is not a number from 1 to 65535");
  }
  return static_cast<std::uint16_t>(value);
}

}  // namespace

std::string Endpoint::toZmqAddress() const {
  const bool v6 = host.find(':') != std::string::npos;
  return "tcp://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Endpoint parseEndpoint(std::string_view text, std::string_view default_host) {
  std::string_view rest = text;
  if (const auto scheme = rest.find("://"); scheme != std::string_view::npos) {
    if (rest.substr(0, scheme) != "tcp") {
      throw EndpointError("endpoint '" + std::string(text) + "': only tcp:// is supported");
    }
    rest.remove_prefix(scheme + 3);
  }
  if (rest.empty()) throw EndpointError("endpoint is empty");

  Endpoint endpoint;
  if (rest.front() == '[') {
    const auto close = rest.find(']');
    if (close == std::string_view::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
      throw EndpointError("endpoint '" + std::string(text) + "': expected [IPv6]:PORT");
    }
    endpoint.host = std::string(rest.substr(1, close - 1));
    endpoint.port = parsePort(rest.substr(close + 2), text);
    if (endpoint.host.empty()) {
      throw EndpointError("endpoint '" + std::string(text) + "': empty IPv6 address");
    }
    return endpoint;
  }
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos) {
    endpoint.host = std::string(default_host);
    endpoint.port = parsePort(rest, text);
    return endpoint;
  }
  const std::string_view host = rest.substr(0, colon);
  if (host.empty()) throw EndpointError("endpoint '" + std::string(text) + "': empty host name");
  if (host != "*") {
    for (const char c : host) {
      if (!isHostCharacter(c)) {
        throw EndpointError("endpoint '" + std::string(text) + "': '" + std::string(1, c) +
                            "' cannot appear in a host name");
      }
    }
  }
  endpoint.host = std::string(host);
  endpoint.port = parsePort(rest.substr(colon + 1), text);
  return endpoint;
}

}  // namespace tankside::net
