#pragma once
// What the link throws when it cannot start: a message naming the endpoint and the reason
// ("tcp://127.0.0.1:5600: Address already in use").

#include <stdexcept>

namespace tankside::net {

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tankside::net
