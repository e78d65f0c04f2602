image_width: 640
image_height: 480
camera_name: xtion
camera_matrix:
  rows: 3
  cols: 3
  data: [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.2624, -0.9531, -0.0054, 0.0026, 1.1633]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [525, 0, 319.5, 0, 0, 525, 239.5, 0, 0, 0, 1, 0]
depth_scale: 5000
