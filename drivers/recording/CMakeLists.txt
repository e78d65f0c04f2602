# Recorded sessions (drivers/recording/session.h): the TUM-style folder and the native .gwrec.
# Each form lives in its own include file; gw_recording links both plus the OpenSession factory.
include(${CMAKE_CURRENT_SOURCE_DIR}/tum.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/gwrec.cmake OPTIONAL)
if(TARGET gw_recording_tum AND TARGET gw_recording_gwrec)
  add_library(gw_recording STATIC session.cpp)
  target_include_directories(gw_recording PUBLIC ${PROJECT_SOURCE_DIR}/drivers ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(gw_recording PRIVATE ${GW_WARNINGS})
  target_link_libraries(gw_recording PUBLIC gw_recording_tum gw_recording_gwrec gw_core)
endif()
