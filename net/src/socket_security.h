#pragma once
// Applying CURVE options to sockets, shared by both sides of the link. Private to net/.

#include <string>

#include <zmq.hpp>

#include "tankside/net/curve_keys.h"

namespace tankside::net {

inline void makeCurveServer(zmq::socket_t& socket, const CurveKeyPair& keys) {
  socket.set(zmq::sockopt::zap_domain, "tankside");
  socket.set(zmq::sockopt::curve_server, true);
  socket.set(zmq::sockopt::curve_secretkey, keys.secret_key);
}

inline void makeCurveClient(zmq::socket_t& socket, const CurveKeyPair& own, const std::string& server_public) {
  socket.set(zmq::sockopt::curve_serverkey, server_public);
  socket.set(zmq::sockopt::curve_publickey, own.public_key);
  socket.set(zmq::sockopt::curve_secretkey, own.secret_key);
}

}  // namespace tankside::net
