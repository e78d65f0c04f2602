gw_add_module(geometry SOURCES depth_cloud.cpp voxel_grid.cpp radius_search.cpp curvature.cpp plane_ransac.cpp
  sym_eigen3.cpp
  TESTS depth_cloud_test.cpp voxel_grid_test.cpp radius_search_test.cpp curvature_test.cpp plane_ransac_test.cpp
  radix_sort_test.cpp
  sym_eigen3_test.cpp solve_augmented_test.cpp
  DEPS gw_core)
# Quickhull and the convex intersection (the paper's H, O and I volumes are built on them).
gw_add_module(hull SOURCES quickhull.cpp convex_intersection.cpp
              TESTS quickhull_test.cpp convex_intersection_test.cpp DEPS gw_core)
