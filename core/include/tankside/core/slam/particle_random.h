#pragma once
// Random numbers for particle filters that are reproducible whatever the thread count.
//
// Each particle draws from its own stream, seeded by mixing (seed, step, stream index) with
// splitmix64, so a particle's draws depend only on those three numbers and never on which
// thread ran it or in what order. Uniforms are built from the top 53 bits of the 64-bit
// output and normals with Box-Muller written here, so the numbers do not depend on a standard
// library's implementation-defined distribution algorithms either.

#include <cstdint>

#include <Eigen/Core>

namespace tankside::core {

// The splitmix64 finaliser: a bijective 64-bit mix with good avalanche.
std::uint64_t splitMix64(std::uint64_t x);

class ParticleRandom {
 public:
  ParticleRandom(std::uint64_t seed, std::uint64_t step, std::uint64_t stream);

  std::uint64_t next();
  double uniform();  // in (0, 1): never exactly 0 or 1
  double normal();   // standard normal

  // A draw from N(0, covariance) given a square root S (covariance = S S^T).
  Eigen::Vector3d normal3(const Eigen::Matrix3d& sqrt_covariance);
  Eigen::Vector2d normal2(const Eigen::Matrix2d& sqrt_covariance);
  // The factor that turns a normal draw into a Student-t draw with `dof` degrees of freedom
  // (dof >= 3) of the same covariance: sqrt((dof - 2) / chi-square(dof)).
  double studentScale(int dof);

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// A square root S of a symmetric positive semi-definite matrix, S S^T = covariance.
// Negative eigenvalues from rounding are treated as 0. Throws std::invalid_argument when the
// matrix is not finite.
Eigen::Matrix3d covarianceSqrt(const Eigen::Matrix3d& covariance);
Eigen::Matrix2d covarianceSqrt(const Eigen::Matrix2d& covariance);

}  // namespace tankside::core
