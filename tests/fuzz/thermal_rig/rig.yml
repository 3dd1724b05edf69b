%YAML:1.0
---
visible:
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
      data: [ 0.1, -0.2, 0., 0., 0. ]
   avg_reprojection_error: 0.2
thermal:
   image_width: 160
   image_height: 120
   camera_matrix: !!opencv-matrix
      rows: 3
      cols: 3
      dt: d
      data: [ 200., 0., 79.5, 0., 200., 59.5, 0., 0., 1. ]
   distortion_coefficients: !!opencv-matrix
      rows: 5
      cols: 1
      dt: d
      data: [ 0., 0., 0., 0., 0. ]
   avg_reprojection_error: 0.
rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 0.6, -0.8, 0., 0.8, 0.6 ]
translation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -40., 2.5, 1. ]
stereo_rms_px: 0.35
views: 12
