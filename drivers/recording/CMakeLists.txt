# Recorded sessions (drivers/recording/session.h): the TUM-style folder and the native .gwrec.
# Each form lives in its own include file; gw_recording links both plus the OpenSession factory.
include(${CMAKE_CURRENT_SOURCE_DIR}/tum.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/gwrec.cmake OPTIONAL)
