#pragma once
// Image pairs with a known floor motion, for the visual odometry's tests, accuracy
// measurement and benchmark: frames of the simulator's floor (truth from the renderer) and
// frames cut from a photograph with a known warp and imaging changes between them.
//
// Truth follows formats.md: a floor point at the previous frame's centre is seen at
// centre + (du, dv) in the current frame; full-resolution pixels, +u right, +v down.

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tankside::test {

struct ShiftPair {
  cv::Mat previous;
  cv::Mat current;
  double du_px = 0.0;
  double dv_px = 0.0;
  double dtheta_rad = 0.0;  // image rotation of the floor, +u towards +v
};

struct PairRanges {
  double max_shift_fraction = 0.15;  // |du| <= fraction * width, |dv| <= fraction * height
  double max_rotation_deg = 1.0;
};

// 640x480 BGR frames of a simulated concrete floor (DownwardCameraRenderer defaults: noise,
// vignetting), the vehicle moved by a random translation and turn within `ranges`.
std::vector<ShiftPair> simulatorFloorPairs(int count, std::uint64_t seed,
                                           const PairRanges& ranges = {});

// Frames of `size` cut from an 8-bit grey photograph, warped by a random motion within
// `ranges`; the current frame's gain and offset change, both frames get sensor noise and a
// lamp hotspot fixed in the image, and some current frames a slight blur.
std::vector<ShiftPair> photographPairs(const cv::Mat& photo_grey, int count, std::uint64_t seed,
                                       cv::Size size, const PairRanges& ranges = {});

// A brick wall: staggered rows of bricks of `brick_px` with mortar joints, a little grain.
cv::Mat brickTexture(cv::Size size, cv::Size brick_px, std::uint64_t seed);

// Gaussian grain blurred by `blur_sigma_px`, spread over grey levels 40..210 (8 bits).
cv::Mat grainTexture(cv::Size size, double blur_sigma_px, std::uint64_t seed);

// `frame` turned by `rotation_rad` (+u towards +v) about `centre` and moved by `shift`: the
// content at centre is seen at centre + shift. Same size, cubic, borders reflected.
cv::Mat turnedAbout(const cv::Mat& frame, const cv::Point2d& centre, const cv::Point2d& shift,
                    double rotation_rad);

}  // namespace tankside::test
