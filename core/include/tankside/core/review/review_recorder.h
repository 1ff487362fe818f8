#pragma once
// ReviewData (review_series.h) built from the states a pipeline publishes, one at a time, as
// the station sees them: each state's estimate (pose and covariance at its stamp) becomes a
// row of its filter's track, its dead reckoning a row of the "deadreckon" track, its truth a
// truth sample, and a new rangefinder result or visual-odometry match a laser or score
// sample. The rows are the published states, not necessarily every filter step. The station
// builds its plots with recordHistory(): every state its StateHistory holds, so a plot shows
// the whole run kept, whatever time the cursor is at.

#include "tankside/core/laser/laser_scan.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/pipeline/state_history.h"
#include "tankside/core/pipeline/station_state.h"
#include "tankside/core/review/review_series.h"
#include "tankside/core/vo/visual_odometry_stage.h"

namespace tankside::core {

class ReviewRecorder {
 public:
  // `laser` and `vo`: the results published with this state when they are new, else null.
  // A state at or before the last one recorded (a repeated publication) adds nothing.
  void record(const Snapshot& snapshot, const LaserScan* laser = nullptr, const VoFrameResult* vo = nullptr);
  // A published state: its snapshot, with its rangefinder result when it is of a later forward
  // frame than the last one recorded, and its VO match likewise.
  void record(const StationState& state);
  // clear(), then every state `history` holds, in time order (one row per time).
  void recordHistory(const StateHistory& history);
  // Appends what `earlier` (an earlier pass over the same log) holds after the last time
  // recorded: a replay sought back re-runs from a checkpoint and its history ends there, yet
  // the rest of that pass is still the log's series until the re-run reaches it again.
  void extendWith(const ReviewData& earlier);
  // Rows of the estimate's track: the states recorded.
  std::size_t statesRecorded() const;
  void clear();

  const ReviewData& data() const { return data_; }
  // The estimate's own track (the first one), or null before the first state.
  const FilterTrack* estimateTrack() const;
  const FilterTrack* deadReckoningTrack() const;

 private:
  FilterTrack& track(const std::string& filter);

  ReviewData data_;
  std::optional<Stamp> last_stamp_;
  std::optional<Stamp> last_vo_capture_;
  std::optional<Stamp> last_laser_capture_;
};

}  // namespace tankside::core
