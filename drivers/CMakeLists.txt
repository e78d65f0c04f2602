# The OS edges. Built with exceptions (libraries like yaml-cpp throw); they translate every
# error into gw::Status before it reaches the core.
add_library(gw_config_yaml STATIC config/yaml_config.cpp)
# protocol/run_settings.h (header only): the run settings the file shares with the service channel.
target_include_directories(gw_config_yaml PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_compile_options(gw_config_yaml PRIVATE ${GW_WARNINGS})
target_link_libraries(gw_config_yaml PUBLIC gw_app PRIVATE yaml-cpp)
gw_add_test(config_test SOURCES config/yaml_config_test.cpp DEPS gw_config_yaml)
if(TARGET config_test AND TARGET gw_protocol_service)
  # The file's keys and the service channel's fields must agree (a test in config_test).
  target_link_libraries(config_test PRIVATE gw_protocol_service)
  target_compile_definitions(config_test PRIVATE GW_HAVE_SERVICE_TABLE=1)
endif()
add_subdirectory(recording)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/can/CMakeLists.txt)
  add_subdirectory(can)
endif()
# Atomic persistence of the configuration (service channel writes).
include(${CMAKE_CURRENT_SOURCE_DIR}/config/store.cmake OPTIONAL)
# systemd notification (Type=notify, watchdog) for the board's service.
include(${CMAKE_CURRENT_SOURCE_DIR}/systemd/systemd.cmake OPTIONAL)
# Sensors (issue #6): OpenNI2 devices and files, USB supervision; each only where pkg-config
# finds the library, so builds without them still configure.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OPENNI2 QUIET IMPORTED_TARGET GLOBAL libopenni2)
  pkg_check_modules(LIBUSB QUIET IMPORTED_TARGET GLOBAL libusb-1.0)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/usb/CMakeLists.txt)
  add_subdirectory(usb)  # the watchdog always; libusb's part where it is found
endif()
if(OPENNI2_FOUND AND TARGET gw_recording AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/openni2/CMakeLists.txt)
  add_subdirectory(openni2)
endif()
