# Tankside parameter preset: the simulator's cameras at 320 x 240 pixels (the forward
# camera's intrinsics halved with it) and a coarser floor texture, for machines too slow to
# simulate and process the full-size pictures in real time. The rangefinder reads the
# forward calibration the simulator publishes; the downward camera keeps its focal length,
# so it sees half as much floor at the same 1 mm per pixel and the visual odometry's scale
# (vo.scale_m_per_px) stays right.

sim:
  floor:
    texel_m: 0.004
  forward:
    width_px: 320
    height_px: 240
    cx_px: 160
    cy_px: 120
    fx_px: 281
    fy_px: 280
  downward:
    width_px: 320
    height_px: 240
