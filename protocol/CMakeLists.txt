# The wire contract: schemas (FlatBuffers .fbs, later .proto/.dbc) and pure codecs.
include(${CMAKE_CURRENT_SOURCE_DIR}/gwrec.cmake OPTIONAL)

# The CAN wire contract (issue #4): graspwatch.dbc and its pure, allocation-free codecs.
# Uses monitor's vocabulary (EventKind, FsmState, GraspEvent: header-only types, no link).
set(GW_PROTOCOL_SOURCES can_id_plan.cpp crc8.cpp e2e.cpp allegro_frames.cpp joint_frames.cpp
    arm_pose_frames.cpp event_frame.cpp status_frame.cpp measurement_frame.cpp frame_receiver.cpp tx_queue.cpp)
set(GW_PROTOCOL_TESTS crc8_test.cpp e2e_test.cpp can_id_plan_test.cpp allegro_frames_test.cpp
    joint_frames_test.cpp arm_pose_frames_test.cpp event_frame_test.cpp status_frame_test.cpp
    measurement_frame_test.cpp frame_receiver_test.cpp tx_queue_test.cpp)
gw_add_module(protocol SOURCES ${GW_PROTOCOL_SOURCES} TESTS ${GW_PROTOCOL_TESTS} DEPS gw_core)
target_include_directories(gw_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(gw_protocol PUBLIC EIGEN_RUNTIME_NO_MALLOC)

# Independent cross-check against the DBC: protocol_golden prints frames the codecs encoded (as
# candump lines) with the values given and decoded; canmatrix (Debian python3-canmatrix, run by
# the system /usr/bin/python3) decodes them with graspwatch.dbc and must agree.
if(GW_BUILD_TESTS)
  add_executable(protocol_golden protocol_golden_test.cpp)
  target_compile_options(protocol_golden PRIVATE ${GW_WARNINGS} -Wno-conversion)
  target_link_libraries(protocol_golden PRIVATE gw_protocol)
  add_test(NAME protocol_dbc_crosscheck
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dbc_crosscheck_test.py
                   $<TARGET_FILE:protocol_golden> ${CMAKE_CURRENT_SOURCE_DIR}/graspwatch.dbc)
  set_tests_properties(protocol_dbc_crosscheck PROPERTIES TIMEOUT 120)
endif()

# The service channel (issue #4): ISO-TP state machine and nanopb messages, own targets.
include(${CMAKE_CURRENT_SOURCE_DIR}/service.cmake OPTIONAL)
# Golden CAN vectors shared with firmware_link/ (both sides decode the same file).
include(${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake OPTIONAL)
