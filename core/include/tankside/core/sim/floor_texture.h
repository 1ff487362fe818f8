#pragma once
// The tank floor as one large grey texture that looks like poured concrete, the seed paper's
// case: a nearly uniform colour with fine grain, small pits, a few stains and smooth,
// low-texture patches where the grain almost vanishes, uneven brightness and the joints
// between slabs. Or a pool's floor of glazed tiles: faint texture within each tile, a slightly
// different shade per tile, dark grout lines in a periodic grid. Deterministic per seed.
//
// Texel (col, row) covers world x = origin.x + col * texel_m, y = origin.y + row * texel_m
// (texel centres), so rows grow with world +y.
//
// Generated once per trial: sampling a stored texture with cv::warpAffine costs well under a
// millisecond per frame, whereas evaluating several octaves of procedural noise per frame
// pixel costs several.

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace tankside::core {

enum class FloorPattern { kScenario, kConcrete, kTiles };

struct FloorTextureOptions {
  // kScenario: what the scenario file says (concrete unless `floor: tiles`).
  FloorPattern pattern = FloorPattern::kScenario;
  double texel_m = 0.001;            // 1 mm: about one downward-camera pixel at the default height
  double margin_m = 0.6;             // beyond the walls, so the camera never looks past the edge
  double mean_dn = 128.0;
  double grain_dn = 26.0;            // amplitude of the per-texel grain
  double pits_per_m2 = 3000.0;       // small dark aggregate pits
  double stains_per_m2 = 0.8;
  double smooth_fraction = 0.15;     // share of the floor that is smooth, low-texture concrete
  double max_megatexels = 80.0;      // refuse floors that would need more memory than this
  // Uneven brightness: the floor's albedo varies by this share over about a metre (dirt,
  // algae film, the daylight through the surface), beyond the pour's own colour variation.
  double unevenness = 0.2;
  double seam_spacing_m = 1.2;       // joints between concrete slabs; 0 for none
  double seam_width_m = 0.008;
  double tile_m = 0.15;              // a tiled floor: square glazed tiles ...
  double grout_m = 0.004;            // ... with grout lines this wide

  void check() const;
  // Today's idealised floor: concrete, evenly lit, no seams.
  void makeClean();
  static FloorTextureOptions clean() {
    FloorTextureOptions options;
    options.makeClean();
    return options;
  }
};

class FloorTexture {
 public:
  // Covers the box [bounds_min, bounds_max] plus the margin. Throws std::invalid_argument for
  // bad options or a floor beyond max_megatexels.
  // kScenario is concrete here: the simulated trial resolves it from the scenario first.
  FloorTexture(const FloorTextureOptions& options, const Eigen::Vector2d& bounds_min_m,
               const Eigen::Vector2d& bounds_max_m, std::uint64_t seed);

  const cv::Mat& image() const { return image_; }  // CV_8UC1
  double texelM() const { return options_.texel_m; }
  Eigen::Vector2d originM() const { return origin_m_; }  // world position of texel (0, 0)

 private:
  cv::Mat tiles(const cv::Size& size, std::uint64_t seed) const;  // CV_8UC1
  void applyUnevenness(const cv::Size& size, std::uint64_t seed);

  FloorTextureOptions options_;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  cv::Mat image_;
};

}  // namespace tankside::core
