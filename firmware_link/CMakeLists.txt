# firmware_link: gwlink, the C99 freestanding CAN link library of the hand controller's
# firmware (issue #4). Two builds of the same sources:
#  - host (part of the graspwatch project): static library gw_firmware_link and the test
#    firmware_link_golden, which checks it against protocol/golden/can_vectors.txt and
#    protocol/golden/e2e_p01_vectors.txt;
#  - firmware (preset `firmware`: toolchains/arm-none-eabi-cortex-m4.cmake, GW_FIRMWARE_ONLY=ON):
#    the library for Cortex-M4F plus gwlink_size.elf, a minimal image calling every function,
#    whose flash / RAM use is printed after each build; preset `cortex-m4` is the same build and
#    also runs the golden test on an emulated Cortex-M4 (firmware_link_golden_qemu, below).
set(GWLINK_SOURCES src/bits.c src/e2e.c src/encode.c src/decode.c)
set(GWLINK_C_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wstrict-prototypes
    -Wmissing-prototypes -Werror)

add_library(gw_firmware_link STATIC ${GWLINK_SOURCES})
target_include_directories(gw_firmware_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(gw_firmware_link PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
# -ffp-contract=off: no fused multiply-add, so the quaternion arithmetic rounds as the host's.
target_compile_options(gw_firmware_link PRIVATE ${GWLINK_C_WARNINGS} -ffreestanding -ffp-contract=off)

if(GW_FIRMWARE_ONLY)
  # Per-function stack use (<object>.su next to each object), summarized by scripts/firmware.sh.
  target_compile_options(gw_firmware_link PRIVATE -fstack-usage)
  add_executable(gwlink_size target/size_main.c)
  set_target_properties(gwlink_size PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF SUFFIX .elf)
  target_compile_options(gwlink_size PRIVATE ${GWLINK_C_WARNINGS} -ffreestanding)
  # No C library at all: only libgcc (the soft double routines of the quaternion path).
  target_link_options(gwlink_size PRIVATE -nostdlib -nostartfiles
                      -T${CMAKE_CURRENT_SOURCE_DIR}/target/cortex_m4.ld
                      -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/gwlink_size.map)
  set_target_properties(gwlink_size PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/target/cortex_m4.ld)
  target_link_libraries(gwlink_size PRIVATE gw_firmware_link gcc)
  if(NOT CMAKE_SIZE)
    find_program(CMAKE_SIZE arm-none-eabi-size REQUIRED)
  endif()
  add_custom_command(TARGET gw_firmware_link POST_BUILD
                     COMMAND ${CMAKE_SIZE} --totals $<TARGET_OBJECTS:gw_firmware_link>
                     COMMAND_EXPAND_LISTS VERBATIM)
  add_custom_command(TARGET gwlink_size POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:gwlink_size>
                             -P ${CMAKE_CURRENT_SOURCE_DIR}/target/print_size.cmake
                     VERBATIM)

  # firmware_link_golden_qemu: the golden test (test/gwlink_golden_test.c, unchanged) built for
  # the Cortex-M4F with newlib + semihosting (librdimon) and run by ctest on an emulated MPS2
  # AN386 board (qemu-system-arm -M mps2-an386). Semihosting carries printf/stderr to the host,
  # opens protocol/golden/can_vectors.txt and e2e_p01_vectors.txt on the host (argv[1], argv[2]
  # come from -append) and turns
  # exit()'s status into qemu's exit code.
  if(NOT DEFINED GW_BUILD_TESTS OR GW_BUILD_TESTS)
    add_executable(firmware_link_golden_qemu test/gwlink_golden_test.c target/qemu_start.c)
    set_target_properties(firmware_link_golden_qemu PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF SUFFIX .elf
                          LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/target/mps2_an386.ld)
    target_compile_options(firmware_link_golden_qemu PRIVATE ${GWLINK_C_WARNINGS})
    target_link_options(firmware_link_golden_qemu PRIVATE --specs=rdimon.specs
                        -T${CMAKE_CURRENT_SOURCE_DIR}/target/mps2_an386.ld)
    target_link_libraries(firmware_link_golden_qemu PRIVATE gw_firmware_link m)
    find_program(GW_QEMU_SYSTEM_ARM qemu-system-arm)
    if(GW_QEMU_SYSTEM_ARM)
      # The image's argv is the semihosting command line, "<kernel> <append>", which newlib's
      # start-up reads into a 255-byte buffer: both paths relative to the build tree, where the
      # test runs, so a clone in a deep folder still fits (absolute paths of a 180-character
      # clone overflowed it: argv[0] came back null).
      file(RELATIVE_PATH gw_golden_elf ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/firmware_link_golden_qemu.elf)
      file(RELATIVE_PATH gw_golden_vectors ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/protocol/golden/can_vectors.txt)
      file(RELATIVE_PATH gw_p01_vectors ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/protocol/golden/e2e_p01_vectors.txt)
      add_test(NAME firmware_link_golden_qemu
               COMMAND ${GW_QEMU_SYSTEM_ARM} -M mps2-an386 -cpu cortex-m4 -nographic -monitor none
                       -serial none -semihosting-config enable=on,target=native
                       -kernel ${gw_golden_elf} -append "${gw_golden_vectors} ${gw_p01_vectors}"
               WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
      set_tests_properties(firmware_link_golden_qemu PROPERTIES TIMEOUT 120 LABELS qemu)
    else()
      message(STATUS "graspwatch: qemu-system-arm not found: firmware_link_golden_qemu is built but not run")
    endif()
  endif()
  return()
endif()

if(GW_BUILD_TESTS)
  add_executable(firmware_link_golden test/gwlink_golden_test.c)
  set_target_properties(firmware_link_golden PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(firmware_link_golden PRIVATE ${GWLINK_C_WARNINGS})
  target_link_libraries(firmware_link_golden PRIVATE gw_firmware_link m)
  add_test(NAME firmware_link_golden
           COMMAND firmware_link_golden ${PROJECT_SOURCE_DIR}/protocol/golden/can_vectors.txt
                   ${PROJECT_SOURCE_DIR}/protocol/golden/e2e_p01_vectors.txt)
  set_tests_properties(firmware_link_golden PROPERTIES TIMEOUT 60)
endif()
