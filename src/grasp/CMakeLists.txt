# The grasp stages of the paper (its monitoring, Sec. 4): signature, Δ-modulation, detector channels, FSM, the volumes O,
# H, I (Eq. 12-14: thin wrappers over geometry's Quickhull) and the fingertip-to-O gaps (the
# contact test that gates deformation pulses).
# The detector's simulated noisy sequences are a ctest entry of their own (label long: the armhf
# preset, the 32-bit check, skips it; every other preset runs it).
set(gw_grasp_long "*simulated noisy sequences*")
gw_add_module(grasp
  SOURCES signature.cpp delta_modulator.cpp deformation_detector.cpp deformation_fsm.cpp grasp_evaluation.cpp
          shape_features.cpp surface_memory.cpp plate_bend.cpp object_hull.cpp fingertip_contact.cpp fingertip_indentation.cpp
          deformation_decision.cpp calibration_windows.cpp shape_channel.cpp surface_displacement.cpp grasp_cycle.cpp
          finger_stall.cpp
  TESTS signature_test.cpp delta_modulator_test.cpp deformation_detector_test.cpp deformation_fsm_test.cpp
        grasp_evaluation_test.cpp shape_features_test.cpp surface_memory_test.cpp plate_bend_test.cpp
        object_hull_test.cpp fingertip_contact_test.cpp fingertip_indentation_test.cpp deformation_decision_test.cpp
        shape_channel_test.cpp surface_displacement_test.cpp grasp_cycle_test.cpp finger_stall_test.cpp
  DEPS gw_core gw_geometry gw_hull gw_kinematics
  TEST_ARGS "--test-case-exclude=${gw_grasp_long}")
gw_add_test_part(grasp_test grasp_sequences_test "${gw_grasp_long}" COST 15 LABELS long)
gw_test_cost(grasp_test 20)
