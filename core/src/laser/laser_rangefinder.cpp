#include "tankside/core/laser/laser_rangefinder.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Dense>

#include "tankside/core/laser/two_group_partition.h"

namespace tankside::core {

namespace {

constexpr int kSideWindowPx = 3;       // rows averaged for the background on each side
constexpr int kMaxCandidates = 8;      // strongest ridges kept per column
constexpr float kSaturatedDn = 250.0f;
constexpr double kAmbiguityRatio = 0.8;   // a rival pair this strong makes a column ambiguous
constexpr double kRivalSeparationPx = 1.5;
constexpr double kNoiseThresholdSigmas = 5.0;

// The median of `values`, reordering them.
template <typename T>
double medianInPlace(std::vector<T>& values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(values.begin(), values.begin() + static_cast<long>(mid)));
  }
  return m;
}

double median(std::vector<double> values) { return medianInPlace(values); }

// One candidate line crossing in a column profile.
struct Ridge {
  double row = 0.0;        // sub-pixel, index into the profile
  double contrast = 0.0;   // above the brighter side's background
  double row_sigma = 0.0;  // uncertainty of row from the profile's noise
  int peak = 0;            // the strongest pixel, index into the profile
  int far_row = -1;        // partners: the background row away from the known line
};

// What one column says about its segment.
struct ColumnFinding {
  bool any_ridge = false;
  bool paired = false;
  bool ambiguous = false;
  double separation_px = 0.0;
  double midpoint_px = 0.0;  // undistorted row
};

// Sub-pixel centre of the ridge whose strongest pixel is `i`: the middle of a saturated run,
// otherwise a Gaussian through the three background-subtracted values around the peak.
double ridgeCentre(const float* g, const float* smooth, int i, int first, int last, float background) {
  if (g[i] >= kSaturatedDn) {
    int a = i;
    int b = i;
    while (a - 1 >= first && g[a - 1] >= kSaturatedDn) --a;
    while (b + 1 < last && g[b + 1] >= kSaturatedDn) ++b;
    // A clipped Gaussian: the unclipped flanks on both sides still follow it, and the log of
    // a Gaussian is a parabola whose vertex is the centre.
    double s[5] = {0.0, 0.0, 0.0, 0.0, 0.0};  // sums of v^0..v^4
    double t[3] = {0.0, 0.0, 0.0};            // sums of y v^0..v^2
    int sides = 0;
    const float floor_dn = background + 0.15f * (kSaturatedDn - background);
    for (int side = -1; side <= 1; side += 2) {
      int used = 0;
      for (int k = 1; k <= 4; ++k) {
        const int v = side < 0 ? a - k : b + k;
        if (v < first || v >= last || !(g[v] > floor_dn && g[v] < kSaturatedDn)) continue;
        const double x = v - i;
        const double y = std::log(g[v] - background);
        double p = 1.0;
        for (int n = 0; n < 5; ++n, p *= x) s[n] += p;
        t[0] += y;
        t[1] += y * x;
        t[2] += y * x * x;
        ++used;
      }
      sides += used > 0 ? 1 : 0;
    }
    if (sides == 2 && s[0] >= 3.0) {
      Eigen::Matrix3d normal;
      normal << s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4];
      const Eigen::Vector3d c = normal.ldlt().solve(Eigen::Vector3d(t[0], t[1], t[2]));
      if (c.allFinite() && c[2] < 0.0) {
        const double centre = i - c[1] / (2.0 * c[2]);
        if (centre >= a - 1.0 && centre <= b + 1.0) return centre;
      }
    }
    // Otherwise each end by where the profile crosses the saturation level.
    double lo = a;
    double hi = b;
    if (a - 1 >= first) lo = a - (g[a] - kSaturatedDn) / std::max(1e-3f, g[a] - g[a - 1]);
    if (b + 1 < last) hi = b + (g[b] - kSaturatedDn) / std::max(1e-3f, g[b] - g[b + 1]);
    return 0.5 * (std::clamp(lo, a - 1.0, static_cast<double>(a)) + std::clamp(hi, static_cast<double>(b), b + 1.0));
  }
  const double l = smooth[i - 1] - background;
  const double c = smooth[i] - background;
  const double r = smooth[i + 1] - background;
  double offset = 0.0;
  if (l > 0.0 && c > 0.0 && r > 0.0) {
    const double ll = std::log(l);
    const double lc = std::log(c);
    const double lr = std::log(r);
    const double denom = ll - 2.0 * lc + lr;
    if (denom < 0.0) offset = 0.5 * (ll - lr) / denom;
  } else {
    const double denom = l - 2.0 * c + r;
    if (denom < 0.0) offset = 0.5 * (l - r) / denom;
  }
  return i + std::clamp(offset, -0.5, 0.5);
}

}  // namespace

