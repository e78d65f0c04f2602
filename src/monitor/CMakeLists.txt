set(GW_MONITOR_SOURCES signature.cpp delta_modulator.cpp deformation_detector.cpp deformation_fsm.cpp grasp_evaluation.cpp
    shape_term.cpp surface_memory.cpp plate_bend.cpp)
set(GW_MONITOR_TESTS signature_test.cpp delta_modulator_test.cpp deformation_detector_test.cpp deformation_fsm_test.cpp grasp_evaluation_test.cpp
    shape_term_test.cpp surface_memory_test.cpp plate_bend_test.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hulls.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/hulls.cmake)   # appends to the two lists (lead's)
endif()
gw_add_module(monitor SOURCES ${GW_MONITOR_SOURCES} TESTS ${GW_MONITOR_TESTS} DEPS gw_core gw_geometry ${GW_MONITOR_DEPS})
