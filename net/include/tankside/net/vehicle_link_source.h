#pragma once
// The live vehicle link as a core::EventSource (core/pipeline/event_source.h), so the
// station's pipeline consumes a vehicle exactly as it consumes the simulator or a log.
// Camera frames come latest-only (a frame replaced before next() took it is dropped and
// counted); headings, odometry and every other event come in order from the link's bounded
// queue, never dropped unless it overflows (counted; normal use never overflows it). Of the
// items ready, next() hands out the one captured first. When the vehicle restarts, next()
// returns kRestart before the new vehicle's events.

#include <atomic>
#include <memory>

#include "tankside/core/pipeline/event_source.h"
#include "tankside/net/vehicle_link.h"

namespace tankside::net {

class VehicleLinkSource : public core::EventSource {
 public:
  // Starts a link of its own.
  explicit VehicleLinkSource(VehicleLinkOptions options);
  // Uses a link that the caller owns and has started (it must outlive the source).
  explicit VehicleLinkSource(VehicleLink& link);
  ~VehicleLinkSource() override;

  core::SourceDescription describe() const override;
  core::SourceItem next(std::chrono::milliseconds timeout) override;
  core::SourceStatus status() const override;
  void interrupt() override;

  VehicleLink& link() { return *link_; }

 private:
  std::unique_ptr<VehicleLink> owned_;
  VehicleLink* link_;
  std::atomic<bool> interrupted_{false};
  std::uint64_t restarts_seen_ = 0;
  mutable std::mutex mutex_;
  std::optional<core::Stamp> last_time_;  // guarded by mutex_
};

}  // namespace tankside::net
