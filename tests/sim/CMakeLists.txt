# gw_sim: deterministic RGB-D scene simulator for the tests (not frame-path code: it may use
# std::vector / std::string, but reports errors through gw::Status like the core).
set(GW_SIM_SOURCES camera.cpp primitives.cpp objects.cpp kinect_noise.cpp scene.cpp
    hand_animator.cpp sequence.cpp)
set(GW_SIM_TESTS primitives_test.cpp objects_test.cpp kinect_noise_test.cpp scene_test.cpp
    hand_animator_test.cpp sequence_test.cpp)

add_library(gw_sim STATIC ${GW_SIM_SOURCES})
target_include_directories(gw_sim PUBLIC ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
target_compile_options(gw_sim PRIVATE ${GW_WARNINGS})
target_compile_definitions(gw_sim PRIVATE GW_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Same Eigen configuration as src/ (whose headers gw_sim includes): lets tests forbid Eigen heap.
target_compile_definitions(gw_sim PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_link_libraries(gw_sim PUBLIC gw_core gw_kinematics)

gw_add_test(sim_test SOURCES ${GW_SIM_TESTS} DEPS gw_sim)
