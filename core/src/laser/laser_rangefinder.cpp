#include "tankside/core/laser/laser_rangefinder.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "line_pair_search.h"
#include "tankside/core/laser/two_group_partition.h"

namespace tankside::core {

namespace {

using laser_detail::kSideWindowPx;
using laser_detail::LineProfile;
using laser_detail::PairChoice;
using laser_detail::PairGeometry;


double median(std::vector<double> values) { return laser_detail::medianInPlace(values); }

// What one column says about its segment.
struct ColumnFinding {
  bool any_ridge = false;
  bool paired = false;
  bool ambiguous = false;
  double separation_px = 0.0;
  double midpoint_px = 0.0;  // undistorted row
};

}  // namespace

LaserRangefinder::LaserRangefinder(const CameraModel& camera, const LaserRangefinderOptions& options)
    : camera_(camera), options_(options) {
  options_.check();
  const CameraIntrinsics& k = camera_.intrinsics();
  column_width_px_ = options_.method == LaserMethod::kRefined ? options_.profile_width_px : 1;
  // Each strip must have columns of its own: more strips than the image can hold would share
  // pixels and report the same lines as many "valid" ranges.
  const long columns_needed =
      static_cast<long>(options_.segments) * options_.columns_per_segment * column_width_px_;
  if (columns_needed > k.width_px) {
    throw std::invalid_argument(
        "laser.segments " + std::to_string(options_.segments) + " x laser.columns_per_segment " +
        std::to_string(options_.columns_per_segment) +
        (column_width_px_ > 1 ? " x laser.profile_width_px " + std::to_string(column_width_px_) : "") +
        " needs " + std::to_string(columns_needed) + " image columns, the image has " +
        std::to_string(k.width_px));
  }
  std::vector<double> columns;
  for (int s = 0; s < options_.segments; ++s) {
    for (double u : columnsOf(s)) {
      for (int w = 0; w < column_width_px_; ++w) columns.push_back(u + w - 0.5 * (column_width_px_ - 1));
    }
  }
  int row_begin = 0;
  int row_end = k.height_px;
  if (options_.method == LaserMethod::kRefined) {
    // The lines can only be where a wall at min_depth_m or beyond puts them.
    const double reach = k.fy_px * (std::abs(options_.centre_offset_m) + 0.5 * options_.baseline_m) /
                         options_.min_depth_m;
    const double margin = options_.line_halfwidth_px + kSideWindowPx + options_.midline_tolerance_px +
                          options_.midline_tolerance_fraction * reach + 4.0;
    row_begin = std::max(0, static_cast<int>(std::floor(k.cy_px - reach - margin)));
    row_end = std::min(k.height_px, static_cast<int>(std::ceil(k.cy_px + reach + margin)) + 1);
    if (row_end <= row_begin) row_end = std::min(k.height_px, row_begin + 1);
  }
  sampler_ = UndistortedColumnSampler(camera_, std::move(columns), row_begin, row_end, column_width_px_);
}

std::vector<double> LaserRangefinder::columnsOf(int segment) const {
  const double width = camera_.intrinsics().width_px;
  const double segment_px = width / options_.segments;
  const double centre = (segment + 0.5) * segment_px - 0.5;
  const int m = options_.columns_per_segment;
  std::vector<double> columns;
  for (int j = 0; j < m; ++j) columns.push_back(centre + (j - 0.5 * (m - 1)) * segment_px / m);
  return columns;
}

LaserScan LaserRangefinder::emptyScan() const {
  LaserScan scan;
  scan.method = options_.method;
  const CameraIntrinsics& k = camera_.intrinsics();
  const double segment_px = static_cast<double>(k.width_px) / options_.segments;
  for (int s = 0; s < options_.segments; ++s) {
    LaserSegment segment;
    segment.index = s;
    segment.centre_column_px = (s + 0.5) * segment_px - 0.5;
    segment.bearing_rad = -std::atan((segment.centre_column_px - k.cx_px) / k.fx_px);
    scan.segments.push_back(segment);
  }
  return scan;
}

LaserScan LaserRangefinder::measure(const cv::Mat& frame_bgr, LaserDiagnostics* diagnostics) {
  sampler_.checkFrame(frame_bgr);
  if (diagnostics != nullptr) {
    *diagnostics = LaserDiagnostics{};
    diagnostics->method = options_.method;
    diagnostics->row_begin = sampler_.rowBegin();
    diagnostics->row_end = sampler_.rowEnd();
  }
  return options_.method == LaserMethod::kPaper ? measurePaper(frame_bgr, diagnostics)
                                                : measureRefined(frame_bgr, diagnostics);
}

void LaserRangefinder::finishSegment(LaserSegment& segment, double separation_px,
                                     double separation_sigma_px, double midpoint_px) const {
  const double fy = camera_.intrinsics().fy_px;
  const double b = options_.baseline_m;
  const double depth = b * fy / separation_px;  // eq. (4)
  segment.separation_px = separation_px;
  segment.upper_row_px = midpoint_px - 0.5 * separation_px;
  segment.lower_row_px = midpoint_px + 0.5 * separation_px;
  if (options_.method == LaserMethod::kRefined &&
      !(depth >= options_.min_depth_m && depth <= options_.max_depth_m)) {
    segment.validity = SegmentValidity::kOutOfRange;
    return;
  }
  segment.validity = SegmentValidity::kValid;
  segment.depth_m = depth;
  segment.range_m = depth / std::cos(segment.bearing_rad);
  segment.sigma_m = depth * depth / (fy * b) * separation_sigma_px;  // eq. (9)
}

LaserScan LaserRangefinder::measurePaper(const cv::Mat& frame_bgr, LaserDiagnostics* diagnostics) {
  LaserScan scan = emptyScan();
  sampler_.sampleGreen(frame_bgr, green_);
  const int rows = sampler_.rowCount();
  const int m = options_.columns_per_segment;
  const std::size_t n = static_cast<std::size_t>(options_.maxima_per_column);
  std::vector<double> maxima_rows;
  std::vector<std::pair<float, int>> maxima;
  for (LaserSegment& segment : scan.segments) {
    maxima_rows.clear();
    bool inside = false;
    const std::size_t first_trace = diagnostics != nullptr ? diagnostics->columns.size() : 0;
    const std::vector<double> column_px = diagnostics != nullptr ? columnsOf(segment.index) : std::vector<double>{};
    for (int j = 0; j < m; ++j) {
      const int column = segment.index * m + j;
      const float* g = green_.data() + static_cast<std::size_t>(column) * rows;
      const int first = sampler_.firstInside(column);
      const int last = sampler_.lastInside(column);
      inside = inside || last - first >= 3;
      // The n largest local maxima of the green plane, each above the threshold.
      maxima.clear();
      for (int i = first + 1; i + 1 < last; ++i) {
        if (g[i] >= g[i - 1] && g[i] > g[i + 1] && g[i] >= options_.threshold) maxima.emplace_back(g[i], i);
      }
      const std::size_t keep = std::min(n, maxima.size());
      std::partial_sort(maxima.begin(), maxima.begin() + static_cast<long>(keep), maxima.end(),
                        [](const auto& a, const auto& b) { return a.first > b.first; });
      for (std::size_t k = 0; k < keep; ++k) {
        maxima_rows.push_back(static_cast<double>(sampler_.rowBegin() + maxima[k].second));
      }
      if (diagnostics != nullptr) {
        LaserColumnTrace trace;
        trace.segment = segment.index;
        trace.column_px = column_px[static_cast<std::size_t>(j)];
        trace.used = true;
        for (std::size_t k = 0; k < keep; ++k) {
          trace.maxima.push_back({static_cast<double>(sampler_.rowBegin() + maxima[k].second), -1});
        }
        diagnostics->columns.push_back(std::move(trace));
      }
    }
    if (!inside) {
      segment.validity = SegmentValidity::kOutsideImage;
      continue;
    }
    if (maxima_rows.size() < 2) {
      segment.validity = SegmentValidity::kNoLine;
      continue;
    }
    const TwoGroupPartition groups = partitionIntoTwoGroups(maxima_rows);  // eq. (7)
    if (diagnostics != nullptr && groups.high_count > 0) {
      for (std::size_t c = first_trace; c < diagnostics->columns.size(); ++c) {
        for (LaserColumnMaximum& maximum : diagnostics->columns[c].maxima) {
          maximum.group = maximum.row_px < groups.split ? 0 : 1;
        }
      }
    }
    if (groups.high_count == 0) {
      segment.validity = SegmentValidity::kOneLine;
      continue;
    }
    segment.columns_used = m;
    finishSegment(segment, groups.high_mean - groups.low_mean, options_.paper_separation_sigma_px,
                  0.5 * (groups.low_mean + groups.high_mean));
  }
  return scan;
}


LaserScan LaserRangefinder::measureRefined(const cv::Mat& frame_bgr, LaserDiagnostics* diagnostics) {
  LaserScan scan = emptyScan();
  sampler_.sampleGreen(frame_bgr, green_);
  const CameraIntrinsics& k = camera_.intrinsics();
  const int rows = sampler_.rowCount();
  const int m = options_.columns_per_segment;
  const int h = static_cast<int>(std::lround(options_.line_halfwidth_px));
  PairGeometry geometry;
  geometry.cy_px = k.cy_px;
  geometry.sep_min_px = k.fy_px * options_.baseline_m / options_.max_depth_m;
  geometry.sep_max_px = k.fy_px * options_.baseline_m / options_.min_depth_m;
  geometry.midline_slope = options_.centre_offset_m / options_.baseline_m;
  geometry.tolerance_px = options_.midline_tolerance_px;
  geometry.tolerance_fraction = options_.midline_tolerance_fraction;
  const int need = std::max(2, static_cast<int>(std::ceil(options_.min_column_fraction * m - 1e-9)));

  profile_.assign(static_cast<std::size_t>(rows), 0.0f);
  std::vector<ColumnFinding> findings(static_cast<std::size_t>(m));
  std::vector<double> seps;
  std::vector<double> offsets;
  std::vector<double> mids;

  for (LaserSegment& segment : scan.segments) {
    // Each column's profile: the average of its adjacent pixel columns; rows outside any of
    // them are unusable.
    int seg_first = 0;
    int seg_last = rows;
    bool inside = false;
    for (int j = 0; j < m; ++j) {
      ColumnFinding& finding = findings[static_cast<std::size_t>(j)];
      finding = ColumnFinding{};
      const int profile = segment.index * m + j;
      const float* g = green_.data() + static_cast<std::size_t>(profile) * rows;
      const int first = sampler_.firstInside(profile);
      const int last = sampler_.lastInside(profile);
      seg_first = std::max(seg_first, first);
      seg_last = std::min(seg_last, last);
      if (last - first < 2 * (h + kSideWindowPx) + 3) continue;
      inside = true;
      const PairChoice pair = laser_detail::findLinePair({g, first, last, profile, 1}, frame_bgr, sampler_, options_,
                                                         scratch_, options_.min_contrast_dn, geometry, &finding.any_ridge);
      finding.paired = pair.found;
      finding.ambiguous = pair.ambiguous;
      finding.separation_px = pair.separation_px;
      finding.midpoint_px = pair.midpoint_px;
    }
    const std::size_t first_trace = diagnostics != nullptr ? diagnostics->columns.size() : 0;
    if (diagnostics != nullptr) {
      const std::vector<double> column_px = columnsOf(segment.index);
      for (int j = 0; j < m; ++j) {
        const ColumnFinding& f = findings[static_cast<std::size_t>(j)];
        LaserColumnTrace trace;
        trace.segment = segment.index;
        trace.column_px = column_px[static_cast<std::size_t>(j)];
        if (f.paired) {
          trace.maxima.push_back({f.midpoint_px - 0.5 * f.separation_px, 0});
          trace.maxima.push_back({f.midpoint_px + 0.5 * f.separation_px, 1});
        }
        diagnostics->columns.push_back(std::move(trace));
      }
    }
    if (!inside) {
      segment.validity = SegmentValidity::kOutsideImage;
      continue;
    }

    // The segment: the columns that agree on one separation, fitted as a straight line across
    // the segment (a plane's 1 / depth is linear in the column) and read at its centre.
    seps.clear();
    int ridged = 0;
    int paired = 0;
    int ambiguous = 0;
    for (const ColumnFinding& f : findings) {
      ridged += f.any_ridge ? 1 : 0;
      paired += f.paired ? 1 : 0;
      ambiguous += f.paired && f.ambiguous ? 1 : 0;
      if (f.paired && !f.ambiguous) seps.push_back(f.separation_px);
    }
    SegmentValidity reason = ambiguous > 0 && paired >= need ? SegmentValidity::kAmbiguous
                             : paired > 0                    ? SegmentValidity::kInconsistent
                             : ridged > 0                    ? SegmentValidity::kOneLine
                                                             : SegmentValidity::kNoLine;
    if (static_cast<int>(seps.size()) >= need) {
      const double centre_sep = median(seps);
      const double agree = std::max(0.5, options_.column_agreement_fraction * centre_sep);
      const std::vector<double> columns = columnsOf(segment.index);
      offsets.clear();
      seps.clear();
      mids.clear();
      for (int j = 0; j < m; ++j) {
        const ColumnFinding& f = findings[static_cast<std::size_t>(j)];
        if (!f.paired || f.ambiguous || std::abs(f.separation_px - centre_sep) > agree) continue;
        if (diagnostics != nullptr) diagnostics->columns[first_trace + static_cast<std::size_t>(j)].used = true;
        offsets.push_back(columns[static_cast<std::size_t>(j)] - segment.centre_column_px);
        seps.push_back(f.separation_px);
        mids.push_back(f.midpoint_px);
      }
      const int used = static_cast<int>(seps.size());
      if (used >= need) {
        double intercept = std::accumulate(seps.begin(), seps.end(), 0.0) / used;
        double residual_var = 0.0;
        if (used >= 3) {
          const double mean_x = std::accumulate(offsets.begin(), offsets.end(), 0.0) / used;
          double sxx = 0.0;
          double sxy = 0.0;
          for (int i = 0; i < used; ++i) {
            sxx += (offsets[i] - mean_x) * (offsets[i] - mean_x);
            sxy += (offsets[i] - mean_x) * (seps[i] - intercept);
          }
          const double slope = sxx > 0.0 ? sxy / sxx : 0.0;
          intercept -= slope * mean_x;
          for (int i = 0; i < used; ++i) {
            const double r = seps[i] - (intercept + slope * offsets[i]);
            residual_var += r * r;
          }
          residual_var /= (used - 2);
        }
        segment.columns_used = used;
        const double floor = options_.separation_sigma_floor_px;
        finishSegment(segment, intercept, std::sqrt(floor * floor + residual_var / used), median(mids));
        continue;
      }
      reason = SegmentValidity::kInconsistent;
    }

    // Too faint or broken up for the columns alone: the whole segment's columns averaged into
    // one profile (the lines are nearly straight across one segment) gain sqrt(m) in signal
    // to noise, at the price of the fit across the segment.
    if (!options_.segment_average || seg_last - seg_first < 2 * (h + kSideWindowPx) + 3) {
      segment.validity = reason;
      continue;
    }
    float* average = profile_.data();
    for (int i = seg_first; i < seg_last; ++i) {
      float sum = 0.0f;
      for (int j = 0; j < m; ++j) sum += green_[static_cast<std::size_t>(segment.index * m + j) * rows + i];
      average[i] = sum / static_cast<float>(m);
    }
    bool any_ridge = false;
    const PairChoice pair =
        laser_detail::findLinePair({average, seg_first, seg_last, segment.index * m, m}, frame_bgr, sampler_, options_,
                                   scratch_, options_.min_contrast_dn / std::sqrt(m), geometry, &any_ridge);
    if (!pair.found || pair.ambiguous) {
      segment.validity = pair.ambiguous ? SegmentValidity::kAmbiguous : reason;
      continue;
    }
    segment.columns_used = m;
    const double floor = options_.separation_sigma_floor_px;
    finishSegment(segment, pair.separation_px, std::hypot(floor, pair.separation_sigma_px), pair.midpoint_px);
  }
  return scan;
}

}  // namespace tankside::core
