# Tankside parameter preset: the simulator's cameras at 320 x 240 pixels (intrinsics halved
# with them) and a coarser floor texture, for machines too slow to simulate and process the
# full-size pictures in real time. The rangefinder reads the forward calibration the
# simulator publishes; the visual odometry's scale is set here: 0.4 m above the floor at a
# focal length of 200 px, 2 mm of floor per pixel.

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
    focal_px: 200
vo:
  scale_m_per_px: 0.002
