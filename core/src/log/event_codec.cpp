#include "tankside/core/log/event_codec.h"

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "foxglove/CompressedImage.pb.h"
#include "tankside/core/camera/image_file.h"
#include "tankside/core/model/input_file.h"
#include "tankside/core/model/reading_check.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/operator.pb.h"
#include "tankside/sensors.pb.h"

namespace tankside::core::log {

namespace {

constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

void toProto(const Pose2& pose, tankside::Pose2& out) {
  out.set_x_m(pose.x());
  out.set_y_m(pose.y());
  out.set_theta_rad(pose.theta());
}

template <typename Message>
EncodedEvent finish(const char* topic, const Message& message) {
  EncodedEvent encoded;
  encoded.topic = topic;
  encoded.descriptor = Message::descriptor();
  encoded.data = message.SerializeAsString();
  return encoded;
}

EncodedEvent encodeImage(const char* topic, const char* frame_id, const EventHeader& header,
                         const cv::Mat& image, const ImageEncoding& encoding) {
  if (image.empty()) throw std::invalid_argument(std::string(topic) + ": the image is empty");
  std::vector<int> params;
  if (encoding.format == "jpeg") params = {cv::IMWRITE_JPEG_QUALITY, encoding.jpeg_quality};
  std::vector<std::uint8_t> bytes;
  const std::string extension = encoding.format == "png" ? ".png" : ".jpg";
  if (!cv::imencode(extension, image, bytes, params)) {
    throw std::invalid_argument(std::string(topic) + ": OpenCV cannot encode a " +
                                std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                " image as " + encoding.format);
  }
  foxglove::CompressedImage message;
  toTimestamp(header.capture, *message.mutable_timestamp());
  message.set_frame_id(frame_id);
  message.set_data(bytes.data(), bytes.size());
  message.set_format(encoding.format);
  return finish(topic, message);
}

// Decoding: parse the bytes as `Message`, or say why not.
template <typename Message>
bool parse(const std::uint8_t* data, std::size_t size, Message& message, DecodedEvent& result) {
  if (size > static_cast<std::size_t>(INT32_MAX) ||
      !message.ParseFromArray(data, static_cast<int>(size))) {
    result.why = std::string(Message::descriptor()->full_name()) + ": " +
                 std::to_string(size) + " bytes do not parse";
    return false;
  }
  return true;
}

EventHeader headerFrom(const google::protobuf::Timestamp& capture, std::uint64_t receive_ns,
                       std::uint64_t sequence) {
  EventHeader header;
  header.capture = fromTimestamp(capture);
  header.receive = Stamp::fromNanoseconds(static_cast<std::int64_t>(
      std::min<std::uint64_t>(receive_ns, static_cast<std::uint64_t>(INT64_MAX))));
  header.sequence = sequence;
  return header;
}

bool finitePose(const tankside::Pose2& p) {
  return std::isfinite(p.x_m()) && std::isfinite(p.y_m()) && std::isfinite(p.theta_rad());
}

}  // namespace

void ImageEncoding::check() const {
  if (format != "jpeg" && format != "png") {
    throw std::invalid_argument("image format '" + excerpt(format) + "' is not jpeg or png");
  }
  if (jpeg_quality < 1 || jpeg_quality > 100) {
    throw std::invalid_argument("jpeg quality " + std::to_string(jpeg_quality) +
                                " is not in [1, 100]");
  }
}

void toTimestamp(Stamp stamp, google::protobuf::Timestamp& out) {
  // Floor division keeps nanos in [0, 1e9) for stamps before the epoch, as the type requires.
  const std::int64_t ns = stamp.nanoseconds();
  std::int64_t seconds = ns / kNanosPerSecond;
  std::int64_t nanos = ns % kNanosPerSecond;
  if (nanos < 0) {
    nanos += kNanosPerSecond;
    --seconds;
  }
  out.set_seconds(seconds);
  out.set_nanos(static_cast<std::int32_t>(nanos));
}

Stamp fromTimestamp(const google::protobuf::Timestamp& timestamp) {
  // Saturate rather than overflow on hostile values; a real stamp is far inside the range.
  constexpr std::int64_t kMaxSeconds = INT64_MAX / kNanosPerSecond - 1;
  const std::int64_t seconds = std::clamp<std::int64_t>(timestamp.seconds(), -kMaxSeconds, kMaxSeconds);
  const std::int64_t nanos = std::clamp<std::int64_t>(timestamp.nanos(), 0, kNanosPerSecond - 1);
  return Stamp::fromNanoseconds(seconds * kNanosPerSecond + nanos);
}

EncodedEvent encodeEvent(const SensorEvent& event, const ImageEncoding& encoding) {
  encoding.check();
  return std::visit(
      [&](const auto& e) -> EncodedEvent {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, ForwardFrame>) {
          return encodeImage(kForwardImageTopic, kForwardCameraFrame, e.header, e.image_bgr,
                             encoding);
        } else if constexpr (std::is_same_v<T, DownwardFrame>) {
          return encodeImage(kDownwardImageTopic, kDownwardCameraFrame, e.header, e.image,
                             encoding);
        } else if constexpr (std::is_same_v<T, HeadingMeasurement>) {
          tankside::Heading m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          m.set_heading_rad(e.heading_rad);
          m.set_sigma_rad(e.sigma_rad);
          return finish(kHeadingTopic, m);
        } else if constexpr (std::is_same_v<T, VelocityOdometry>) {
          tankside::VelocityOdometry m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          m.set_forward_mps(e.forward_mps);
          m.set_yaw_rate_radps(e.yaw_rate_radps);
          return finish(kVelocityOdometryTopic, m);
        } else if constexpr (std::is_same_v<T, PoseDeltaOdometry>) {
          tankside::PoseDeltaOdometry m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          toProto(e.previous_from_current, *m.mutable_previous_from_current());
          return finish(kPoseDeltaOdometryTopic, m);
        } else if constexpr (std::is_same_v<T, TranslationOdometry>) {
          tankside::TranslationOdometry m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          m.set_dx_m(e.delta_m.x());
          m.set_dy_m(e.delta_m.y());
          if (!e.covariance_m2.isZero(0.0)) {
            for (int r = 0; r < 2; ++r) {
              for (int c = 0; c < 2; ++c) m.add_covariance_m2(e.covariance_m2(r, c));
            }
          }
          if (e.rotation_rad) {
            m.set_dtheta_rad(*e.rotation_rad);
            m.set_dtheta_variance_rad2(e.rotation_variance_rad2);
          }
          return finish(kTranslationOdometryTopic, m);
        } else if constexpr (std::is_same_v<T, LandmarkSightings>) {
          tankside::LandmarkSightings m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          for (const LandmarkSighting& s : e.sightings) {
            tankside::LandmarkSighting* out = m.add_sightings();
            out->set_range_m(s.range_m);
            out->set_bearing_rad(s.bearing_rad);
            if (s.id) out->set_id(*s.id);
          }
          return finish(kLandmarksTopic, m);
        } else if constexpr (std::is_same_v<T, RangeScanEvent>) {
          tankside::RangeScan m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          m.set_max_range_m(e.scan.max_range_m);
          for (const RangeReading& r : e.scan.readings) {
            tankside::RangeReading* out = m.add_readings();
            out->set_bearing_rad(r.bearing_rad);
            out->set_range_m(r.range_m);
            out->set_sigma_m(r.sigma_m);
            out->set_valid(r.valid);
          }
          return finish(kRangeScanTopic, m);
        } else if constexpr (std::is_same_v<T, PilotCommand>) {
          tankside::PilotCommand m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          m.set_surge(e.surge);
          m.set_sway(e.sway);
          m.set_yaw_rate(e.yaw_rate);
          return finish(kPilotCommandTopic, m);
        } else if constexpr (std::is_same_v<T, GroundTruthPose>) {
          tankside::GroundTruthPose m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          toProto(e.world_from_body, *m.mutable_world_from_body());
          return finish(kTruthPoseTopic, m);
        } else {
          static_assert(std::is_same_v<T, GroundTruthLandmark>, "every event kind is encoded");
          tankside::GroundTruthLandmark m;
          toTimestamp(e.header.capture, *m.mutable_timestamp());
          m.set_id(e.id);
          m.set_x_m(e.position_m.x());
          m.set_y_m(e.position_m.y());
          return finish(kTruthLandmarkTopic, m);
        }
      },
      event);
}

