image_width: 16
image_height: 12
camera_matrix: {rows: 3, cols: 3, data: [20.5, 0.5, 7.5, 0, 20.25, 5.5, 0, 0, 1]}
distortion_model: "equidistant"
distortion_coefficients: {rows: 1, cols: 4, data: [0.1, 0.01, -0.001, 1e-4]}
extra: ignored
