# CAN transports (issue #4): the CanBus backends. An OS edge (Linux headers, stdio), but the
# Receive/Send path allocates nothing. gw_candump_line is the log line codec alone, shared with
# drivers/recording (can.log) and the fuzz target.
gw_add_library(gw_candump_line SOURCES candump_line.cpp bus_frame_check.cpp PUBLIC_DEPS gw_core)
target_include_directories(gw_candump_line PUBLIC ${PROJECT_SOURCE_DIR}/drivers ${PROJECT_SOURCE_DIR})

gw_add_library(gw_can_drivers SOURCES error_frame.cpp candump_log_bus.cpp loopback_bus.cpp socketcan_bus.cpp
               PUBLIC_DEPS gw_candump_line gw_core DEPS gw_bounded_file)

gw_add_test(can_drivers_test
  SOURCES candump_line_test.cpp error_frame_test.cpp candump_log_bus_test.cpp loopback_bus_test.cpp
          socketcan_bus_test.cpp monitor_fixture_test.cpp
  DEPS gw_can_drivers gw_protocol)

# Independent cross-check: python-can (Debian python3-can, seen only by the system
# /usr/bin/python3) reads a log CandumpLogBus wrote and must find the frames the C++ side lists.
if(GW_BUILD_TESTS)
  add_executable(candump_pycan_writer pycan_writer_test.cpp)
  target_compile_options(candump_pycan_writer PRIVATE ${GW_WARNINGS} -Wno-conversion)
  target_link_libraries(candump_pycan_writer PRIVATE gw_can_drivers)
  add_test(NAME can_candump_pycan_crosscheck
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pycan_crosscheck_test.py
                   $<TARGET_FILE:candump_pycan_writer> ${CMAKE_CURRENT_BINARY_DIR}/pycan)
  gw_test_timeout(can_candump_pycan_crosscheck 60)
endif()
