gw_add_library(gw_core CORE SOURCES status.cpp frame_ring.cpp PUBLIC_DEPS Eigen3::Eigen)
# The allocator's witness: linked into tests, the benchmark and the executable only.
gw_add_library(gw_alloc_counter OBJECT SOURCES alloc_counter.cpp)
gw_add_test(core_test SOURCES status_test.cpp fixed_vector_test.cpp arena_test.cpp
            alloc_counter_test.cpp frame_ring_test.cpp small_median_test.cpp DEPS gw_core)
