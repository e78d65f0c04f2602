# OpenNI2 (issue #6): the graspwatch driver plugin (a recorded session as an OpenNI2 device), the
# OpenNi2Source (devices and .oni files into a ring of preallocated frame buffers), their tests.

# The runtime folder OpenNI2 is loaded from in the build tree (graspwatch_device.h): Debian's
# libOpenNI2 looks for its drivers in OpenNI2/Drivers next to the library file it was loaded
# from, so a symlink to the system library in a folder of ours, plus OpenNI2/Drivers/ holding the
# plugin and the system's file device, makes OpenNI2 find the plugin without installing it.
set(GW_OPENNI2_RUNTIME_DIR ${CMAKE_BINARY_DIR}/openni2 CACHE INTERNAL "libOpenNI2 + drivers for the build tree")
find_library(GW_OPENNI2_LIBRARY NAMES OpenNI2 HINTS ${OPENNI2_LIBRARY_DIRS})
get_filename_component(gw_oni_real ${GW_OPENNI2_LIBRARY} REALPATH)
get_filename_component(gw_oni_dir ${gw_oni_real} DIRECTORY)
file(MAKE_DIRECTORY ${GW_OPENNI2_RUNTIME_DIR}/OpenNI2/Drivers)
file(CREATE_LINK ${gw_oni_real} ${GW_OPENNI2_RUNTIME_DIR}/libOpenNI2.so.0 SYMBOLIC)
if(NOT EXISTS ${gw_oni_dir}/OpenNI2/Drivers/libOniFile.so.0)
  message(FATAL_ERROR "OpenNI2's file device ${gw_oni_dir}/OpenNI2/Drivers/libOniFile.so.0 is missing (Debian libopenni2-0)")
endif()
file(CREATE_LINK ${gw_oni_dir}/OpenNI2/Drivers/libOniFile.so.0
     ${GW_OPENNI2_RUNTIME_DIR}/OpenNI2/Drivers/libOniFile.so.0 SYMBOLIC)

# The plugin: a shared object, so the static graspwatch libraries it links are built as
# position-independent code (Debian's GCC defaults to PIE, whose thread-locals a shared object
# cannot use). Only the oniDriver* entry points are exported (version script): the plugin's own
# copy of gw_recording never interposes the host program's.
set_target_properties(gw_recording gw_recording_tum gw_recording_gwrec gw_candump_line gw_bounded_file gw_file_messages gw_core
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)
gw_add_library(gw_openni2_plugin SHARED SOURCES graspwatch_device.cpp INCLUDES ${PROJECT_SOURCE_DIR}/drivers
               DEPS gw_recording PkgConfig::OPENNI2)
set_target_properties(gw_openni2_plugin PROPERTIES OUTPUT_NAME GraspwatchDevice SOVERSION 0
                      LIBRARY_OUTPUT_DIRECTORY ${GW_OPENNI2_RUNTIME_DIR}/OpenNI2/Drivers
                      LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plugin.map)
target_compile_options(gw_openni2_plugin PRIVATE -fvisibility=hidden)
target_link_options(gw_openni2_plugin PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/plugin.map -Wl,--no-undefined)

# OpenNi2Source + the FrameRing it acquires into; OpenNi2FrameSource and OpenNi2Recovery adapt it
# to the run loop's FrameSource and SensorActions seams (runtime/).
gw_add_library(gw_openni2 SOURCES openni2_source.cpp oni_recorder.cpp openni2_frame_source.cpp
               INCLUDES ${PROJECT_SOURCE_DIR}/drivers PUBLIC_DEPS gw_core gw_runtime DEPS PkgConfig::OPENNI2)
add_dependencies(gw_openni2 gw_openni2_plugin)

# gw_use_openni2_runtime(target): `target` loads libOpenNI2 from the build tree's runtime folder.
function(gw_use_openni2_runtime tgt)
  set_property(TARGET ${tgt} APPEND PROPERTY BUILD_RPATH ${GW_OPENNI2_RUNTIME_DIR})
  add_dependencies(${tgt} gw_openni2_plugin)
endfunction()

gw_add_test(openni2_test SOURCES graspwatch_device_test.cpp openni2_source_test.cpp openni2_watchdog_test.cpp
            DEPS gw_openni2 gw_recording gw_runtime PkgConfig::OPENNI2)
# OpenNI2 shuts its drivers down and unloads them with allocations of theirs still live; LSan
# cannot attribute those (frames in unloaded modules), so leak checking is off for these suites
# (ASan's other checks stay on).
if(GW_BUILD_TESTS)
  gw_use_openni2_runtime(openni2_test)
  set_tests_properties(openni2_test PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# OpenNi2FrameSource on the plugin, in a process of its own: after another case had shut
# OpenNI2 down, a new plugin device in the same process delivered no frames (not understood yet;
# alone it passes).
gw_add_test(openni2_frame_source_test SOURCES openni2_frame_source_test.cpp
            DEPS gw_openni2 gw_recording gw_runtime PkgConfig::OPENNI2)
if(GW_BUILD_TESTS)
  gw_use_openni2_runtime(openni2_frame_source_test)
  set_tests_properties(openni2_frame_source_test PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