LaserRangefinder::LaserRangefinder(const CameraModel& camera, const LaserRangefinderOptions& options)
    : camera_(camera), options_(options) {
  options_.check();
  const CameraIntrinsics& k = camera_.intrinsics();
  column_width_px_ = options_.method == LaserMethod::kRefined ? options_.profile_width_px : 1;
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

LaserScan LaserRangefinder::measure(const cv::Mat& frame_bgr) {
  sampler_.checkFrame(frame_bgr);
  return options_.method == LaserMethod::kPaper ? measurePaper(frame_bgr) : measureRefined(frame_bgr);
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

LaserScan LaserRangefinder::measurePaper(const cv::Mat& frame_bgr) {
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

namespace {

// The lasers' geometry as the pairing step needs it, in undistorted rows.
struct PairGeometry {
  double cy_px = 0.0;
  double sep_min_px = 0.0;
  double sep_max_px = 0.0;
  double midline_slope = 0.0;  // expected midpoint = cy - slope * separation
  double tolerance_px = 0.0;
  double tolerance_fraction = 0.0;
};

struct PairChoice {
  bool found = false;
  bool ambiguous = false;
  double top_row = 0.0;     // profile indices of the two lines
  double bottom_row = 0.0;
  std::size_t ridge_a = 0;  // the pair's two ridges in the list searched
  std::size_t ridge_b = 0;
  double separation_px = 0.0;
  double midpoint_px = 0.0;
  double separation_sigma_px = 0.0;  // from the two centres' noise
};

// The pair of ridges that fits the lasers' geometry best, by its weaker line; ambiguous when
// a pair of another separation is nearly as strong.
PairChoice pickPair(const std::vector<Ridge>& ridges, int row_offset, const PairGeometry& geometry) {
  PairChoice choice;
  double best = -1.0;
  std::size_t best_a = 0;
  std::size_t best_c = 0;
  for (std::size_t a = 0; a < ridges.size(); ++a) {
    for (std::size_t c = a + 1; c < ridges.size(); ++c) {
      const double top = std::min(ridges[a].row, ridges[c].row) + row_offset;
      const double bottom = std::max(ridges[a].row, ridges[c].row) + row_offset;
      const double sep = bottom - top;
      if (sep < geometry.sep_min_px || sep > geometry.sep_max_px) continue;
      const double mid = 0.5 * (top + bottom);
      const double expected = geometry.cy_px - geometry.midline_slope * sep;
      if (std::abs(mid - expected) > geometry.tolerance_px + geometry.tolerance_fraction * sep) continue;
      const double score = std::min(ridges[a].contrast, ridges[c].contrast);
      if (score > best) {
        best = score;
        best_a = a;
        best_c = c;
        choice.separation_px = sep;
        choice.midpoint_px = mid;
        choice.top_row = top - row_offset;
        choice.bottom_row = bottom - row_offset;
        choice.ridge_a = a;
        choice.ridge_b = c;
      }
    }
  }
  if (best < 0.0) return choice;
  choice.found = true;
  choice.separation_sigma_px = std::hypot(ridges[best_a].row_sigma, ridges[best_c].row_sigma);
  for (std::size_t a = 0; a < ridges.size() && !choice.ambiguous; ++a) {
    for (std::size_t c = a + 1; c < ridges.size(); ++c) {
      const double sep = std::abs(ridges[c].row - ridges[a].row);
      if (sep < geometry.sep_min_px || sep > geometry.sep_max_px) continue;
      if (std::abs(sep - choice.separation_px) <= kRivalSeparationPx) continue;
      const double mid = 0.5 * (ridges[a].row + ridges[c].row) + row_offset;
      const double expected = geometry.cy_px - geometry.midline_slope * sep;
      if (std::abs(mid - expected) > geometry.tolerance_px + geometry.tolerance_fraction * sep) continue;
      if (std::min(ridges[a].contrast, ridges[c].contrast) >= kAmbiguityRatio * best) {
        choice.ambiguous = true;
        break;
      }
    }
  }
  return choice;
}

// One column profile (or a segment's average of them) searched for the two lines.
class ProfileSearch {
 public:
  ProfileSearch(const float* g, int first, int last, int colour_first, int colour_count, const cv::Mat& frame,
                const UndistortedColumnSampler& sampler, const LaserRangefinderOptions& options,
                LaserRidgeScratch& scratch)
      : g_(g), first_(first), last_(last), colour_first_(colour_first), colour_count_(colour_count),
        frame_(frame), sampler_(sampler), options_(options), scratch_(scratch),
        h_(static_cast<int>(std::lround(options.line_halfwidth_px))),
        lo_(first + h_ + kSideWindowPx), hi_(last - h_ - kSideWindowPx) {}

  // The pair of lines in this profile, if the lasers' geometry admits one.
  PairChoice search(double min_contrast_dn, const PairGeometry& geometry, bool* any_ridge) {
    *any_ridge = false;
    if (hi_ - lo_ < 3) return {};
    prepare();
    const double threshold = std::max(min_contrast_dn, kNoiseThresholdSigmas * 0.85 * pixel_sigma_);
    std::vector<Ridge> ridges = findRidges(threshold);
    // The colour test costs samples of all three channels, so it is put to the pair found
    // rather than to every ridge; a ridge that fails it leaves and the pair is chosen again.
    PairChoice pair;
    while (true) {
      pair = pickPair(ridges, sampler_.rowBegin(), geometry);
      if (!pair.found) break;
      const bool a_green = isGreen(ridges[pair.ridge_a]);
      const bool b_green = isGreen(ridges[pair.ridge_b]);
      if (a_green && b_green) break;
      // Erase the later index first so that the earlier one stays valid.
      const std::size_t later = std::max(pair.ridge_a, pair.ridge_b);
      const std::size_t earlier = std::min(pair.ridge_a, pair.ridge_b);
      const bool later_green = later == pair.ridge_a ? a_green : b_green;
      const bool earlier_green = earlier == pair.ridge_a ? a_green : b_green;
      if (!later_green) ridges.erase(ridges.begin() + static_cast<long>(later));
      if (!earlier_green) ridges.erase(ridges.begin() + static_cast<long>(earlier));
    }
    if (!pair.found) {
      ridges.erase(std::remove_if(ridges.begin(), ridges.end(), [&](const Ridge& r) { return !isGreen(r); }),
                   ridges.end());
    }
    *any_ridge = !ridges.empty();
    // One line is clear and the other is not (a dimmer laser, or one masked by the bright
    // one's flank): look for the partner just where the geometry puts it.
    for (std::size_t k = 0; !pair.found && k < std::min<std::size_t>(2, ridges.size()); ++k) {
      const std::optional<Ridge> partner = findPartner(ridges[k], geometry, threshold);
      if (partner) pair = pickPair({ridges[k], *partner}, sampler_.rowBegin(), geometry);
    }
    if (pair.found) refineOverlappingPair(pair);
    return pair;
  }

 private:
  float mean(int a, int e) const {  // rows [a, e)
    return (scratch_.prefix[static_cast<std::size_t>(e)] - scratch_.prefix[static_cast<std::size_t>(a)]) /
           static_cast<float>(e - a);
  }
  float leftSide(int i) const { return mean(i - h_ - kSideWindowPx + 1, i - h_ + 1); }
  float rightSide(int i) const { return mean(i + h_, i + h_ + kSideWindowPx); }

  void prepare() {
    const std::size_t rows = static_cast<std::size_t>(sampler_.rowCount());
    scratch_.smooth.resize(rows);
    scratch_.ridge.resize(rows);
    scratch_.prefix.resize(rows + 1);
    scratch_.prefix[static_cast<std::size_t>(first_)] = 0.0f;
    for (int i = first_; i < last_; ++i) {
      scratch_.prefix[static_cast<std::size_t>(i) + 1] = scratch_.prefix[static_cast<std::size_t>(i)] + g_[i];
    }
    // Ridge strength: the smoothed value above the brighter of the two sides, so that a step
    // (the edge of the bright surface or of the floor) scores nothing and a line does.
    scratch_.noise.clear();
    for (int i = lo_; i < hi_; ++i) {
      scratch_.smooth[static_cast<std::size_t>(i)] = 0.25f * (g_[i - 1] + 2.0f * g_[i] + g_[i + 1]);
      scratch_.ridge[static_cast<std::size_t>(i)] =
          scratch_.smooth[static_cast<std::size_t>(i)] - std::max(leftSide(i), rightSide(i));
      // Every other row is plenty for a robust noise level.
      if ((i & 1) == 0) scratch_.noise.push_back(std::abs(g_[i] - 0.5f * (g_[i - 1] + g_[i + 1])));
    }
    // The profile's noise and clutter, robustly (lines cover only a few rows): the second
    // difference has 1.5 times the pixel variance, the ridge statistic about 0.7 of it.
    pixel_sigma_ = scratch_.noise.empty() ? 0.0 : 1.4826 * medianInPlace(scratch_.noise) / std::sqrt(1.5);
  }

  // White light (caustics, the lit surface, glare, grey wall texture) brightens blue and red
  // as much as green; the laser adds green alone unless it saturates the pixel. Colour is
  // averaged over the profile's own pixel columns, as its green is.
  bool looksGreen(int i, int above_row, int below_row) const {
    if (g_[i] >= kSaturatedDn || options_.max_colour_ratio <= 0.0) return true;
    cv::Vec3f centre(0.0f, 0.0f, 0.0f);
    cv::Vec3f above = centre;
    cv::Vec3f below = centre;
    for (int c = colour_first_; c < colour_first_ + colour_count_; ++c) {
      centre += sampler_.sampleBgr(frame_, c, i);
      above += sampler_.sampleBgr(frame_, c, above_row);
      below += sampler_.sampleBgr(frame_, c, below_row);
    }
    const cv::Vec3f side = above[1] > below[1] ? above : below;
    const float green_excess = centre[1] - side[1];
    const float other_excess = std::max(centre[0] - side[0], centre[2] - side[2]);
    if (green_excess > 0.0f && other_excess > options_.max_colour_ratio * green_excess) return false;
    // Laser light adds to what the wall reflects, so blue and red can only stay or rise a
    // little; a green mark on the wall changes its colour and makes them fall. The margin is
    // three sigma of the noise of these sums.
    const float other_drop = std::min(centre[0] - side[0], centre[2] - side[2]);
    const float margin = static_cast<float>(3.0 * std::sqrt(2.0 * colour_count_) * pixel_sigma_);
    return !(options_.max_colour_drop_ratio > 0.0 && green_excess > 0.0f &&
             other_drop < -(static_cast<float>(options_.max_colour_drop_ratio) * green_excess + margin));
  }

  bool isGreen(const Ridge& r) const {
    return r.far_row >= 0 ? looksGreen(r.peak, r.far_row, r.far_row) : looksGreen(r.peak, r.peak - h_ - 1, r.peak + h_ + 1);
  }

  Ridge makeRidge(int i, float contrast, float background) const {
    const float* smooth = scratch_.smooth.data();
    Ridge r;
    r.peak = i;
    r.row = ridgeCentre(g_, smooth, i, first_, last_, background);
    r.contrast = contrast;
    // A three-point peak fit moves by about 0.4 sigma / curvature for noise sigma per pixel.
    const double curvature = 2.0 * smooth[i] - smooth[i - 1] - smooth[i + 1];
    r.row_sigma = g_[i] >= kSaturatedDn ? 0.5 : std::min(0.5, 0.4 * pixel_sigma_ / std::max(curvature, 1e-3));
    return r;
  }

  std::vector<Ridge> findRidges(double threshold) const {
    std::vector<Ridge> ridges;
    const float* ridge = scratch_.ridge.data();
    for (int i = lo_ + 1; i + 1 < hi_; ++i) {
      if (!(ridge[i] >= threshold && ridge[i] >= ridge[i - 1] && ridge[i] > ridge[i + 1])) continue;
      ridges.push_back(makeRidge(i, ridge[i], std::min(leftSide(i), rightSide(i))));
    }
    std::sort(ridges.begin(), ridges.end(), [](const Ridge& a, const Ridge& c) { return a.contrast > c.contrast; });
    if (ridges.size() > kMaxCandidates) ridges.resize(kMaxCandidates);
    return ridges;
  }

  // The partner of `known` where the geometry predicts it: a peak of the smoothed profile that
  // stands above the background on the side away from `known` (the near side may be the
  // known line's own flank).
  std::optional<Ridge> findPartner(const Ridge& known, const PairGeometry& geometry, double threshold) const {
    const double v = known.row + sampler_.rowBegin();
    std::optional<Ridge> best;
    for (int below = 0; below < 2; ++below) {
      // Upper line at v: mid = v + sep / 2 = cy - slope sep; lower line at v: mid = v - sep / 2.
      const double sep = below == 0 ? (geometry.cy_px - v) / (0.5 + geometry.midline_slope)
                                    : (v - geometry.cy_px) / (0.5 - geometry.midline_slope);
      if (!(sep >= geometry.sep_min_px && sep <= geometry.sep_max_px)) continue;
      const double target = (below == 0 ? v + sep : v - sep) - sampler_.rowBegin();
      const double reach = geometry.tolerance_px + geometry.tolerance_fraction * sep;
      const int a = std::max(lo_ + 1, static_cast<int>(std::floor(target - reach)));
      const int e = std::min(hi_ - 1, static_cast<int>(std::ceil(target + reach)) + 1);
      const float* smooth = scratch_.smooth.data();
      for (int i = a; i < e; ++i) {
        if (!(smooth[i] >= smooth[i - 1] && smooth[i] > smooth[i + 1])) continue;
        const bool partner_below = below == 0;
        const float far_side = partner_below ? rightSide(i) : leftSide(i);
        const float contrast = smooth[i] - far_side;
        if (contrast < threshold || (best && contrast <= best->contrast)) continue;
        const int far_row = partner_below ? i + h_ + 1 : i - h_ - 1;
        if (!looksGreen(i, far_row, far_row)) continue;
        best = makeRidge(i, contrast, far_side);
        best->far_row = far_row;
      }
    }
    return best;
  }

  // Far away the two lines widen and their flanks overlap, which pulls each peak towards the
  // other and makes the separation too small. There both are fitted at once: two Gaussians
  // of one width on a linear background, by Gauss-Newton from the peak estimates.
  void refineOverlappingPair(PairChoice& pair) const {
    const int top = static_cast<int>(std::lround(pair.top_row));
    const int bottom = static_cast<int>(std::lround(pair.bottom_row));
    const float* smooth = scratch_.smooth.data();
    auto widthAt = [&](int i) {
      const double peak = smooth[i] - std::min(leftSide(i), rightSide(i));
      const double curvature = 2.0 * smooth[i] - smooth[i - 1] - smooth[i + 1];
      return curvature > 0.0 && peak > 0.0 ? std::sqrt(peak / curvature) : 1.0;
    };
    if (top <= lo_ || bottom >= hi_ - 1) return;
    const double sigma0 = std::clamp(0.5 * (widthAt(top) + widthAt(bottom)), 0.7, 8.0);
    const double sep = pair.bottom_row - pair.top_row;
    if (sep > 7.0 * sigma0) return;  // the flanks do not reach each other
    const int a = std::max(first_, static_cast<int>(std::floor(pair.top_row - 3.0 * sigma0 - 2.0)));
    const int e = std::min(last_, static_cast<int>(std::ceil(pair.bottom_row + 3.0 * sigma0 + 2.0)) + 1);
    for (int i = a; i < e; ++i) {
      if (g_[i] >= kSaturatedDn) return;  // clipped peaks are not Gaussians
    }
    const int n = e - a;
    if (n < 10) return;
    const double mid = 0.5 * (pair.top_row + pair.bottom_row);
    // p = [background, slope, amplitude 1, centre 1, amplitude 2, centre 2, sigma]
    Eigen::Matrix<double, 7, 1> p;
    const double base = std::min(g_[a], g_[e - 1]);
    p << base, 0.0, std::max(1.0, g_[top] - base), pair.top_row,
        std::max(1.0, g_[bottom] - base), pair.bottom_row, sigma0;
    Eigen::Matrix<double, 7, 7> jtj;
    double residual_sq = 0.0;
    for (int iteration = 0; iteration < 8; ++iteration) {
      jtj.setZero();
      Eigen::Matrix<double, 7, 1> jtr = Eigen::Matrix<double, 7, 1>::Zero();
      residual_sq = 0.0;
      for (int i = a; i < e; ++i) {
        const double v = i;
        const double inv_s2 = 1.0 / (p[6] * p[6]);
        const double d1 = v - p[3];
        const double d2 = v - p[5];
        const double g1 = std::exp(-0.5 * d1 * d1 * inv_s2);
        const double g2 = std::exp(-0.5 * d2 * d2 * inv_s2);
        const double model = p[0] + p[1] * (v - mid) + p[2] * g1 + p[4] * g2;
        const double r = g_[i] - model;
        Eigen::Matrix<double, 7, 1> j;
        j << 1.0, v - mid, g1, p[2] * g1 * d1 * inv_s2, g2, p[4] * g2 * d2 * inv_s2,
            (p[2] * g1 * d1 * d1 + p[4] * g2 * d2 * d2) * inv_s2 / p[6];
        jtj += j * j.transpose();
        jtr += j * r;
        residual_sq += r * r;
      }
      Eigen::Matrix<double, 7, 7> damped = jtj;
      damped.diagonal() *= 1.0 + 1e-3;
      const Eigen::Matrix<double, 7, 1> step = damped.ldlt().solve(jtr);
      if (!step.allFinite()) return;
      p += step;
      p[6] = std::clamp(p[6], 0.5, 12.0);
      if (step.segment<2>(3).cwiseAbs().maxCoeff() < 1e-3 && std::abs(step[5]) < 1e-3) break;
    }
    // Keep the fit only when it stays a pair of bright lines near where they were found.
    if (!(p[2] > 0.0 && p[4] > 0.0 && std::abs(p[3] - pair.top_row) < 1.5 && std::abs(p[5] - pair.bottom_row) < 1.5 &&
          p[5] > p[3])) {
      return;
    }
    const Eigen::Matrix<double, 7, 7> covariance = jtj.ldlt().solve(Eigen::Matrix<double, 7, 7>::Identity()) *
                                                   (residual_sq / std::max(1, n - 7));
    const double var_sep = covariance(3, 3) + covariance(5, 5) - 2.0 * covariance(3, 5);
    if (!(var_sep >= 0.0) || !std::isfinite(var_sep)) return;
    const double offset = pair.midpoint_px - 0.5 * (pair.top_row + pair.bottom_row);
    pair.top_row = p[3];
    pair.bottom_row = p[5];
    pair.separation_px = p[5] - p[3];
    pair.midpoint_px = 0.5 * (p[3] + p[5]) + offset;
    pair.separation_sigma_px = std::sqrt(var_sep);
  }

  const float* g_;
  int first_;
  int last_;
  int colour_first_;
  int colour_count_;
  const cv::Mat& frame_;
  const UndistortedColumnSampler& sampler_;
  const LaserRangefinderOptions& options_;
  LaserRidgeScratch& scratch_;
  int h_;
  int lo_;
  int hi_;
  double pixel_sigma_ = 0.0;
};

}  // namespace

LaserScan LaserRangefinder::measureRefined(const cv::Mat& frame_bgr) {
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
      ProfileSearch search(g, first, last, profile, 1, frame_bgr, sampler_, options_, scratch_);
      const PairChoice pair = search.search(options_.min_contrast_dn, geometry, &finding.any_ridge);
      finding.paired = pair.found;
      finding.ambiguous = pair.ambiguous;
      finding.separation_px = pair.separation_px;
      finding.midpoint_px = pair.midpoint_px;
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
    ProfileSearch search(average, seg_first, seg_last, segment.index * m, m, frame_bgr, sampler_, options_,
                         scratch_);
    bool any_ridge = false;
    const PairChoice pair = search.search(options_.min_contrast_dn / std::sqrt(m), geometry, &any_ridge);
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
