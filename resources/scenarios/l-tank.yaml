# An L-shaped tank with two square pillars: concave room corners, one convex re-entrant
# corner where the arms meet, and eight convex pillar corners that hide parts of the walls.
name: l-tank
description: L-shaped 6 m tank with two 0.4 m square pillars
walls:
  - [0.0, 0.0]
  - [6.0, 0.0]
  - [6.0, 2.5]
  - [2.5, 2.5]
  - [2.5, 6.0]
  - [0.0, 6.0]
  - [0.0, 0.0]
pillars:
  - [[3.8, 1.05], [4.2, 1.05], [4.2, 1.45], [3.8, 1.45], [3.8, 1.05]]
  - [[1.05, 3.8], [1.45, 3.8], [1.45, 4.2], [1.05, 4.2], [1.05, 3.8]]
start: {x_m: 0.8, y_m: 0.6, theta_rad: 0.0}
route:
  cruise_speed_mps: 0.1
  waypoints:
    - [5.2, 0.6]
    - [5.2, 1.9]
    - [1.9, 1.9]
    - [1.9, 5.2]
    - [0.6, 5.2]
    - [0.6, 1.0]
duration_s: 230
