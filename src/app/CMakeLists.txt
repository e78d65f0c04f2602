# The 1000-frame allocation run is a ctest entry of its own (label long: the armhf preset, the
# 32-bit check, skips it; every other preset runs it).
set(gw_app_long "*1000 steady-state frames*")
gw_add_module(app SOURCES pipeline.cpp pipeline_config.cpp session_score.cpp
              TESTS pipeline_test.cpp session_score_test.cpp
              DEPS gw_perception gw_grasp gw_tracking gw_hull gw_geometry gw_kinematics
              TEST_ARGS "--test-case-exclude=${gw_app_long}")
gw_add_test_part(app_test app_steady_state_test "${gw_app_long}" COST 35 LABELS long)
gw_test_cost(app_test 10)
