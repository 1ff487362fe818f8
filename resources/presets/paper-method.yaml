# Tankside parameter preset: the seed paper's methods as written, for comparison with the
# refined defaults. The rangefinder takes the brightest green maxima per column (section
# 3.4), the visual odometry the centre template and the integer correlation peak, the
# compass gives the heading of the control, and landmarks are associated by nearest distance.

laser:
  method: paper
vo:
  method: paper
slam:
  compass_use: control
ekf:
  association: nearest
fastslam:
  association: nearest
