kind: orbslam2
executable: /opt/ORB_SLAM2/Examples/Stereo/stereo_kitti
vocabulary: /opt/ORB_SLAM2/Vocabulary/ORBvoc.txt
settings_template: KITTI00-02.yaml
timeout: 10m
