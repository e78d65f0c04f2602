# One helper per kind of target. Every target gets warnings-as-errors; core targets also get
# -fno-exceptions -fno-rtti.

set(GW_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
set(GW_CORE_FLAGS -fno-exceptions -fno-rtti)

# gw_add_library(NAME [CORE] [SHARED|OBJECT|INTERFACE] [GENERATED] SOURCES ... [INCLUDES dir...]
#                [SYSTEM_INCLUDES dir...] [DEPS ...] [PUBLIC_DEPS ...]): every library of the
# project. CORE adds the core's flags; GENERATED (code a generator wrote) drops the warning
# flags; INCLUDES are include roots the library exports besides src/ (drivers/, the project
# root for protocol/, a generated folder).
function(gw_add_library name)
  cmake_parse_arguments(A "CORE;SHARED;OBJECT;INTERFACE;GENERATED" ""
                        "SOURCES;INCLUDES;SYSTEM_INCLUDES;DEPS;PUBLIC_DEPS" ${ARGN})
  if(A_INTERFACE)
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${A_INCLUDES})
    target_link_libraries(${name} INTERFACE ${A_PUBLIC_DEPS})
    return()
  endif()
  set(kind STATIC)
  if(A_SHARED)
    set(kind SHARED)
  elseif(A_OBJECT)
    set(kind OBJECT)
  endif()
  add_library(${name} ${kind} ${A_SOURCES})
  # A library of a layer of the core (src/<layer>/, protocol/) sees only its layer's view
  # (gw_layer_view): an include of a layer it may not use does not compile. Others see src/.
  gw_layer_of_dir(${CMAKE_CURRENT_SOURCE_DIR} layer)
  if(layer)
    gw_layer_view(${layer} view)
    target_include_directories(${name} PUBLIC ${view} ${A_INCLUDES})
  else()
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src ${A_INCLUDES})
  endif()
  if(A_SYSTEM_INCLUDES)
    target_include_directories(${name} SYSTEM PUBLIC ${A_SYSTEM_INCLUDES})
  endif()
  if(NOT A_GENERATED)
    target_compile_options(${name} PRIVATE ${GW_WARNINGS})
  endif()
  if(A_CORE)
    target_compile_options(${name} PRIVATE ${GW_CORE_FLAGS})
  endif()
  target_link_libraries(${name} PUBLIC ${A_PUBLIC_DEPS} PRIVATE ${A_DEPS})
endfunction()

# Cross builds run the tests under qemu-user (CMAKE_CROSSCOMPILING_EMULATOR), several times
# slower than native: their timeouts are scaled by this factor.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(GW_TEST_TIMEOUT_FACTOR 3)
else()
  set(GW_TEST_TIMEOUT_FACTOR 1)
endif()
# gw_test_timeout(TEST [SECONDS]): ctest's TIMEOUT of TEST, SECONDS (default 300) times
# GW_TEST_TIMEOUT_FACTOR. Every test entry's timeout comes from here but firmware_link/'s (the
# firmware preset configures that folder alone, before this file).
function(gw_test_timeout test)
  set(seconds 300)
  if(ARGC GREATER 1 AND ARGV1)
    set(seconds ${ARGV1})
  endif()
  math(EXPR seconds "${seconds} * ${GW_TEST_TIMEOUT_FACTOR}")
  set_tests_properties(${test} PROPERTIES TIMEOUT ${seconds})
endfunction()

# doctest's main(), compiled once per build tree and linked into every suite (it is the largest
# translation unit of a suite: compiling it per suite cost ~2 min of a CI run).
if(GW_BUILD_TESTS AND NOT TARGET gw_doctest_main)
  add_library(gw_doctest_main OBJECT ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp)
  target_link_libraries(gw_doctest_main PRIVATE doctest::doctest)
endif()

