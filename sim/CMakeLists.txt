# gw_sim: the deterministic RGB-D scene simulator (objects, hand, Kinect noise) behind
# graspwatch sim / demo / bench and the tests. Not frame-path code: it may use std::vector /
# std::string, but reports errors through gw::Status like the core.
set(GW_SIM_SOURCES camera.cpp primitives.cpp objects.cpp kinect_noise.cpp scene.cpp
    hand_animator.cpp sequence.cpp marker_render.cpp)
set(GW_SIM_TESTS primitives_test.cpp objects_test.cpp kinect_noise_test.cpp scene_test.cpp
    hand_animator_test.cpp sequence_test.cpp mt19937_test.cpp)

gw_add_library(gw_sim SOURCES ${GW_SIM_SOURCES} INCLUDES ${PROJECT_SOURCE_DIR}
               PUBLIC_DEPS gw_core gw_kinematics gw_calibration)
target_compile_definitions(gw_sim PRIVATE GW_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Same Eigen configuration as src/ (whose headers gw_sim includes): lets tests forbid Eigen heap.
target_compile_definitions(gw_sim PUBLIC EIGEN_RUNTIME_NO_MALLOC)

gw_add_test(sim_test SOURCES ${GW_SIM_TESTS} DEPS gw_sim)
# Under ASan + UBSan (the asan preset) UBSan's pointer checks (null, alignment, object-size) on
# every Eigen access of the ray caster keep its small functions from being inlined: a 40-frame
# `graspwatch sim` took 18.3 s there, 11.9 s without them. The simulator is the tests'
# instrument, not product code: it keeps ASan and UBSan's arithmetic checks (overflow, shifts,
# bounds, float casts); ASan still reports a bad pointer it dereferences.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  target_compile_options(gw_sim PRIVATE -fno-sanitize=null,alignment,object-size,nonnull-attribute,returns-nonnull-attribute)
endif()
