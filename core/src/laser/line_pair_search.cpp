#include "line_pair_search.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Dense>

namespace tankside::core::laser_detail {

namespace {

constexpr int kMaxCandidates = 8;      // strongest ridges kept per column
constexpr float kSaturatedDn = 250.0f;
constexpr double kAmbiguityRatio = 0.8;   // a rival pair this strong makes a column ambiguous
constexpr double kRivalSeparationPx = 1.5;
constexpr double kNoiseThresholdSigmas = 5.0;


// One candidate line crossing in a column profile.
struct Ridge {
  double row = 0.0;        // sub-pixel, index into the profile
  double contrast = 0.0;   // above the brighter side's background
  double row_sigma = 0.0;  // uncertainty of row from the profile's noise
  int peak = 0;            // the strongest pixel, index into the profile
  int far_row = -1;        // partners: the background row away from the known line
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

PairChoice findLinePair(const LineProfile& profile, const cv::Mat& frame, const UndistortedColumnSampler& sampler,
                        const LaserRangefinderOptions& options, LaserRidgeScratch& scratch, double min_contrast_dn,
                        const PairGeometry& geometry, bool* any_ridge) {
  ProfileSearch search(profile.green, profile.first, profile.last, profile.colour_first, profile.colour_count, frame,
                       sampler, options, scratch);
  return search.search(min_contrast_dn, geometry, any_ridge);
}

}  // namespace tankside::core::laser_detail