# gw_add_test(NAME SOURCES ... DEPS ... [ARGS ...] [TIMEOUT s] [LABELS ...] [COST s]): a doctest
# binary run by ctest (with ARGS, e.g. a --test-case-exclude filter), with the counting allocator
# linked in so every suite can assert "0 allocations"; LABELS as ctest's (`slow`: the host preset
# only), COST as gw_test_cost's.
function(gw_add_test name)
  if(NOT GW_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "" "TIMEOUT;COST" "SOURCES;DEPS;ARGS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES} $<TARGET_OBJECTS:gw_doctest_main>)
  target_compile_options(${name} PRIVATE ${GW_WARNINGS} -Wno-conversion)
  # GW_SOURCE_DIR (the source tree, where fixtures are) is defined only for the files that
  # mention it (scanned at configure time: re-run cmake after adding a use): an absolute path in
  # a file's flags makes its object unique to one clone, which the compiler cache cannot share.
  foreach(src IN LISTS A_SOURCES)
    get_filename_component(abs ${src} ABSOLUTE)
    file(STRINGS ${abs} uses REGEX "GW_SOURCE_DIR" LIMIT_COUNT 1)
    if(uses)
      set_property(SOURCE ${abs} APPEND PROPERTY COMPILE_DEFINITIONS GW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endforeach()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${A_DEPS} gw_alloc_counter doctest::doctest)
  add_test(NAME ${name} COMMAND ${name} ${A_ARGS})
  gw_test_timeout(${name} ${A_TIMEOUT})
  if(A_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
  endif()
  if(A_COST)
    gw_test_cost(${name} ${A_COST})
  endif()
endfunction()

# The layers of the pure code, lowest first: what each folder's non-test files may include
# ("module/header.h"). A folder not listed may not be included by these. protocol/ is the wire
# contract: it knows core/ only, so firmware_link/ and any tool can share it.
set(GW_LAYER_core core)
set(GW_LAYER_protocol core protocol)
set(GW_LAYER_geometry core geometry)
set(GW_LAYER_kinematics core kinematics)
# The marker board and its pose from tag corners (paper Eq. 3); the YAML and the detector are drivers.
set(GW_LAYER_calibration core geometry calibration)
set(GW_LAYER_perception core geometry kinematics perception)
set(GW_LAYER_tracking core geometry kinematics tracking)
set(GW_LAYER_grasp core geometry kinematics grasp)
set(GW_LAYER_app core geometry kinematics perception tracking grasp app)
set(GW_LAYER_runtime core geometry kinematics perception tracking grasp app protocol runtime)
set(GW_LAYER_service core geometry kinematics perception tracking grasp app protocol runtime service)
# The outer folders around the core, checked for their includes only (they may use the OS and
# allocate): the simulator knows the geometry it renders; drivers/ (OS edges; its subfolders are
# include roots: "can/...", "openni2/...") implement the core's seams; host/ composes all of them
# for host programs; bench/ holds the comparison programs against peer libraries (PCL), which
# use host/ like the graspwatch program does. Nothing but the composition root (src/cli/) includes cli/, and no driver or
# simulator file includes host/.
set(gw_core_layers core geometry kinematics calibration perception tracking grasp app protocol runtime service)
set(GW_OUTER_sim core geometry kinematics calibration sim)
set(GW_OUTER_drivers ${gw_core_layers} can clock common config markerboard openni2 recording systemd usb)
set(GW_OUTER_host ${GW_OUTER_drivers} sim host)
set(GW_OUTER_bench ${GW_OUTER_host} bench)

# gw_layer_of_dir(DIR OUT): the core layer a source folder belongs to (src/<layer> with a
# GW_LAYER_<layer> list, or protocol), else "".
function(gw_layer_of_dir dir out)
  set(layer "")
  if(dir MATCHES "^${PROJECT_SOURCE_DIR}/src/([a-z_0-9]+)$")
    if(DEFINED GW_LAYER_${CMAKE_MATCH_1})
      set(layer ${CMAKE_MATCH_1})
    endif()
  elseif(dir STREQUAL "${PROJECT_SOURCE_DIR}/protocol")
    set(layer protocol)
  endif()
  set(${out} ${layer} PARENT_SCOPE)
endfunction()

# gw_layer_view(LAYER OUT): an include root holding only what LAYER may include: the folder
# build/layers/<LAYER>/ with one symbolic link per name of GW_LAYER_<LAYER> (core ->
# src/core, protocol -> protocol/, ...). The layer's libraries export it instead of src/, so
# `#include "app/pipeline.h"` in grasp/ finds no file (the configure-time check below names
# the rule as well).
function(gw_layer_view layer out)
  set(view ${CMAKE_BINARY_DIR}/layers/${layer})
  get_property(made GLOBAL PROPERTY GW_LAYER_VIEWS)
  if(NOT layer IN_LIST made)  # made anew once per configure: the list may have changed
    set_property(GLOBAL APPEND PROPERTY GW_LAYER_VIEWS ${layer})
    file(MAKE_DIRECTORY ${view})
    file(GLOB old_links LIST_DIRECTORIES true ${view}/*)
    foreach(link IN LISTS old_links)
      file(REMOVE ${link})  # a symbolic link: removed, its target untouched
    endforeach()
    foreach(name IN LISTS GW_LAYER_${layer})
      if(name STREQUAL "protocol")
        file(CREATE_LINK ${PROJECT_SOURCE_DIR}/protocol ${view}/${name} SYMBOLIC)
      else()
        file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${name} ${view}/${name} SYMBOLIC)
      endif()
    endforeach()
  endif()
  set(${out} ${view} PARENT_SCOPE)
endfunction()

# Configure-time purity check (non-negotiable 2 and 1): the core (src/ but src/cli/) and
# protocol/ include no OS/vendor headers, and use no new/malloc/std::vector/throw; each folder
# includes only the layers GW_LAYER_<folder> names. Tests (*_test.cpp) and the allocation
# counter (the allocator's witness) are exempt. Comments and string literals are stripped
# before matching.
function(gw_check_purity)
  file(GLOB_RECURSE files
       ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/src/*.cpp
       ${PROJECT_SOURCE_DIR}/protocol/*.h ${PROJECT_SOURCE_DIR}/protocol/*.cpp
       ${PROJECT_SOURCE_DIR}/protocol/*.c)
  set(problems "")
  foreach(f ${files})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
    if(rel MATCHES "^src/cli/" OR rel MATCHES "_test\\.cpp$" OR rel MATCHES "alloc_counter\\.cpp$")
      continue()
    endif()
    if(rel MATCHES "^src/([a-z_0-9]+)/")
      set(layer ${CMAKE_MATCH_1})
    else()
      set(layer protocol)
    endif()
    if(NOT DEFINED GW_LAYER_${layer})
      string(APPEND problems "  ${rel}: folder ${layer} has no GW_LAYER_${layer} in cmake/graspwatch.cmake\n")
      continue()
    endif()
    file(STRINGS ${f} lines)
    set(n 0)
    foreach(line IN LISTS lines)
      math(EXPR n "${n}+1")
      if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([a-z_0-9]+)/")
        if(NOT CMAKE_MATCH_1 IN_LIST GW_LAYER_${layer})
          string(APPEND problems "  ${rel}:${n}: ${layer}/ may not include ${CMAKE_MATCH_1}/ (layers: GW_LAYER_${layer}): ${line}\n")
        endif()
      endif()
      if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*[<\"](linux/|sys/|net/|netinet/|arpa/|unistd|fcntl|OpenNI|Driver/Oni|libusb|pthread|thread|fstream|iostream|filesystem)")
        string(APPEND problems "  ${rel}:${n}: OS/vendor/I-O header: ${line}\n")
        continue()
      endif()
      string(REGEX REPLACE "//.*$" "" code "${line}")
      string(REGEX REPLACE "\"([^\"\\\\]|\\\\.)*\"" "\"\"" code "${code}")
      string(REGEX REPLACE "'([^'\\\\]|\\\\.)*'" "''" code "${code}")
      if(code MATCHES "(^|[^A-Za-z0-9_])(new|throw|malloc|calloc|realloc)([^A-Za-z0-9_]|$)" OR
         code MATCHES "std::vector|std::string[^_v]|std::map|std::unordered_map|std::list|std::deque|std::function|make_unique|make_shared")
        string(APPEND problems "  ${rel}:${n}: allocation/exception in core: ${line}\n")
      endif()
    endforeach()
  endforeach()
  file(GLOB_RECURSE outer
       ${PROJECT_SOURCE_DIR}/sim/*.h ${PROJECT_SOURCE_DIR}/sim/*.cpp
       ${PROJECT_SOURCE_DIR}/drivers/*.h ${PROJECT_SOURCE_DIR}/drivers/*.cpp
       ${PROJECT_SOURCE_DIR}/host/*.h ${PROJECT_SOURCE_DIR}/host/*.cpp
       ${PROJECT_SOURCE_DIR}/bench/*.h ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  foreach(f ${outer})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
    if(rel MATCHES "_test\\.cpp$" OR rel MATCHES "_test_util\\.h$")
      continue()
    endif()
    string(REGEX MATCH "^[a-z]+" layer "${rel}")
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS lines)
      if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([a-z_0-9]+)/" AND NOT CMAKE_MATCH_1 IN_LIST GW_OUTER_${layer})
        string(APPEND problems "  ${rel}: ${layer}/ may not include ${CMAKE_MATCH_1}/ (layers: GW_OUTER_${layer}): ${line}\n")
      endif()
    endforeach()
  endforeach()
  if(problems)
    message(FATAL_ERROR "graspwatch purity check failed (see DESIGN in README):\n${problems}")
  endif()
endfunction()

# gw_add_module(NAME SOURCES ... TESTS ... [DEPS ...]): a core library (CORE flags) plus its
# doctest suite `${NAME}_test` built from the side-by-side *_test.cpp files.
# gw_test_cost(TEST SECONDS): ctest starts the costliest tests first. A fresh tree has no cost
# data yet, and a long test started last leaves the other core idle at the end of the run.
function(gw_test_cost test seconds)
  if(GW_BUILD_TESTS AND TEST ${test})
    set_tests_properties(${test} PROPERTIES COST ${seconds})
  endif()
endfunction()

function(gw_add_module name)
  cmake_parse_arguments(A "" "" "SOURCES;TESTS;DEPS;TEST_DEPS;TEST_ARGS" ${ARGN})
  gw_add_library(gw_${name} CORE SOURCES ${A_SOURCES} PUBLIC_DEPS ${A_DEPS})
  if(A_TESTS)
    gw_add_test(${name}_test SOURCES ${A_TESTS} DEPS gw_${name} ${A_TEST_DEPS} ARGS ${A_TEST_ARGS})
  endif()
endfunction()

# gw_add_test_part(BINARY NAME FILTER [COST s] [LABELS ...]): a second ctest entry running only the test cases
# of doctest binary BINARY that match FILTER (doctest's --test-case, comma-separated wildcards);
# BINARY's own entry excludes them (its ARGS). One suite's long cases then run beside the rest
# under ctest -j instead of after them (under qemu a suite's minutes are its preset's tail).
function(gw_add_test_part binary name filter)
  if(NOT GW_BUILD_TESTS OR NOT TARGET ${binary})
    return()
  endif()
  cmake_parse_arguments(A "" "COST" "LABELS" ${ARGN})
  add_test(NAME ${name} COMMAND ${binary} "--test-case=${filter}")
  gw_test_timeout(${name})
  if(A_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
  endif()
  if(A_COST)
    gw_test_cost(${name} ${A_COST})
  endif()
endfunction()

# gw_add_fuzz(NAME SOURCES ... DEPS ... [CORPUS dir...] [RUNS n]): a fuzz target `fuzz_NAME`
# defining LLVMFuzzerTestOneInput. With GW_LIBFUZZER (clang, the `fuzz` preset) it links
# libFuzzer; otherwise tests/fuzz/fuzz_driver.cpp replays the corpus plus RUNS seeded mutations,
# and ctest runs that as test `fuzz_NAME` (under ASan + UBSan in the asan preset).
option(GW_LIBFUZZER "Build fuzz targets with libFuzzer (clang)" OFF)
function(gw_add_fuzz name)
  if(NOT GW_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "" "RUNS" "SOURCES;DEPS;CORPUS" ${ARGN})
  if(NOT A_RUNS)
    set(A_RUNS 2000)
  endif()
  set(target fuzz_${name})
  if(NOT TARGET fuzz)
    add_custom_target(fuzz)  # builds every fuzz target (the `fuzz` build preset)
  endif()
  add_dependencies(fuzz ${target})
  set_property(GLOBAL APPEND PROPERTY GW_FUZZ_TARGETS "${target}|${A_CORPUS}")
  if(GW_LIBFUZZER)
    add_executable(${target} ${A_SOURCES})
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${A_SOURCES} ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_driver.cpp)
  endif()
  target_compile_options(${target} PRIVATE ${GW_WARNINGS} -Wno-conversion)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE ${A_DEPS})
  if(NOT GW_LIBFUZZER)
    add_test(NAME ${target} COMMAND ${target} --runs ${A_RUNS} ${A_CORPUS})
    gw_test_timeout(${target})
    set_tests_properties(${target} PROPERTIES LABELS fuzz)
  endif()
endfunction()

# Cross builds (CMAKE_CROSSCOMPILING_EMULATOR set by toolchains/linux-cross.cmake): ctest runs a
# test whose command is a target executable under the emulator, but a test driven by a host
# program (bash or python3 running `$<TARGET_FILE:tgt>` argument) would exec a foreign binary,
# which this kernel cannot (no binfmt_misc). So, in cross builds only, add_test rewrites every
# whole `$<TARGET_FILE:tgt>` argument of such a test to build/<preset>/emulated/<tgt>, a shell
# wrapper that execs the target binary under the emulator. Host builds are untouched.
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  function(gw_emulated_wrapper tgt out_var)
    set(wrapper ${CMAKE_BINARY_DIR}/emulated/${tgt})
    get_property(done GLOBAL PROPERTY GW_EMULATED_WRAPPERS)
    if(NOT tgt IN_LIST done)
      set_property(GLOBAL APPEND PROPERTY GW_EMULATED_WRAPPERS ${tgt})
      set(emu "")
      foreach(part IN LISTS CMAKE_CROSSCOMPILING_EMULATOR)
        string(APPEND emu "'${part}' ")
      endforeach()
      file(GENERATE OUTPUT ${wrapper}
           CONTENT "#!/bin/sh\n# ${tgt} under the cross build's emulator (cmake/graspwatch.cmake)\nexec ${emu}'$<TARGET_FILE:${tgt}>' \"$@\"\n"
           FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                            WORLD_READ WORLD_EXECUTE)
    endif()
    set(${out_var} ${wrapper} PARENT_SCOPE)
  endfunction()

  function(add_test)
    if(NOT ARGV0 STREQUAL "NAME")
      _add_test(${ARGV})
      return()
    endif()
    cmake_parse_arguments(T "COMMAND_EXPAND_LISTS" "NAME;WORKING_DIRECTORY" "COMMAND;CONFIGURATIONS" ${ARGV})
    list(GET T_COMMAND 0 program)
    set(command "")
    foreach(arg IN LISTS T_COMMAND)
      if(NOT TARGET ${program} AND arg MATCHES "^\\$<TARGET_FILE:([A-Za-z0-9_.+-]+)>$")
        gw_emulated_wrapper(${CMAKE_MATCH_1} arg)
      endif()
      list(APPEND command "${arg}")
    endforeach()
    set(extra "")
    if(T_WORKING_DIRECTORY)
      list(APPEND extra WORKING_DIRECTORY ${T_WORKING_DIRECTORY})
    endif()
    if(T_CONFIGURATIONS)
      list(APPEND extra CONFIGURATIONS ${T_CONFIGURATIONS})
    endif()
    if(T_COMMAND_EXPAND_LISTS)
      list(APPEND extra COMMAND_EXPAND_LISTS)
    endif()
    _add_test(NAME ${T_NAME} COMMAND ${command} ${extra})
  endfunction()
endif()
