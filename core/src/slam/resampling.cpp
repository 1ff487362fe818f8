#include "tankside/core/slam/resampling.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tankside::core {

double normaliseLogWeights(std::vector<double>& log_weights) {
  if (log_weights.empty()) return -std::numeric_limits<double>::infinity();
  double largest = -std::numeric_limits<double>::infinity();
  for (double& w : log_weights) {
    if (std::isnan(w)) w = -std::numeric_limits<double>::infinity();
    if (w > largest) largest = w;
  }
  const double uniform = -std::log(static_cast<double>(log_weights.size()));
  if (largest == -std::numeric_limits<double>::infinity() || largest == std::numeric_limits<double>::infinity()) {
    // All -inf: no information. Any +inf: the likelihood is broken; neither can rank particles.
    for (double& w : log_weights) w = uniform;
    return largest;
  }
  double sum = 0.0;
  for (const double w : log_weights) sum += std::exp(w - largest);
  const double log_sum = largest + std::log(sum);
  for (double& w : log_weights) w -= log_sum;
  return log_sum;
}

double effectiveSampleSize(const std::vector<double>& log_weights) {
  double sum_squares = 0.0;
  for (const double w : log_weights) sum_squares += std::exp(2.0 * w);
  return sum_squares > 0.0 ? 1.0 / sum_squares : 0.0;
}

std::vector<int> lowVarianceResample(const std::vector<double>& log_weights, double u) {
  if (!(u >= 0.0 && u < 1.0)) {
    throw std::invalid_argument("resampling offset u = " + std::to_string(u) + " must be in [0, 1)");
  }
  const std::size_t n = log_weights.size();
  std::vector<int> ancestors;
  ancestors.reserve(n);
  if (n == 0) return ancestors;
  const double step = 1.0 / static_cast<double>(n);
  double pointer = u * step;
  double cumulative = std::exp(log_weights[0]);
  std::size_t i = 0;
  for (std::size_t m = 0; m < n; ++m) {
    // Particle i owns [c_{i-1}, c_i), so a zero weight owns nothing. Rounding can leave the
    // cumulative sum just below the last pointer: clamp to the end.
    while (pointer >= cumulative && i + 1 < n) cumulative += std::exp(log_weights[++i]);
    ancestors.push_back(static_cast<int>(i));
    pointer += step;
  }
  return ancestors;
}

}  // namespace tankside::core
