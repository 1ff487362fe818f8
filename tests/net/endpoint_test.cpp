#include "tankside/net/endpoint.h"

#include <gtest/gtest.h>

namespace tankside::net {
namespace {

TEST(Endpoint, AcceptsTheFormsPeopleType) {
  EXPECT_EQ(parseEndpoint("tcp://192.168.2.2:5600"), (Endpoint{"192.168.2.2", 5600}));
  EXPECT_EQ(parseEndpoint("vehicle.local:5601"), (Endpoint{"vehicle.local", 5601}));
  EXPECT_EQ(parseEndpoint("5602"), (Endpoint{"localhost", 5602}));
  EXPECT_EQ(parseEndpoint("5602", "*"), (Endpoint{"*", 5602}));
  EXPECT_EQ(parseEndpoint("[::1]:5603"), (Endpoint{"::1", 5603}));
}

TEST(Endpoint, FormatsForZeroMq) {
  EXPECT_EQ((Endpoint{"127.0.0.1", 5600}).toZmqAddress(), "tcp://127.0.0.1:5600");
  EXPECT_EQ((Endpoint{"::1", 5600}).toZmqAddress(), "tcp://[::1]:5600");
  EXPECT_EQ(parseEndpoint(parseEndpoint("tcp://[fe80::1]:7").toZmqAddress()),
            (Endpoint{"fe80::1", 7}));
}

TEST(Endpoint, RefusesMalformedTextWithAReason) {
  for (const char* bad : {"", "tcp://", "udp://host:5600", "host:", ":5600", "host:0",
                          "host:65536", "host:56a", "ho st:5600", "[::1]5600", "[]:5600"}) {
    try {
      parseEndpoint(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const EndpointError& e) {
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
  try {
    parseEndpoint("vehicle:99999");
  } catch (const EndpointError& e) {
    EXPECT_NE(std::string(e.what()).find("'vehicle:99999'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 to 65535"), std::string::npos);
  }
}

}  // namespace
}  // namespace tankside::net
