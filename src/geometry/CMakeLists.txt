gw_add_module(geometry SOURCES depth_cloud.cpp voxel_grid.cpp radius_search.cpp curvature.cpp plane_ransac.cpp
  sym_eigen3.cpp
  TESTS depth_cloud_test.cpp voxel_grid_test.cpp radius_search_test.cpp curvature_test.cpp plane_ransac_test.cpp
  sym_eigen3_test.cpp solve_augmented_test.cpp
  DEPS gw_core)
# Hull library (other helper): keep this line; it is included if the file exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hull.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/hull.cmake)
endif()
