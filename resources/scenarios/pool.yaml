# An 8 m x 4 m pool: long walls far away, where the laser lines grow faint and the range
# error grows with the square of the distance (seed paper, eq. 9). A tiled floor, as pools have.
name: pool
description: 8 m x 4 m rectangular pool, one long loop
walls:
  - [0.0, 0.0]
  - [8.0, 0.0]
  - [8.0, 4.0]
  - [0.0, 4.0]
  - [0.0, 0.0]
start: {x_m: 1.0, y_m: 1.0, theta_rad: 0.0}
route:
  cruise_speed_mps: 0.15
  waypoints:
    - [7.0, 1.0]
    - [7.0, 3.0]
    - [1.0, 3.0]
    - [1.0, 1.3]
duration_s: 140
floor: tiles      # glazed tiles in a grid: little texture, a periodic pattern
