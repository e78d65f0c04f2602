# kinematics: URDF hand models, forward kinematics, camera rig transforms.
gw_add_module(kinematics
  SOURCES hand_model.cpp urdf_parser.cpp forward_kinematics.cpp rig.cpp
  TESTS urdf_parser_test.cpp forward_kinematics_test.cpp rig_test.cpp
  DEPS gw_core tinyxml2::tinyxml2)
