#pragma once
// Converts core::SensorEvent to and from the protobuf messages of a mission log.
//
// The capture stamp travels inside the message (its `timestamp` field); the receive stamp is
// the MCAP log time and the sequence the MCAP message sequence, so neither is duplicated.
// Camera frames become foxglove.CompressedImage (JPEG or PNG of the cv::Mat).

#include <cstdint>
#include <optional>
#include <string>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/timestamp.pb.h>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/model/stamp.h"

namespace tankside::core::log {

struct ImageEncoding {
  std::string format = "jpeg";  // "jpeg" or "png"
  int jpeg_quality = 90;        // 1..100
  // Throws std::invalid_argument naming the value.
  void check() const;
};

struct EncodedEvent {
  const char* topic = nullptr;
  const google::protobuf::Descriptor* descriptor = nullptr;  // the schema
  std::string data;                                          // serialized message
};

// Throws std::invalid_argument for an event that cannot be represented (an empty image, an
// image OpenCV cannot encode).
EncodedEvent encodeEvent(const SensorEvent& event, const ImageEncoding& encoding = {});

struct DecodedEvent {
  std::optional<SensorEvent> event;
  std::string why;  // when there is no event: not a sensor event, or malformed
};

// `receive_ns` and `sequence` come from the MCAP message. Never throws on bad bytes.
DecodedEvent decodeEvent(const std::string& schema_name, const std::string& topic,
                         const std::uint8_t* data, std::size_t size, std::uint64_t receive_ns,
                         std::uint64_t sequence);

void toTimestamp(Stamp stamp, google::protobuf::Timestamp& out);
Stamp fromTimestamp(const google::protobuf::Timestamp& timestamp);

}  // namespace tankside::core::log
