%YAML:1.0
---
thermal:
   image_width: 160
   image_height: 120
   camera_matrix: !!opencv-matrix
      rows: 3
      cols: 3
      dt: d
      data: [ 200.000000, 0.000000, 79.500000, 0.000000, 200.000000, 59.500000, 0.000000, 0.000000, 1.000000 ]
   distortion_coefficients: !!opencv-matrix
      rows: 5
      cols: 1
      dt: d
      data: [ 0.000000, 0.000000, 0.000000, 0.000000, 0.000000 ]
   avg_reprojection_error: 0.
surface_rvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0.000000, 0.000000, 0.000000 ]
surface_tvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -159.000000, -119.000000, 400.000000 ]
plane_mm: [ 0., 0., 320., 240. ]
markers: 0
reproj_px: 0.
visible_rvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.349066, 0.000000, 0.000000 ]
visible_tvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -162.093244, -44.833536, 391.042417 ]
