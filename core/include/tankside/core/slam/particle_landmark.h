#pragma once
// One particle's estimate of one landmark: a 2D mean and 2x2 covariance in the world frame
// with its own small EKF (seed paper eqs. 43-46, 52-55). Given the particle's pose the
// landmarks are independent, so each is filtered on its own.

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"
#include "tankside/core/slam/landmark_lifecycle.h"
#include "tankside/core/slam/observation.h"

namespace tankside::core {

struct ParticleLandmark {
  Eigen::Vector2d mean_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  LandmarkRecord record;
};

// Innovation z - h(pose, m) (bearing wrapped) and its covariance S = H Sigma H^T + Q, with H
// the Jacobian with respect to the landmark (the pose is fixed within a particle).
struct LandmarkInnovation {
  Eigen::Vector2d nu = Eigen::Vector2d::Zero();
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d H = Eigen::Matrix2d::Identity();
};
LandmarkInnovation landmarkInnovation(const Pose2& world_from_body, const ParticleLandmark& landmark,
                                      const Observation& observation);

// log N(nu; 0, S): the log of the importance weight factor of eqs. 52-53. -inf when S is not
// positive definite.
double innovationLogLikelihood(const LandmarkInnovation& innovation);

// Eqs. 44-46 with the Joseph form of the covariance update, which keeps the 2x2 covariance
// symmetric and positive definite even when the gain is rounded.
void updateLandmark(ParticleLandmark& landmark, const LandmarkInnovation& innovation, const Observation& observation);

// Eqs. 54-55: the landmark placed by the inverse measurement model, covariance Fz Q Fz^T.
ParticleLandmark initialiseLandmark(const Pose2& world_from_body, const Observation& observation);

// Largest eigenvalue of a symmetric 2x2 matrix (closed form).
double largestEigenvalue(const Eigen::Matrix2d& symmetric);

}  // namespace tankside::core
