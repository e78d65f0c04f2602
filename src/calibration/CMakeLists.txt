# calibration: the marker board (paper Eq. 3, C_T_MA · MA_T_FA) and camera_T_board from detected
# tag corners (PnP: homography, the two-fold planar ambiguity, Levenberg–Marquardt on SE(3),
# covariance, depth-plane prior). Pure: the YAML and the detector are in drivers/markerboard/.
gw_add_module(calibration SOURCES marker_board.cpp board_pose.cpp
  TESTS marker_board_test.cpp board_pose_test.cpp
  DEPS gw_core gw_geometry TEST_DEPS gw_tracking)
