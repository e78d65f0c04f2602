# USB supervision: the supported-sensor table and the frame watchdog (pure: graspwatch run's loop
# uses the watchdog), the libusb-1.0 enumeration / access check / reset / hotplug.
gw_add_library(gw_frame_watchdog SOURCES frame_watchdog.cpp supported_sensors.cpp
               INCLUDES ${PROJECT_SOURCE_DIR}/drivers PUBLIC_DEPS gw_core)
gw_add_library(gw_usb SOURCES usb_sensors.cpp PUBLIC_DEPS gw_frame_watchdog DEPS PkgConfig::LIBUSB)
gw_add_test(usb_test SOURCES frame_watchdog_test.cpp usb_sensors_test.cpp DEPS gw_usb PkgConfig::LIBUSB)
