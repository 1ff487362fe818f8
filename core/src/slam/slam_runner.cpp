#include "tankside/core/slam/slam_runner.h"

#include <algorithm>
#include <chrono>

#include <Eigen/LU>

#include "tankside/core/model/reading_check.h"
#include "tankside/core/slam/dead_reckoning.h"
#include "tankside/core/slam/ekf_slam.h"
#include "tankside/core/slam/fast_slam.h"

namespace tankside::core {

namespace {

class Stopwatch {
 public:
  explicit Stopwatch(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

// The prior of a match between two scans with no odometry between them.
constexpr double kNoOdometrySigmaM = 1.0;
constexpr double kNoOdometrySigmaRad = 0.5;
constexpr double kOdometryVarianceFloor = 1e-12;

}  // namespace

SlamRunner::SlamRunner(const SlamRunOptions& options, const Pose2& initial_pose, bool known_ids)
    : options_(options),
      known_ids_(known_ids),
      rangefinder_features_(options.rangefinder_features),
      dense_features_(options.dense_features),
      scan_matcher_(options.scan_matcher),
      odometry_calibration_(options.scan_matcher.calibration),
      compass_gate_(options.compass_window_s, options.compass_gate_probability, options.compass_shared_sigma_rad,
                    options.compass_shared_time_s),
      dense_scan_map_(options.scan_matcher.map),
      odometry_agreement_(options.scan_matcher.agreement) {
  options_.check();
  Eigen::Matrix3d initial = Eigen::Matrix3d::Zero();
  initial(0, 0) = initial(1, 1) = options_.initial_position_sigma_m * options_.initial_position_sigma_m;
  initial(2, 2) = options_.initial_heading_sigma_rad * options_.initial_heading_sigma_rad;
  if (options_.filter == "deadreckon") {
    filter_ = std::make_unique<DeadReckoning>(initial_pose, initial);
  } else if (options_.filter == "ekf") {
    EkfSlamOptions ekf = options_.ekf;
    if (known_ids_) ekf.association.method = AssociationMethod::kKnownIds;
    filter_ = std::make_unique<EkfSlam>(ekf, initial_pose, initial);
  } else if (options_.filter == "fastslam") {
    FastSlamOptions fastslam = options_.fastslam;
    if (known_ids_) fastslam.association.method = AssociationMethod::kKnownIds;
    filter_ = std::make_unique<FastSlam>(fastslam, initial_pose, initial);
  } else {
    throw std::invalid_argument("filter '" + options_.filter + "' is not available");
  }
}

void SlamRunner::applyOdometry(const PoseIncrement& increment) {
  if (holdingOdometry()) {
    held_odometry_ = held_odometry_ ? composeIncrements(*held_odometry_, increment) : increment;
    return;
  }
  const Stopwatch watch(filter_seconds_);
  filter_->predict(increment);
  ++counts_.predictions;
}

void SlamRunner::predictTo(double t_s) {
  if (last_t_s_ && velocity_ && t_s > *last_t_s_) {
    PoseIncrement increment = incrementFromVelocity(velocity_->forward_mps, velocity_->yaw_rate_radps,
                                                    t_s - *last_t_s_, options_.odometry);
    if (!velocity_change_covariance_.isZero() || !velocity_change_lag_error_.isZero()) {
      // The timing error is a zero-mean perturbation in the body axes at the change, before
      // the motion at the new velocity.
      increment = composeIncrements(
          PoseIncrement{Pose2(), velocity_change_covariance_, velocity_change_lag_error_}, increment);
      velocity_change_covariance_.setZero();
      velocity_change_lag_error_.setZero();
    }
    applyOdometry(increment);
  }
  if (!last_t_s_ || t_s > *last_t_s_) last_t_s_ = t_s;
}

void SlamRunner::advanceTo(double t_s) {
  // Velocities take effect `velocity_delay_s` after they were logged (actuator lag).
  while (!pending_velocities_.empty() && pending_velocities_.front().effective_t_s <= t_s) {
    predictTo(pending_velocities_.front().effective_t_s);
    const HeldVelocity next = pending_velocities_.front().velocity;
    pending_velocities_.pop_front();
    holdVelocity(next.forward_mps, next.yaw_rate_radps);
  }
  predictTo(t_s);
}

void SlamRunner::holdVelocity(double forward_mps, double yaw_rate_radps) {
  // Before the first velocity the vehicle is taken to be at rest, as predictTo() treats it.
  const HeldVelocity from = velocity_.value_or(HeldVelocity{});
  velocity_change_covariance_ += velocityChangeCovariance(from.forward_mps, from.yaw_rate_radps, forward_mps,
                                                          yaw_rate_radps, options_.velocity_timing_sigma_s);
  velocity_change_lag_error_ +=
      velocityChangeLagError(from.forward_mps, from.yaw_rate_radps, forward_mps, yaw_rate_radps);
  velocity_ = HeldVelocity{forward_mps, yaw_rate_radps};
}

void SlamRunner::record(double t_s) {
  trajectory_.push_back({t_s, filter_->pose(), filter_->poseCovariance()});
}

Observation SlamRunner::toObservation(const LandmarkSighting& sighting) const {
  Observation o;
  o.range_bearing = {sighting.range_m, sighting.bearing_rad};
  const double range_sigma = options_.range_sigma_m + options_.range_sigma_per_m * sighting.range_m;
  o.covariance << range_sigma * range_sigma, 0.0, 0.0, options_.bearing_sigma_rad * options_.bearing_sigma_rad;
  if (known_ids_) o.known_id = sighting.id;
  return o;
}

SlamRunner::SlamRunner(const SlamRunner& other)
    : options_(other.options_),
      known_ids_(other.known_ids_),
      filter_(other.filter_->clone()),
      rangefinder_features_(other.rangefinder_features_),
      dense_features_(other.dense_features_),
      scan_matcher_(other.scan_matcher_),
      odometry_calibration_(other.odometry_calibration_),
      compass_gate_(other.compass_gate_),
      dense_scan_map_(other.dense_scan_map_),
      odometry_agreement_(other.odometry_agreement_),
      held_odometry_(other.held_odometry_),
      last_scan_match_(other.last_scan_match_),
      trajectory_(other.trajectory_),
      truth_(other.truth_),
      last_lines_(other.last_lines_),
      last_corners_(other.last_corners_),
      last_links_(other.last_links_),
      counts_(other.counts_),
      skip_reasons_(other.skip_reasons_),
      known_ids_seen_(other.known_ids_seen_),
      filter_seconds_(other.filter_seconds_),
      scan_matching_seconds_(other.scan_matching_seconds_),
      last_t_s_(other.last_t_s_),
      velocity_(other.velocity_),
      velocity_change_covariance_(other.velocity_change_covariance_),
      velocity_change_lag_error_(other.velocity_change_lag_error_),
      pending_velocities_(other.pending_velocities_),
      last_delta_t_s_(other.last_delta_t_s_),
      last_vo_t_s_(other.last_vo_t_s_),
      last_vo_had_rotation_(other.last_vo_had_rotation_),
      vo_gap_(other.vo_gap_),
      last_scan_update_t_s_(other.last_scan_update_t_s_),
      heading_rad_(other.heading_rad_) {}

SlamRunner& SlamRunner::operator=(const SlamRunner& other) {
  if (this != &other) *this = SlamRunner(other);
  return *this;
}

int SlamRunner::landmarkLimit() const {
  return options_.filter == "fastslam" ? options_.fastslam.lifecycle.max_landmarks : options_.ekf.lifecycle.max_landmarks;
}

void SlamRunner::correct(const std::vector<Observation>& given, Stamp stamp) {
  std::vector<Observation> observations;
  if (known_ids_) {
    // A sighting of a new id would add a landmark: only while the map has room.
    observations.reserve(given.size());
    for (const Observation& o : given) {
      if (!o.known_id || known_ids_seen_.count(*o.known_id) > 0 ||
          static_cast<int>(known_ids_seen_.size()) < landmarkLimit()) {
        if (o.known_id) known_ids_seen_.insert(*o.known_id);
        observations.push_back(o);
      } else {
        ++counts_.sightings_beyond_landmark_limit;
      }
    }
  } else if (filter_->landmarkCount() >= landmarkLimit()) {
    // Any unmatched sighting would add one more: the set waits out.
    ++counts_.sightings_beyond_landmark_limit;
    return;
  } else {
    observations = given;
  }
  if (observations.empty()) return;
  CorrectionReport report;
  const auto limit = static_cast<std::size_t>(options_.max_observations_per_set);
  std::vector<Observation> nearest;
  if (observations.size() > limit) {
    // The nearest sightings are the most precise; the rest of an oversized set is refused.
    nearest = observations;
    std::stable_sort(nearest.begin(), nearest.end(), [](const Observation& a, const Observation& b) {
      return a.range_bearing.x() < b.range_bearing.x();
    });
    nearest.resize(limit);
    counts_.observations_beyond_limit += observations.size() - limit;
    counts_.observations_rejected += observations.size() - limit;
  }
  {
    const Stopwatch watch(filter_seconds_);
    report = filter_->correct(observations.size() > limit ? nearest : observations, stamp);
  }
  last_links_.clear();
  for (std::size_t i = 0; i < observations.size(); ++i) {
    AssociationLink link;
    link.range_m = observations[i].range_bearing.x();
    link.bearing_rad = observations[i].range_bearing.y();
    if (i < report.landmark_ids.size()) link.landmark_id = report.landmark_ids[i];
    last_links_.push_back(link);
  }
  if (report.association_budget_exhausted) ++counts_.association_budget_exhausted;
  counts_.landmarks_refused_at_limit += static_cast<std::size_t>(report.refused_at_landmark_limit);
  ++counts_.observation_sets;
  counts_.observations_used += static_cast<std::size_t>(report.updated + report.added);
  counts_.observations_rejected += static_cast<std::size_t>(report.rejected);
  counts_.landmarks_added += static_cast<std::size_t>(report.added);
}

void SlamRunner::process(const SensorEvent& event) {
  if (auto why = implausibleReading(event)) {
    ++counts_.readings_skipped;
    if (skip_reasons_.size() < kKeptSkipReasons) {
      skip_reasons_.push_back("t=" + std::to_string(headerOf(event).capture.seconds()) + " s " + *why);
    }
    return;
  }
  if (isTruth(event)) {
    if (const auto* truth = std::get_if<GroundTruthPose>(&event)) {
      truth_.push_back({truth->header.capture.seconds(), truth->world_from_body});
      ++counts_.truth_samples;
    }
    return;
  }
  const double t = headerOf(event).capture.seconds();
  advanceTo(t);

  if (const auto* vw = std::get_if<VelocityOdometry>(&event)) {
    if (options_.velocity_delay_s > 0.0) {
      pending_velocities_.push_back({t + options_.velocity_delay_s, HeldVelocity{vw->forward_mps, vw->yaw_rate_radps}});
    } else {
      holdVelocity(vw->forward_mps, vw->yaw_rate_radps);
    }
    if (!holdingOdometry()) record(t);
    return;
  }
  if (const auto* delta = std::get_if<PoseDeltaOdometry>(&event)) {
    const double dt = last_delta_t_s_ ? t - *last_delta_t_s_ : 0.0;
    last_delta_t_s_ = t;
    applyOdometry(incrementFromDelta(delta->previous_from_current, dt, options_.odometry));
    // Held odometry has not moved the estimate: the next scan's row will show it.
    if (!holdingOdometry()) record(t);
    return;
  }
  if (const auto* vo = std::get_if<TranslationOdometry>(&event)) {
    const double dt = last_vo_t_s_ ? t - *last_vo_t_s_ : 0.0;
    last_vo_t_s_ = t;
    last_vo_had_rotation_ = vo->rotation_rad.has_value();
    // A late increment may be missing the motion of refused frames (odometry_gap.h).
    const Eigen::Matrix3d gap = vo_gap_.add(dt, vo->delta_m, vo->rotation_rad.value_or(0.0));
    {
      const Stopwatch watch(filter_seconds_);
      if (compassIsControl() && heading_rad_) {
        const PoseIncrement inc = incrementFromTranslation(vo->delta_m, vo->covariance_m2, dt, options_.odometry);
        filter_->predictWithAbsoluteHeading(vo->delta_m,
                                            inc.covariance.topLeftCorner<2, 2>() + gap.topLeftCorner<2, 2>(),
                                            *heading_rad_, options_.compass_sigma_rad);
      } else if (vo->rotation_rad && options_.compass_use != CompassUse::kControl) {
        PoseIncrement inc = incrementFromVisualOdometry(vo->delta_m, vo->covariance_m2, *vo->rotation_rad,
                                                        vo->rotation_variance_rad2, dt, options_.odometry);
        inc.covariance += gap;
        filter_->predict(inc);
      } else {
        PoseIncrement inc = incrementFromTranslation(vo->delta_m, vo->covariance_m2, dt, options_.odometry);
        inc.covariance += gap;
        filter_->predict(inc);
      }
    }
    ++counts_.predictions;
    record(t);
    return;
  }
  if (const auto* heading = std::get_if<HeadingMeasurement>(&event)) {
    heading_rad_ = heading->heading_rad;
    ++counts_.headings;
    // Auto: a measurement until visual odometry without a turn of its own shows up to take the
    // heading as its control.
    if (!compassIsControl()) correctHeading(*heading);
    record(t);
    return;
  }
  if (const auto* sightings = std::get_if<LandmarkSightings>(&event)) {
    std::vector<Observation> observations;
    observations.reserve(sightings->sightings.size());
    for (const auto& s : sightings->sightings) observations.push_back(toObservation(s));
    correct(observations, sightings->header.capture);
    record(t);
    return;
  }
  if (const auto* scan = std::get_if<RangeScanEvent>(&event)) {
    ++counts_.scans;
    const FeatureProfile profile =
        options_.feature_profile.value_or(profileForScan(scan->scan.readings.size()));
    if (options_.scan_matching && scan->scan.readings.size() >= kDenseScanMinReadings) {
      matchDenseScan(scan->scan);
    }
    if (!last_scan_update_t_s_ || t - *last_scan_update_t_s_ >= options_.scan_update_interval_s) {
      correctWithCorners(*scan, t, profile);
    }
    record(t);
    return;
  }
  // Camera frames and pilot commands carry nothing for the filter itself.
}

bool SlamRunner::compassIsControl() const {
  if (options_.compass_use == CompassUse::kControl) return true;
  return options_.compass_use == CompassUse::kAuto && last_vo_t_s_ && !last_vo_had_rotation_;
}

void SlamRunner::correctHeading(const HeadingMeasurement& heading) {
  const double sigma = heading.sigma_rad > 0.0 ? heading.sigma_rad : options_.compass_sigma_rad;
  const std::optional<HeadingFix> fix = compass_gate_.add(heading.header.capture.seconds(), heading.heading_rad, sigma,
                                                         filter_->pose().theta(), filter_->poseCovariance()(2, 2));
  counts_.headings_refused = compass_gate_.refusedReadings();
  counts_.compass_recoveries = compass_gate_.recoveries();
  if (!fix) return;
  const Stopwatch watch(filter_seconds_);
  if (fix->widen_pose_factor > 1.0) filter_->widenPoseUncertainty(fix->widen_pose_factor);
  filter_->correctHeading(fix->heading_rad, fix->sigma_rad);
}

void SlamRunner::matchDenseScan(const RangeScan& scan) {
  PreparedScan prepared;
  {
    const Stopwatch watch(scan_matching_seconds_);
    prepared = scan_matcher_.prepare(scan);
  }
  if (!dense_scan_map_.empty()) {
    // Without odometry since the last scan, the match alone within a broad prior.
    PoseIncrement prior;
    PoseIncrement raw;
    if (held_odometry_) {
      raw = *held_odometry_;
      // Odometry configured as exact (all motion noise 0) is believed to a micrometre, so that
      // the prior stays invertible.
      raw.covariance.diagonal().array() += kOdometryVarianceFloor;
      // The odometry as good as the recent matches measured it: the prior of the match and,
      // when the match is refused, the motion itself.
      prior = options_.scan_matcher.calibrate_odometry ? odometry_calibration_.calibrated(raw) : raw;
    } else {
      prior.covariance = Eigen::Vector3d(kNoOdometrySigmaM * kNoOdometrySigmaM, kNoOdometrySigmaM * kNoOdometrySigmaM,
                                         kNoOdometrySigmaRad * kNoOdometrySigmaRad)
                             .asDiagonal();
    }
    ScanMatch match;
    {
      const Stopwatch watch(scan_matching_seconds_);
      // Plausibility is judged against the odometry's own model, not the calibrated prior.
      match = held_odometry_ ? scan_matcher_.match(dense_scan_map_.reference(), prepared, prior,
                                                   options_.scan_matcher.calibrate_odometry
                                                       ? odometry_calibration_.plausibility(raw)
                                                       : raw.covariance)
                             : scan_matcher_.match(dense_scan_map_.reference(), prepared, prior);
      if (held_odometry_ && options_.scan_matcher.calibrate_odometry) odometry_calibration_.add(raw, match);
    }
    // Matches that have steadily disagreed with the odometry more than its model allows are
    // not followed until they agree again (odometry_agreement.h).
    if (held_odometry_) odometry_agreement_.add(raw, match);
    const bool overruled = match.matched() && held_odometry_ && odometry_agreement_.disagrees();
    const bool follow = match.matched() && !overruled;
    // A refused match leaves the odometry as it was, with its model's covariance (not the
    // calibrated prior's, which a refusal puts in doubt); with none, the robot stays put.
    if (follow || held_odometry_) {
      const Stopwatch watch(filter_seconds_);
      filter_->predict(follow ? match.increment : raw);
      ++counts_.predictions;
    }
    ++(match.matched() ? counts_.scans_matched : counts_.scan_matches_refused);
    if (overruled) ++counts_.scan_matches_overruled;
    const Pose2 moved = follow ? match.increment.delta : (held_odometry_ ? raw.delta : Pose2());
    last_scan_match_ = match;
    const Stopwatch watch(scan_matching_seconds_);
    dense_scan_map_.add(std::move(prepared), moved, match.matched());
  } else {
    dense_scan_map_.add(std::move(prepared), Pose2());
  }
  held_odometry_.reset();
}

void SlamRunner::correctWithCorners(const RangeScanEvent& scan, double t_s, FeatureProfile profile) {
  const FeatureExtractor& extractor =
      profile == FeatureProfile::kDense ? dense_features_ : rangefinder_features_;
  const ScanFeatures features = extractor.extract(scan.scan);
  std::vector<Observation> observations;
  std::vector<std::size_t> observed_corners;  // per observation, its corner in last_corners_
  const double sigma = options_.corner_position_sigma_m;
  const double range_error_per_m =
      profile == FeatureProfile::kRangefinder ? options_.rangefinder_range_error_per_m : 0.0;
  last_lines_ = features.lineFeatures();
  last_corners_ = features.cornerFeatures();
  for (std::size_t c = 0; c < last_corners_.size(); ++c) {
    const CornerFeature& corner = last_corners_[c];
    Observation o;
    o.range_bearing = {corner.range_m, corner.bearing_rad};
    o.covariance = cornerObservationCovariance(corner.covariance_range_bearing, corner.range_m, sigma, range_error_per_m);
    if (!o.covariance.allFinite() || o.covariance.determinant() <= 0.0) continue;
    observations.push_back(o);
    observed_corners.push_back(c);
  }
  counts_.corners += observations.size();
  if (!observations.empty()) {
    correct(observations, scan.header.capture);
    last_scan_update_t_s_ = t_s;
    for (std::size_t i = 0; i < last_links_.size(); ++i) {
      last_corners_[observed_corners[i]].associated_landmark = last_links_[i].landmark_id;
    }
  }
}

}  // namespace tankside::core
