cmake_minimum_required(VERSION 3.25)
project(graspwatch VERSION 0.1.0 LANGUAGES C CXX)

# The `firmware` preset: only firmware_link/ (C99, freestanding), cross-built for Cortex-M4F
# with toolchains/arm-none-eabi-cortex-m4.cmake, before any host library is looked for.
option(GW_FIRMWARE_ONLY "Build only firmware_link/ (for the firmware cross toolchain)" OFF)
if(GW_FIRMWARE_ONLY)
  enable_testing()  # firmware_link_golden_qemu (preset cortex-m4), run on qemu-system-arm
  add_subdirectory(firmware_link)
  return()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(GW_BUILD_TESTS "Build the doctest suites" ON)
# The test presets that skip label `slow` (asan, aarch64, armhf) turn this off: the suites that
# only slow tests run are then not built at all.
option(GW_BUILD_SLOW_TESTS "Build the suites only tests labelled slow run" ON)
# OFF (the armhf preset, the 32-bit check): only the pure core, protocol/, drivers/,
# firmware_link/, their suites and the fuzz targets' replays; not the simulator, host/, the
# graspwatch program or the cross-module tests. The deployment target (aarch64) builds all.
option(GW_BUILD_PROGRAM "Build the simulator, host/, the graspwatch program and their tests" ON)

include(cmake/graspwatch.cmake)
# Non-negotiable 2: the core and protocol/ stay pure. Fails the configure step when they do not.
gw_check_purity()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 QUIET)
if(NOT TARGET tinyxml2::tinyxml2)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
  add_library(tinyxml2::tinyxml2 ALIAS PkgConfig::TINYXML2)
endif()
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
if(GW_BUILD_TESTS)
  find_package(doctest REQUIRED)
  enable_testing()
endif()

add_subdirectory(src)
if(GW_BUILD_PROGRAM)
  add_subdirectory(sim)
endif()
add_subdirectory(protocol)
add_subdirectory(drivers)
if(GW_BUILD_PROGRAM)
  add_subdirectory(host)
  add_subdirectory(bench)
  add_subdirectory(tests)
else()
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(firmware_link)
if(GW_BUILD_PROGRAM)
  add_subdirectory(src/cli)
  # install() rules and the .deb (cpack): cmake/packaging.cmake, checked by scripts/package.sh.
  include(cmake/packaging.cmake)
endif()

# The list of fuzz targets and their seed corpora, for scripts/fuzz.sh.
get_property(gw_fuzz_targets GLOBAL PROPERTY GW_FUZZ_TARGETS)
string(REPLACE ";" "\n" gw_fuzz_lines "${gw_fuzz_targets}")
file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${gw_fuzz_lines}\n")
