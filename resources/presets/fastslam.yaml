# Tankside parameter preset: FastSLAM 1.0 as the localisation filter instead of EKF SLAM
# (every other setting at its default).

slam:
  filter: fastslam
