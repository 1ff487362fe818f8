#include "tankside/core/slam/particle_random.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "tankside/core/model/angle.h"

namespace tankside::core {

namespace {

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

template <int N>
Eigen::Matrix<double, N, N> symmetricSqrt(const Eigen::Matrix<double, N, N>& covariance) {
  if (!covariance.allFinite()) throw std::invalid_argument("covariance to sample from is not finite");
  const Eigen::Matrix<double, N, N> symmetric = 0.5 * (covariance + covariance.transpose());
  // Eigen-decomposition rather than Cholesky: odometry covariances are often singular (no
  // rotation noise when standing still), and a singular matrix still has a square root.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(symmetric);
  const Eigen::Matrix<double, N, 1> roots = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * roots.asDiagonal();
}

}  // namespace

std::uint64_t splitMix64(std::uint64_t x) {
  x += kGolden;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

ParticleRandom::ParticleRandom(std::uint64_t seed, std::uint64_t step, std::uint64_t stream)
    : state_(splitMix64(splitMix64(splitMix64(seed) ^ step) ^ stream)) {}

std::uint64_t ParticleRandom::next() {
  state_ += kGolden;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double ParticleRandom::uniform() {
  // (k + 0.5) / 2^53 for a 53-bit k: strictly inside (0, 1), so log() below stays finite.
  return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
}

double ParticleRandom::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(uniform()));
  const double angle = 2.0 * kPi * uniform();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Eigen::Vector3d ParticleRandom::normal3(const Eigen::Matrix3d& sqrt_covariance) {
  const double a = normal();
  const double b = normal();
  const double c = normal();
  return sqrt_covariance * Eigen::Vector3d(a, b, c);
}

Eigen::Vector2d ParticleRandom::normal2(const Eigen::Matrix2d& sqrt_covariance) {
  const double a = normal();
  const double b = normal();
  return sqrt_covariance * Eigen::Vector2d(a, b);
}

double ParticleRandom::studentScale(int dof) {
  if (dof < 3) throw std::invalid_argument("Student-t degrees of freedom must be >= 3 for a finite covariance");
  double chi_square = 0.0;
  for (int k = 0; k < dof; ++k) {
    const double z = normal();
    chi_square += z * z;
  }
  return std::sqrt((static_cast<double>(dof) - 2.0) / chi_square);
}

Eigen::Matrix3d covarianceSqrt(const Eigen::Matrix3d& covariance) { return symmetricSqrt<3>(covariance); }
Eigen::Matrix2d covarianceSqrt(const Eigen::Matrix2d& covariance) { return symmetricSqrt<2>(covariance); }

}  // namespace tankside::core
