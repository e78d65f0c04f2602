# The OS edges. Built with exceptions (libraries like yaml-cpp throw); they translate every
# error into gw::Status before it reaches the core. Every library here is found by
# scripts/deps.sh's packages (and scripts/cross-sysroot.sh's for the cross builds): none is
# optional, so a missing package fails the configure step instead of dropping a feature.
find_package(PkgConfig REQUIRED)

# Whole files the program is told to read (configs, URDFs), bounded and refused when they are
# not regular files.
gw_add_library(gw_bounded_file SOURCES common/bounded_file.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC_DEPS gw_core)
gw_add_test(bounded_file_test SOURCES common/bounded_file_test.cpp DEPS gw_bounded_file)
# The text decoders' messages: file, line, the field clipped and masked.
gw_add_library(gw_file_messages SOURCES common/file_messages.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC_DEPS gw_core)
gw_add_test(file_messages_test SOURCES common/file_messages_test.cpp DEPS gw_file_messages)

# The configuration file (YAML) and its atomic persistence (the service channel's writes:
# POSIX open/fsync/rename).
gw_add_library(gw_config_yaml SOURCES config/yaml_config.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}
               PUBLIC_DEPS gw_app DEPS gw_service gw_bounded_file yaml-cpp)
# The file's keys are the service channel's field table (service/config_fields.h); config_test
# checks the round trip.
gw_add_test(config_test SOURCES config/yaml_config_test.cpp DEPS gw_config_yaml gw_service)
gw_add_library(gw_config_store SOURCES config/config_store.cpp PUBLIC_DEPS gw_config_yaml DEPS gw_service)
gw_add_test(config_store_test SOURCES config/config_store_test.cpp DEPS gw_config_store)

# The marker board's description (board.yaml, paper Eq. 3) read into calibration/'s MarkerBoard.
gw_add_library(gw_board_yaml SOURCES markerboard/board_yaml.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
               PUBLIC_DEPS gw_calibration DEPS gw_bounded_file gw_file_messages yaml-cpp)
gw_add_test(board_yaml_test SOURCES markerboard/board_yaml_test.cpp DEPS gw_board_yaml)

# AprilTag 3 detection (libapriltag) in the form calibration/board_pose.h takes, and the
# families' printed patterns for the simulator. Allocates per call: calibration, not frame path.
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET GLOBAL apriltag)
gw_add_library(gw_apriltag SOURCES markerboard/apriltag_detector.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
               PUBLIC_DEPS gw_calibration DEPS PkgConfig::APRILTAG)

add_subdirectory(recording)
add_subdirectory(can)

# systemd service notification (sd_notify(3): READY / WATCHDOG / STATUS / STOPPING datagrams to
# $NOTIFY_SOCKET) without libsystemd, for `graspwatch run` as a Type=notify service
# (board/systemd/graspwatch.service).
gw_add_library(gw_sd_notify SOURCES systemd/sd_notify.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC_DEPS gw_core)
gw_add_test(sd_notify_test SOURCES systemd/sd_notify_test.cpp DEPS gw_sd_notify)

# Sensors: USB supervision (libusb-1.0) and OpenNI2 devices and files.
pkg_check_modules(OPENNI2 REQUIRED IMPORTED_TARGET GLOBAL libopenni2)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET GLOBAL libusb-1.0)
add_subdirectory(usb)
add_subdirectory(openni2)

# The run loop's clock on the OS's monotonic clock.
gw_add_library(gw_steady_clock SOURCES clock/steady_loop_clock.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
               PUBLIC_DEPS gw_runtime)
