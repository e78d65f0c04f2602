# The TUM-style session folder (tum_session.h): text decoders, PNG codec (libspng), reader/writer.
if(NOT TARGET PkgConfig::SPNG)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET GLOBAL spng)
endif()
add_library(gw_recording_tum STATIC
  ${CMAKE_CURRENT_LIST_DIR}/png_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/session_text.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tum_session.cpp)
target_include_directories(gw_recording_tum PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/drivers)
target_compile_options(gw_recording_tum PRIVATE ${GW_WARNINGS})
target_link_libraries(gw_recording_tum PUBLIC gw_core PRIVATE yaml-cpp PkgConfig::SPNG gw_candump_line)
gw_add_test(recording_tum_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/png_io_test.cpp ${CMAKE_CURRENT_LIST_DIR}/session_text_test.cpp
          ${CMAKE_CURRENT_LIST_DIR}/tum_session_test.cpp
  DEPS gw_recording_tum)
