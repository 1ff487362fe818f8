// Any bytes as the payload of any mission-log message kind: decoding must give an event or a
// reason, never crash. The first byte picks the schema.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "tankside/core/log/event_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::array<const char*, 11> kSchemas = {
      "foxglove.CompressedImage",  "tankside.Heading",           "tankside.VelocityOdometry",
      "tankside.PoseDeltaOdometry", "tankside.TranslationOdometry", "tankside.LandmarkSightings",
      "tankside.RangeScan",        "tankside.PilotCommand",      "tankside.GroundTruthPose",
      "tankside.GroundTruthLandmark", "tankside.Unknown"};
  if (size == 0) return 0;
  const std::string schema = kSchemas[data[0] % kSchemas.size()];
  const auto decoded = tankside::core::log::decodeEvent(schema, "/fuzz", data + 1, size - 1,
                                                        UINT64_MAX, 7);
  if (!decoded.event && decoded.why.empty()) __builtin_trap();  // a refusal must say why
  return 0;
}
