# Fuzz targets, one per decoder (non-negotiable 3). See gw_add_fuzz in cmake/graspwatch.cmake.
gw_add_fuzz(urdf SOURCES urdf_fuzz.cpp DEPS gw_kinematics CORPUS ${PROJECT_SOURCE_DIR}/board/hands)
gw_add_fuzz(config SOURCES config_fuzz.cpp DEPS gw_config_yaml
            CORPUS ${PROJECT_SOURCE_DIR}/board/graspwatch.yaml)
# Session decoders (drivers/recording): the TUM-folder text/PNG decoders and the .gwrec verifier.
include(${CMAKE_CURRENT_SOURCE_DIR}/recording_fuzz.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/gwrec_fuzz.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/can_fuzz.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/service_fuzz.cmake OPTIONAL)
# Fuzz target of the candump line codec (drivers/can).
include(${CMAKE_CURRENT_SOURCE_DIR}/can_drivers_fuzz.cmake OPTIONAL)
