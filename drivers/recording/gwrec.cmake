# The native recording `.gwrec` (gwrec_session.h): FlatBuffers, verified, memory-mapped.
add_library(gw_recording_gwrec STATIC gwrec_session.cpp)
target_include_directories(gw_recording_gwrec PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/drivers)
target_compile_options(gw_recording_gwrec PRIVATE ${GW_WARNINGS})
target_link_libraries(gw_recording_gwrec PUBLIC gw_core PRIVATE gw_protocol_gwrec)
gw_add_test(recording_gwrec_test SOURCES gwrec_session_test.cpp DEPS gw_recording_gwrec)
if(TARGET recording_gwrec_test)
  # The test builds malformed buffers with the generated builder API directly.
  target_link_libraries(recording_gwrec_test PRIVATE gw_protocol_gwrec)
endif()
