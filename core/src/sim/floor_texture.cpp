#include "tankside/core/sim/floor_texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "tankside/core/sim/procedural_texture.h"
#include "tankside/core/sim/sim_random.h"

namespace tankside::core {

namespace {

void requireRange(double value, double low, double high, const char* name) {
  if (!(value >= low && value <= high)) {
    throw std::invalid_argument(std::string("floor texture: ") + name + " " +
                                std::to_string(value) + " is outside [" + std::to_string(low) +
                                ", " + std::to_string(high) + "]");
  }
}

}  // namespace

void FloorTextureOptions::check() const {
  requireRange(texel_m, 0.0002, 0.05, "texel_m");
  requireRange(margin_m, 0.0, 10.0, "margin_m");
  requireRange(mean_dn, 20.0, 235.0, "mean_dn");
  requireRange(grain_dn, 0.0, 120.0, "grain_dn");
  requireRange(pits_per_m2, 0.0, 1e6, "pits_per_m2");
  requireRange(stains_per_m2, 0.0, 100.0, "stains_per_m2");
  requireRange(smooth_fraction, 0.0, 1.0, "smooth_fraction");
  requireRange(max_megatexels, 1.0, 2000.0, "max_megatexels");
  requireRange(unevenness, 0.0, 0.9, "unevenness");
  requireRange(seam_spacing_m, 0.0, 100.0, "seam_spacing_m");
  requireRange(seam_width_m, 0.0, 0.2, "seam_width_m");
  requireRange(tile_m, 0.02, 2.0, "tile_m");
  requireRange(grout_m, 0.0, 0.05, "grout_m");
  if (grout_m >= tile_m) throw std::invalid_argument("floor texture: grout_m must be smaller than tile_m");
}

void FloorTextureOptions::makeClean() {
  pattern = FloorPattern::kConcrete;
  unevenness = 0.0;
  seam_spacing_m = 0.0;
}

FloorTexture::FloorTexture(const FloorTextureOptions& options, const Eigen::Vector2d& bounds_min_m,
                           const Eigen::Vector2d& bounds_max_m, std::uint64_t seed)
    : options_(options) {
  options_.check();
  const double texel = options_.texel_m;
  origin_m_ = bounds_min_m - Eigen::Vector2d::Constant(options_.margin_m);
  const Eigen::Vector2d extent = bounds_max_m - bounds_min_m + Eigen::Vector2d::Constant(2 * options_.margin_m);
  const cv::Size size(static_cast<int>(std::ceil(extent.x() / texel)) + 1,
                      static_cast<int>(std::ceil(extent.y() / texel)) + 1);
  if (static_cast<double>(size.area()) > options_.max_megatexels * 1e6) {
    throw std::invalid_argument("floor texture: " + std::to_string(size.width) + " x " +
                                std::to_string(size.height) + " texels exceed max_megatexels " +
                                std::to_string(options_.max_megatexels) + "; use a larger texel_m");
  }
  auto texels = [texel](double metres) { return std::max(1.0, metres / texel); };
  if (options_.pattern == FloorPattern::kTiles) {
    image_ = tiles(size, seed);
    applyUnevenness(size, seed);
    return;
  }

  // Colour variation of the pour itself: broad and medium undulations.
  cv::Mat field = latticeNoise(size, texels(0.35), 7.0, deriveSeed(seed, 20));
  cv::add(field, latticeNoise(size, texels(0.04), 5.0, deriveSeed(seed, 21)), field);

  // Fine grain, damped in smooth patches (trowelled or worn concrete), where the visual
  // odometry finds little to track.
  cv::Mat grain = latticeNoise(size, texels(0.003), 0.45 * options_.grain_dn, deriveSeed(seed, 22));
  cv::add(grain, grainNoise(size, options_.grain_dn, deriveSeed(seed, 23)), grain);
  if (options_.smooth_fraction > 0.0) {
    // Smooth where a broad noise field exceeds the quantile that leaves smooth_fraction
    // above it (the field is roughly uniform after the cubic lattice, so a linear quantile).
    cv::Mat patches = latticeNoise(size, texels(0.5), 1000.0, deriveSeed(seed, 24));
    const double threshold = 1000.0 * (1.0 - 2.0 * options_.smooth_fraction) * 0.6;
    for (int r = 0; r < size.height; ++r) {
      auto* g = grain.ptr<std::int16_t>(r);
      const auto* p = patches.ptr<std::int16_t>(r);
      for (int c = 0; c < size.width; ++c) {
        // Soft edge over 100 units of the field: grain fades to 15 %.
        const double t = std::clamp((p[c] - threshold) / 100.0, 0.0, 1.0);
        g[c] = static_cast<std::int16_t>(g[c] * (1.0 - 0.85 * t));
      }
    }
  }
  cv::add(field, grain, field);

  SimRandom random(deriveSeed(seed, 25));
  const double area_m2 = extent.x() * extent.y();
  // Stains: dark soft blobs tens of centimetres across, drawn on a coarse layer and blurred.
  const double coarse_m = 0.01;
  const cv::Size coarse_size(static_cast<int>(extent.x() / coarse_m) + 2,
                             static_cast<int>(extent.y() / coarse_m) + 2);
  cv::Mat stains = cv::Mat::zeros(coarse_size, CV_16SC1);
  const int stain_count = static_cast<int>(std::lround(options_.stains_per_m2 * area_m2));
  for (int i = 0; i < stain_count; ++i) {
    const cv::Point centre(static_cast<int>(random.below(coarse_size.width)),
                           static_cast<int>(random.below(coarse_size.height)));
    const cv::Size axes(static_cast<int>(random.uniform(5, 25)), static_cast<int>(random.uniform(4, 18)));
    cv::ellipse(stains, centre, axes, random.uniform(0, 180), 0, 360,
                cv::Scalar(-random.uniform(10, 28)), cv::FILLED);
  }
  cv::GaussianBlur(stains, stains, cv::Size(0, 0), 4.0);
  cv::Mat stains_full;
  cv::resize(stains, stains_full, cv::Size(static_cast<int>(coarse_size.width * coarse_m / texel),
                                           static_cast<int>(coarse_size.height * coarse_m / texel)),
             0, 0, cv::INTER_LINEAR);
  cv::add(field, stains_full(cv::Rect(0, 0, size.width, size.height)), field);

  // Pits: small dark dots of exposed aggregate.
  const int pits = static_cast<int>(std::lround(options_.pits_per_m2 * area_m2));
  for (int i = 0; i < pits; ++i) {
    const cv::Point centre(static_cast<int>(random.below(size.width)),
                           static_cast<int>(random.below(size.height)));
    const int radius = std::max(1, static_cast<int>(random.uniform(0.0006, 0.0025) / texel));
    cv::circle(field, centre, radius, cv::Scalar(-random.uniform(15, 45)), cv::FILLED, cv::LINE_8);
  }
  if (options_.seam_spacing_m > 0.0 && options_.seam_width_m > 0.0) {
    // Slab joints: straight dark lines both ways, at a random offset.
    SimRandom seams(deriveSeed(seed, 26));
    const double spacing = options_.seam_spacing_m / texel;
    const int thickness = std::max(1, static_cast<int>(std::lround(options_.seam_width_m / texel)));
    const double dark = -0.35 * options_.mean_dn;
    for (double c = seams.uniform(0.0, spacing); c < size.width; c += spacing) {
      cv::line(field, cv::Point(static_cast<int>(c), 0), cv::Point(static_cast<int>(c), size.height - 1),
               cv::Scalar(dark), thickness);
    }
    for (double r = seams.uniform(0.0, spacing); r < size.height; r += spacing) {
      cv::line(field, cv::Point(0, static_cast<int>(r)), cv::Point(size.width - 1, static_cast<int>(r)),
               cv::Scalar(dark), thickness);
    }
  }
  field.convertTo(image_, CV_8U, 1.0, options_.mean_dn);
  applyUnevenness(size, seed);
}

cv::Mat FloorTexture::tiles(const cv::Size& size, std::uint64_t seed) const {
  const double texel = options_.texel_m;
  const double tile = options_.tile_m / texel;
  const double grout = options_.grout_m / texel;
  // Glaze: a faint speckle, about a quarter of concrete's grain.
  cv::Mat field = grainNoise(size, 0.25 * options_.grain_dn, deriveSeed(seed, 27));
  cv::add(field, latticeNoise(size, std::max(1.0, 0.004 / texel), 0.15 * options_.grain_dn, deriveSeed(seed, 28)),
          field);
  for (int r = 0; r < size.height; ++r) {
    auto* f = field.ptr<std::int16_t>(r);
    const double ty = r / tile;
    const int tile_row = static_cast<int>(ty);
    const bool grout_row = (ty - tile_row) * tile < grout;
    for (int c = 0; c < size.width; ++c) {
      const double tx = c / tile;
      const int tile_col = static_cast<int>(tx);
      const bool in_grout = grout_row || (tx - tile_col) * tile < grout;
      // Each tile its own shade (a batch's spread), the grout darker and rougher.
      const double shade = in_grout ? -0.4 * options_.mean_dn
                                    : 14.0 * (latticeUniform(deriveSeed(seed, 29), tile_col, tile_row) - 0.5);
      f[c] = static_cast<std::int16_t>(f[c] * (in_grout ? 2 : 1) + shade);
    }
  }
  cv::Mat out;
  field.convertTo(out, CV_8U, 1.0, options_.mean_dn);
  return out;
}

void FloorTexture::applyUnevenness(const cv::Size& size, std::uint64_t seed) {
  if (options_.unevenness <= 0.0) return;
  // A broad gain field, about a metre across, of +/- unevenness.
  const double cell = std::max(1.0, 1.0 / options_.texel_m);
  const cv::Mat gain_field = latticeNoise(size, cell, 1000.0, deriveSeed(seed, 35));
  const float k = static_cast<float>(options_.unevenness / 1000.0);
  for (int r = 0; r < size.height; ++r) {
    const auto* g = gain_field.ptr<std::int16_t>(r);
    auto* p = image_.ptr<std::uint8_t>(r);
    for (int c = 0; c < size.width; ++c) {
      p[c] = cv::saturate_cast<std::uint8_t>(p[c] * (1.0f + k * g[c]));
    }
  }
}

}  // namespace tankside::core
