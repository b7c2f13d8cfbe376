%YAML:1.0

# Camera
Camera.fx: 718.856
Camera.fy: 718.856
Viewer.PointSize:2
ORBextractor.nFeatures: 1000
LEFT.K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
