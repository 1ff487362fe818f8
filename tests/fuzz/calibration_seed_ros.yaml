image_width: 640
image_height: 480
camera_name: forward
camera_matrix:
  rows: 3
  cols: 3
  data: [562.0, 0.0, 321.7, 0.0, 560.0, 238.2, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.28, 0.09, 0.0008, -0.0005, 0.0]
