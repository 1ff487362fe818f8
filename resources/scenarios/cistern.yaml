# An old cistern: an irregular polygon where some walls meet at shallow angles (near 160
# degrees), so those corners are hard to tell from a straight wall.
name: cistern
description: irregular 9-sided cistern with some shallow-angle corners
walls:
  - [0.0, 0.0]
  - [3.2, -0.3]
  - [5.5, 0.4]
  - [6.3, 2.2]
  - [6.0, 4.1]
  - [4.4, 4.6]
  - [2.6, 4.9]
  - [0.9, 4.2]
  - [-0.4, 2.4]
  - [0.0, 0.0]
start: {x_m: 1.2, y_m: 1.0, theta_rad: 0.0}
route:
  cruise_speed_mps: 0.1
  waypoints:
    - [4.6, 1.0]
    - [5.0, 3.3]
    - [2.6, 3.9]
    - [0.8, 2.6]
    - [1.2, 1.2]
duration_s: 150
