# kinematics: URDF hand models (with collision shapes), forward kinematics, distance to the
# posed hand solids, camera rig transforms.
gw_add_module(kinematics
  SOURCES hand_model.cpp urdf_parser.cpp forward_kinematics.cpp shape_distance.cpp rig.cpp
  TESTS urdf_parser_test.cpp forward_kinematics_test.cpp shape_distance_test.cpp rig_test.cpp
  DEPS gw_core tinyxml2::tinyxml2)