DecodedEvent decodeEvent(const std::string& schema_name, const std::string& topic,
                         const std::uint8_t* data, std::size_t size, std::uint64_t receive_ns,
                         std::uint64_t sequence) {
  DecodedEvent result;
  if (schema_name == "foxglove.CompressedImage") {
    foxglove::CompressedImage m;
    if (!parse(data, size, m, result)) return result;
    const bool forward = m.frame_id() == kForwardCameraFrame ||
                         (m.frame_id().empty() && topic == kForwardImageTopic);
    const bool downward = m.frame_id() == kDownwardCameraFrame ||
                          (m.frame_id().empty() && topic == kDownwardImageTopic);
    if (!forward && !downward) {
      result.why = "image of frame '" + excerpt(m.frame_id()) + "' is from neither Tankside camera";
      return result;
    }
    // The header is checked against the limits before anything is decoded: a few hundred
    // bytes can declare a picture of gigabytes.
    std::string why;
    cv::Mat image = decodeImageBytes(reinterpret_cast<const std::uint8_t*>(m.data().data()),
                                     m.data().size(),
                                     forward ? cv::IMREAD_COLOR : cv::IMREAD_UNCHANGED,
                                     ImageLimits{}, why);
    if (image.empty()) {
      result.why = "image of " + std::to_string(m.data().size()) + " bytes ('" +
                   excerpt(m.format(), 16) + "'): " + why;
      return result;
    }
    const EventHeader header = headerFrom(m.timestamp(), receive_ns, sequence);
    if (forward) {
      result.event = ForwardFrame{header, image};
    } else {
      result.event = DownwardFrame{header, image};
    }
  } else if (schema_name == "tankside.Heading") {
    tankside::Heading m;
    if (!parse(data, size, m, result)) return result;
    result.event = HeadingMeasurement{headerFrom(m.timestamp(), receive_ns, sequence),
                                      m.heading_rad(), m.sigma_rad()};
  } else if (schema_name == "tankside.VelocityOdometry") {
    tankside::VelocityOdometry m;
    if (!parse(data, size, m, result)) return result;
    result.event = VelocityOdometry{headerFrom(m.timestamp(), receive_ns, sequence),
                                    m.forward_mps(), m.yaw_rate_radps()};
  } else if (schema_name == "tankside.PoseDeltaOdometry") {
    tankside::PoseDeltaOdometry m;
    if (!parse(data, size, m, result)) return result;
    const tankside::Pose2& p = m.previous_from_current();
    if (!finitePose(p)) {
      result.why = "pose delta is not finite";
      return result;
    }
    result.event = PoseDeltaOdometry{headerFrom(m.timestamp(), receive_ns, sequence),
                                     Pose2(p.x_m(), p.y_m(), p.theta_rad())};
  } else if (schema_name == "tankside.TranslationOdometry") {
    tankside::TranslationOdometry m;
    if (!parse(data, size, m, result)) return result;
    TranslationOdometry e;
    e.header = headerFrom(m.timestamp(), receive_ns, sequence);
    e.delta_m = {m.dx_m(), m.dy_m()};
    if (m.covariance_m2_size() == 4) {
      e.covariance_m2 << m.covariance_m2(0), m.covariance_m2(1), m.covariance_m2(2),
          m.covariance_m2(3);
    }
    if (m.has_dtheta_rad()) {
      if (!std::isfinite(m.dtheta_rad()) || !(m.dtheta_variance_rad2() >= 0.0) ||
          !std::isfinite(m.dtheta_variance_rad2())) {
        result.why = "visual odometry turn or its variance is not finite and >= 0";
        return result;
      }
      e.rotation_rad = m.dtheta_rad();
      e.rotation_variance_rad2 = m.dtheta_variance_rad2();
    }
    result.event = e;
  } else if (schema_name == "tankside.LandmarkSightings") {
    tankside::LandmarkSightings m;
    if (!parse(data, size, m, result)) return result;
    LandmarkSightings e;
    e.header = headerFrom(m.timestamp(), receive_ns, sequence);
    for (const tankside::LandmarkSighting& s : m.sightings()) {
      LandmarkSighting out;
      out.range_m = s.range_m();
      out.bearing_rad = s.bearing_rad();
      if (s.has_id()) out.id = s.id();
      e.sightings.push_back(out);
    }
    result.event = e;
  } else if (schema_name == "tankside.RangeScan") {
    tankside::RangeScan m;
    if (!parse(data, size, m, result)) return result;
    RangeScanEvent e;
    e.header = headerFrom(m.timestamp(), receive_ns, sequence);
    e.scan.max_range_m = m.max_range_m();
    for (const tankside::RangeReading& r : m.readings()) {
      e.scan.readings.push_back({r.bearing_rad(), r.range_m(), r.sigma_m(), r.valid()});
    }
    result.event = e;
  } else if (schema_name == "tankside.PilotCommand") {
    tankside::PilotCommand m;
    if (!parse(data, size, m, result)) return result;
    result.event = PilotCommand{headerFrom(m.timestamp(), receive_ns, sequence), m.surge(),
                                m.sway(), m.yaw_rate()};
  } else if (schema_name == "tankside.GroundTruthPose") {
    tankside::GroundTruthPose m;
    if (!parse(data, size, m, result)) return result;
    const tankside::Pose2& p = m.world_from_body();
    if (!finitePose(p)) {
      result.why = "truth pose is not finite";
      return result;
    }
    result.event = GroundTruthPose{headerFrom(m.timestamp(), receive_ns, sequence),
                                   Pose2(p.x_m(), p.y_m(), p.theta_rad())};
  } else if (schema_name == "tankside.GroundTruthLandmark") {
    tankside::GroundTruthLandmark m;
    if (!parse(data, size, m, result)) return result;
    result.event = GroundTruthLandmark{headerFrom(m.timestamp(), receive_ns, sequence), m.id(),
                                       Eigen::Vector2d(m.x_m(), m.y_m())};
  } else {
    result.why = "schema '" + excerpt(schema_name) + "' on " + excerpt(topic) +
                 " is not a sensor event";
  }
  // A message that parses may still hold a NaN or an absurd number: that is no reading.
  if (result.event) {
    if (auto why = implausibleReading(*result.event)) {
      result.event.reset();
      result.why = *why;
    }
  }
  return result;
}

}  // namespace tankside::core::log
