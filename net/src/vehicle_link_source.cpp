#include "tankside/net/vehicle_link_source.h"

#include <cmath>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/log/event_codec.h"

namespace tankside::net {

namespace {

std::optional<core::CameraModel> cameraFrom(const foxglove::CameraCalibration& c) {
  if (c.k_size() != 9 || c.width() == 0 || c.height() == 0) return std::nullopt;
  core::CameraIntrinsics k;
  k.width_px = static_cast<int>(c.width());
  k.height_px = static_cast<int>(c.height());
  k.fx_px = c.k(0);
  k.fy_px = c.k(4);
  k.cx_px = c.k(2);
  k.cy_px = c.k(5);
  core::PlumbBobDistortion d;
  if (c.d_size() >= 5) {
    d.k1 = c.d(0);
    d.k2 = c.d(1);
    d.p1 = c.d(2);
    d.p2 = c.d(3);
    d.k3 = c.d(4);
  }
  try {
    return core::CameraModel(k, d);
  } catch (const std::exception&) {
    return std::nullopt;  // an unusable calibration: the station keeps its configured camera
  }
}

}  // namespace

VehicleLinkSource::VehicleLinkSource(VehicleLinkOptions options)
    : owned_(std::make_unique<VehicleLink>(std::move(options))), link_(owned_.get()) {
  link_->start();
}

VehicleLinkSource::VehicleLinkSource(VehicleLink& link) : link_(&link) {
  restarts_seen_ = link_->vehicleRestarts();
}

VehicleLinkSource::~VehicleLinkSource() = default;

core::SourceDescription VehicleLinkSource::describe() const {
  core::SourceDescription d;
  d.kind = "vehicle_link";
  const LinkHealth h = link_->health();
  d.name = h.endpoint;
  d.live = true;
  d.seekable = false;
  if (const auto description = link_->description()) {
    if (!description->name().empty()) d.name = description->name() + " at " + h.endpoint;
    if (description->has_start()) {
      d.initial_pose = core::Pose2(description->start().x_m(), description->start().y_m(),
                                   description->start().theta_rad());
    }
    for (const auto& polygon : description->outline()) {
      std::vector<Eigen::Vector2d> vertices;
      for (const auto& v : polygon.vertices()) vertices.emplace_back(v.x_m(), v.y_m());
      d.outline_m.push_back(std::move(vertices));
    }
  }
  if (const auto c = link_->calibration(true)) d.forward_camera = cameraFrom(*c);
  return d;
}

core::SourceItem VehicleLinkSource::next(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!interrupted_) {
    const std::uint64_t seen = link_->signal().generation();
    const std::uint64_t restarts = link_->vehicleRestarts();
    if (restarts != restarts_seen_) {
      restarts_seen_ = restarts;
      core::SourceItem item;
      item.kind = core::SourceItem::Kind::kRestart;
      if (const auto d = link_->description(); d && d->has_start()) {
        item.restart_pose = core::Pose2(d->start().x_m(), d->start().y_m(), d->start().theta_rad());
      }
      return item;
    }
    // The earliest captured of: the queue's head, the newest forward and downward frames.
    const std::optional<core::Stamp> candidates[3] = {link_->peekEventCapture(), link_->peekFrameCapture(true),
                                                      link_->peekFrameCapture(false)};
    int best = -1;
    for (int i = 0; i < 3; ++i) {
      if (candidates[i] && (best < 0 || *candidates[i] < *candidates[best])) best = i;
    }
    std::optional<core::SensorEvent> event;
    if (best == 0) {
      event = link_->popEvent();
    } else if (best == 1) {
      if (auto f = link_->takeForwardFrame()) event = std::move(*f);
    } else if (best == 2) {
      if (auto f = link_->takeDownwardFrame()) event = std::move(*f);
    }
    if (event) {
      {
        std::lock_guard lock(mutex_);
        last_time_ = core::headerOf(*event).capture;
      }
      core::SourceItem item;
      item.kind = core::SourceItem::Kind::kEvent;
      item.event = std::move(event);
      return item;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    link_->signal().waitChanged(seen, std::chrono::duration_cast<std::chrono::microseconds>(
                                          std::min<std::chrono::steady_clock::duration>(deadline - now,
                                                                                        std::chrono::milliseconds(50))));
  }
  interrupted_ = false;
  return {};
}

core::SourceStatus VehicleLinkSource::status() const {
  core::SourceStatus s;
  {
    std::lock_guard lock(mutex_);
    s.time = last_time_;
  }
  const LinkHealth h = link_->health();
  s.dropped_frames = h.frames_dropped;
  s.queue_overflows = h.event_queue_overflows;
  if (!h.connected) {
    s.error = h.heartbeats == 0 ? h.endpoint + ": waiting for the vehicle" : h.endpoint + ": link lost";
  }
  if (h.malformed > 0) s.problems.push_back(std::to_string(h.malformed) + " malformed messages dropped");
  if (!h.last_problem.empty()) s.problems.push_back(h.last_problem);
  return s;
}

void VehicleLinkSource::interrupt() {
  interrupted_ = true;
  link_->signal().notify();
}

}  // namespace tankside::net
