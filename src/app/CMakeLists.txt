gw_add_module(app SOURCES pipeline.cpp pipeline_config.cpp session_score.cpp
              TESTS pipeline_test.cpp session_score_test.cpp
              DEPS gw_perception gw_grasp gw_tracking gw_hull gw_geometry gw_kinematics)
gw_test_cost(app_test 40)
