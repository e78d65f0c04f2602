# USB supervision (issue #6): the supported-sensor table and the frame watchdog (pure, always
# built: graspwatch run's loop uses the watchdog), the libusb-1.0 enumeration / access check /
# reset / hotplug (only when pkg-config finds libusb-1.0). Added from drivers/CMakeLists.txt.
gw_add_library(gw_frame_watchdog SOURCES frame_watchdog.cpp supported_sensors.cpp PUBLIC_DEPS gw_core)
target_include_directories(gw_frame_watchdog PUBLIC ${PROJECT_SOURCE_DIR}/drivers)
if(LIBUSB_FOUND)
  gw_add_library(gw_usb SOURCES usb_sensors.cpp PUBLIC_DEPS gw_frame_watchdog DEPS PkgConfig::LIBUSB)
  gw_add_test(usb_test SOURCES frame_watchdog_test.cpp usb_sensors_test.cpp DEPS gw_usb PkgConfig::LIBUSB)
else()
  gw_add_test(usb_test SOURCES frame_watchdog_test.cpp DEPS gw_frame_watchdog)
endif()
