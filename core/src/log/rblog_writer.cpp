#include "tankside/core/log/rblog_writer.h"

#include <charconv>
#include <cmath>

#include "tankside/core/model/reading_check.h"

namespace tankside::core {

std::string formatRblogNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

RblogWriter::RblogWriter(std::ostream& out, const std::vector<std::string>& comments) : out_(out) {
  out_ << "# rblog 1\n";
  for (const auto& c : comments) comment(c);
}

void RblogWriter::comment(const std::string& text) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = text.find('\n', start);
    out_ << "# " << text.substr(start, end == std::string::npos ? std::string::npos : end - start) << "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

bool RblogWriter::write(const SensorEvent& event, std::string* why) {
  // A line the reader would refuse is never written: the reading is skipped instead.
  if (auto implausible = implausibleReading(event)) {
    if (why) *why = *implausible;
    return false;
  }
  const std::string t = formatRblogNumber(headerOf(event).capture.seconds());
  const auto n = formatRblogNumber;
  if (const auto* e = std::get_if<VelocityOdometry>(&event)) {
    out_ << t << " odom_vw " << n(e->forward_mps) << " " << n(e->yaw_rate_radps) << "\n";
  } else if (const auto* d = std::get_if<PoseDeltaOdometry>(&event)) {
    const Pose2& p = d->previous_from_current;
    out_ << t << " odom_delta " << n(p.x()) << " " << n(p.y()) << " " << n(p.theta()) << "\n";
  } else if (const auto* v = std::get_if<TranslationOdometry>(&event)) {
    // rblog `vo` is a translation only (formats.md): a measured turn is not written.
    out_ << t << " vo " << n(v->delta_m.x()) << " " << n(v->delta_m.y()) << "\n";
  } else if (const auto* h = std::get_if<HeadingMeasurement>(&event)) {
    out_ << t << " heading " << n(h->heading_rad) << "\n";
  } else if (const auto* l = std::get_if<LandmarkSightings>(&event)) {
    for (const auto& s : l->sightings) {
      out_ << t << " landmark " << n(s.range_m) << " " << n(s.bearing_rad);
      if (s.id) out_ << " " << *s.id;
      out_ << "\n";
    }
  } else if (const auto* s = std::get_if<RangeScanEvent>(&event)) {
    const auto& r = s->scan.readings;
    if (r.empty()) {
      if (why) *why = "scan has no beams";
      return false;
    }
    const double increment = r.size() > 1 ? (r.back().bearing_rad - r.front().bearing_rad) /
                                                static_cast<double>(r.size() - 1)
                                          : 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double expected = r.front().bearing_rad + static_cast<double>(i) * increment;
      if (std::abs(r[i].bearing_rad - expected) > 1e-9) {
        if (why) *why = "scan bearings are not evenly spaced";
        return false;
      }
    }
    out_ << t << " scan " << n(r.front().bearing_rad) << " " << n(increment) << " "
         << n(s->scan.max_range_m);
    for (const auto& reading : r) out_ << " " << (reading.valid ? n(reading.range_m) : "0");
    out_ << "\n";
  } else if (const auto* g = std::get_if<GroundTruthPose>(&event)) {
    const Pose2& p = g->world_from_body;
    out_ << t << " truth " << n(p.x()) << " " << n(p.y()) << " " << n(p.theta()) << "\n";
  } else if (const auto* lm = std::get_if<GroundTruthLandmark>(&event)) {
    out_ << t << " truth_landmark " << lm->id << " " << n(lm->position_m.x()) << " "
         << n(lm->position_m.y()) << "\n";
  } else {
    if (why) *why = std::string(eventKindName(event)) + " has no rblog record";
    return false;
  }
  return true;
}

}  // namespace tankside::core
