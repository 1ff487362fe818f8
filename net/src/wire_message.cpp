#include "tankside/net/wire_message.h"

#include <memory>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/dynamic_message.h>
#include <google/protobuf/message.h>

#include "tankside/link.pb.h"
#include "tankside/net/link_protocol.h"

namespace tankside::net {

std::vector<std::string> encodeWireMessage(const WireMessage& message) {
  link::Envelope envelope;
  envelope.set_protocol(message.protocol == 0 ? kProtocolVersion : message.protocol);
  envelope.set_vehicle_session(message.vehicle_session);
  envelope.set_sequence(message.sequence);
  envelope.set_schema(message.schema);
  envelope.set_capture_ns(message.capture_ns);
  envelope.set_publish_ns(message.publish_ns);
  return {message.topic, envelope.SerializeAsString(), message.payload};
}

namespace {

WireDecode refuse(std::string kind, std::string why) {
  WireDecode d;
  d.kind = std::move(kind);
  d.why = std::move(why);
  return d;
}

}  // namespace

WireDecode decodeWireMessage(std::vector<std::string> frames) {
  if (frames.size() != 3) {
    return refuse("frames", std::to_string(frames.size()) + " frames where 3 (topic, envelope, payload) belong");
  }
  const std::string& topic = frames[0];
  if (topic.empty() || topic.size() > kMaxTopicBytes || topic.front() != '/') {
    return refuse("frames", "topic of " + std::to_string(topic.size()) + " bytes is not a '/' name of at most " +
                                std::to_string(kMaxTopicBytes));
  }
  if (frames[1].size() > kMaxEnvelopeBytes) {
    return refuse("oversized", topic + ": envelope of " + std::to_string(frames[1].size()) + " bytes");
  }
  if (frames[2].size() > kMaxPayloadBytes) {
    return refuse("oversized", topic + ": payload of " + std::to_string(frames[2].size()) + " bytes exceeds " +
                                   std::to_string(kMaxPayloadBytes));
  }
  link::Envelope envelope;
  if (!envelope.ParseFromString(frames[1])) return refuse("envelope", topic + ": envelope does not parse");
  if (envelope.protocol() != kProtocolVersion) {
    return refuse("version", topic + ": protocol " + std::to_string(envelope.protocol()) + ", this station speaks " +
                                 std::to_string(kProtocolVersion));
  }
  const google::protobuf::Descriptor* descriptor =
      google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(envelope.schema());
  if (descriptor == nullptr) {
    return refuse("schema", topic + ": unknown schema '" + envelope.schema().substr(0, 80) + "'");
  }
  const google::protobuf::Message* prototype =
      google::protobuf::MessageFactory::generated_factory()->GetPrototype(descriptor);
  if (prototype == nullptr) return refuse("schema", topic + ": no message type for '" + envelope.schema() + "'");
  std::unique_ptr<google::protobuf::Message> payload(prototype->New());
  if (!payload->ParseFromString(frames[2])) {
    return refuse("payload", topic + ": payload does not parse as " + envelope.schema());
  }
  WireDecode d;
  WireMessage m;
  m.topic = std::move(frames[0]);
  m.protocol = envelope.protocol();
  m.vehicle_session = envelope.vehicle_session();
  m.sequence = envelope.sequence();
  m.schema = envelope.schema();
  m.capture_ns = envelope.capture_ns();
  m.publish_ns = envelope.publish_ns();
  m.payload = std::move(frames[2]);
  d.message = std::move(m);
  return d;
}

}  // namespace tankside::net
