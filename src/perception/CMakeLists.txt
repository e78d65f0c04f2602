gw_add_module(perception
  SOURCES workspace.cpp hand_crop.cpp hand_link_filter.cpp table_removal.cpp euclidean_segmenter.cpp
  TESTS workspace_test.cpp hand_crop_test.cpp hand_link_filter_test.cpp table_removal_test.cpp
        euclidean_segmenter_test.cpp
  DEPS gw_geometry gw_kinematics)
