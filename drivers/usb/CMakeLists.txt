# USB supervision: the supported-sensor table and the libusb-1.0 enumeration / access check /
# reset / hotplug. (The frame watchdog that decides when to reset is runtime/frame_watchdog.h.)
gw_add_library(gw_usb SOURCES usb_sensors.cpp supported_sensors.cpp INCLUDES ${PROJECT_SOURCE_DIR}/drivers
               PUBLIC_DEPS gw_core DEPS PkgConfig::LIBUSB)
gw_add_test(usb_test SOURCES usb_sensors_test.cpp DEPS gw_usb PkgConfig::LIBUSB)
