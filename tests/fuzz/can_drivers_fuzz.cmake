# Fuzz target of the candump line codec (drivers/can/candump_line.h), seeds in
# corpus/candump_line/ (one file per frame kind: classic, extended, remote, FD, error, faults).
# (tests/ is configured before drivers/: the target is resolved at generate time.)
if(EXISTS ${PROJECT_SOURCE_DIR}/drivers/can/CMakeLists.txt)
  gw_add_fuzz(candump_line SOURCES candump_line_fuzz.cpp DEPS gw_candump_line
              CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/candump_line)
endif()
