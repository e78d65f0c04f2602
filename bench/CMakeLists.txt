# bench/: graspwatch measured against a peer implementation on the same frames, and the
# measures those comparisons use. Tools for engineers, not part of the deployment.
#
# adjusted_rand_index: agreement of two segmentations (tested here against the pair-counting form).
gw_add_library(gw_bench_metrics SOURCES adjusted_rand_index.cpp INCLUDES ${PROJECT_SOURCE_DIR} PUBLIC_DEPS gw_core)
gw_add_test(adjusted_rand_index_test SOURCES adjusted_rand_index_test.cpp DEPS gw_bench_metrics)

# graspwatch_pcl_peer: the supervoxels and the KLD tracker against PCL 1.13's on the same frames
# (pcl_peer.cpp). Built only where Debian's libpcl-dev is installed (apt install libpcl-dev);
# CI does not install it. Off in cross builds (PCL is looked for on the host only).
# Nor under the sanitizers (the asan and fuzz presets): a comparison of speed only.
if(NOT CMAKE_CROSSCOMPILING AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  find_package(PCL 1.13 QUIET COMPONENTS common octree search kdtree segmentation tracking filters)
endif()
if(PCL_FOUND)
  add_executable(graspwatch_pcl_peer pcl_peer.cpp)
  target_include_directories(graspwatch_pcl_peer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_include_directories(graspwatch_pcl_peer PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(graspwatch_pcl_peer PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(graspwatch_pcl_peer PRIVATE gw_host gw_bench_metrics ${PCL_LIBRARIES})
  message(STATUS "graspwatch: PCL ${PCL_VERSION} found: bench/pcl_peer is built (graspwatch_pcl_peer)")
else()
  message(STATUS "graspwatch: PCL not found: bench/pcl_peer is not built (apt install libpcl-dev)")
endif()
