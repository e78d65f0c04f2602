gw_add_module(perception
  SOURCES workspace.cpp hand_crop.cpp hand_link_filter.cpp table_removal.cpp euclidean_segmenter.cpp
          supervoxel_segmenter.cpp link_touch.cpp
  TESTS workspace_test.cpp hand_crop_test.cpp hand_link_filter_test.cpp table_removal_test.cpp
        euclidean_segmenter_test.cpp supervoxel_segmenter_test.cpp
  DEPS gw_geometry gw_kinematics)
# The crop's 3x3 neighbourhood minima/maxima are integer loops that only -O3 vectorises (GCC 12's
# -O2 cost model does not); -O3 does not reassociate floating point, so results are unchanged.
set_source_files_properties(hand_crop.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
