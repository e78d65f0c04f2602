gw_add_module(hull SOURCES quickhull.cpp convex_intersection.cpp
              TESTS quickhull_test.cpp convex_intersection_test.cpp DEPS gw_core)
