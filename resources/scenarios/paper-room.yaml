# The seed paper's indoor test environment (Cain & Leonessa 2016, section 5.4): a 3.5 m x 3 m
# rectangular room. The vehicle drives one slow loop along the walls and returns to its
# start, where it turns to face the way it first went and sees again the corner it saw first
# (loop closure), as in Figures 23-26. The last leg is what closes the loop: ending the lap
# facing the start wall instead, the vehicle never sees any corner a second time.
name: paper-room
description: 3.5 m x 3 m rectangular room, one loop returning near the start
walls:            # a closed ring: the last vertex repeats the first
  - [0.0, 0.0]
  - [3.5, 0.0]
  - [3.5, 3.0]
  - [0.0, 3.0]
  - [0.0, 0.0]
start: {x_m: 0.6, y_m: 0.6, theta_rad: 0.0}
route:
  cruise_speed_mps: 0.06
  waypoints:
    - [2.9, 0.6]
    - [2.9, 2.4]
    - [0.6, 2.4]
    - [0.6, 0.6]
    - [0.95, 0.6]
duration_s: 165
