#pragma once
// What the pipeline worker publishes after a step (architecture.md, "The station's spine"):
// the frames the step used, what the rangefinder and the visual odometry computed from
// exactly those frames, the snapshot after them, counters and refusals. Immutable once
// published, shared as StationStatePtr; a view that draws one never mixes two steps.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "tankside/core/laser/laser_scan.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/model/stamp.h"
#include "tankside/core/vo/visual_odometry_stage.h"

namespace tankside::core {

struct PipelineCounters {
  std::uint64_t events = 0;            // processed since the worker started
  std::uint64_t forward_frames = 0;
  std::uint64_t downward_frames = 0;
  std::uint64_t dropped_frames = 0;    // by the source (live: replaced before pulled)
  std::uint64_t queue_overflows = 0;   // by the source (non-frame events lost)
  std::uint64_t states_overflowed = 0; // published states no one took from the bounded queue
  std::uint64_t restarts = 0;          // laps, seeks without a checkpoint
  std::uint64_t seeks = 0;
};

struct StationState {
  Stamp stamp;             // capture time of the last event processed
  std::uint64_t step = 0;  // events processed since the pipeline last started afresh
  // The last forward frame processed and the rangefinder's result on exactly that frame
  // (null when the rangefinder refused it); laser_stamp is that frame's capture stamp.
  std::shared_ptr<const ForwardFrame> forward;
  std::shared_ptr<const LaserScan> laser;
  Stamp laser_stamp;
  // The last downward frame processed and the visual odometry's result on exactly it.
  std::shared_ptr<const DownwardFrame> downward;
  std::optional<VoFrameResult> vo;
  // The capture stamps of those two pictures. They stay when the history lets the pictures
  // go, so that a recorded source can read them back from its log (picture_recall.h).
  std::optional<Stamp> forward_stamp;
  std::optional<Stamp> downward_stamp;
  SnapshotPtr snapshot;  // the estimate after this step
  PipelineCounters counters;
  // Per module ("laser", "vo", "slam"): the last refused change, the previous values stay in
  // force for that module only.
  std::map<std::string, std::string> refusals;
  // The parameters those refusals name (dotted name -> the module's reason): where the panel
  // shows them.
  std::map<std::string, std::string> refused_parameters;
  // The history let this state's particle cloud go (its pose, covariance, landmarks and
  // metrics stay): StateHistory::cloudAt() gives the nearest cloud it kept.
  bool cloud_thinned = false;
  // Published while re-running from a checkpoint towards a seek's target (not live).
  bool catching_up = false;
  // When the worker published it (steady clock), for the station's age-of-state probe.
  std::chrono::steady_clock::time_point published{};
};

using StationStatePtr = std::shared_ptr<const StationState>;

}  // namespace tankside::core
