%YAML:1.0
---
image_width: 400
image_height: 300
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 316.097763, 0., 197.154553, 0., 316.128325, 153.46689, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
avg_reprojection_error: 0.
rvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0.3, -0.2, 0.1 ]
tvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 10., -5., 450. ]
