# Shared part of the Debian Linux cross toolchains (aarch64-linux-gnu.cmake,
# arm-linux-gnueabihf.cmake), which set GW_CROSS_TRIPLE, GW_CROSS_DEBARCH, GW_CROSS_PROCESSOR,
# GW_CROSS_QEMU first. Compiler: Debian's cross g++ 12 (g++-<triple>), whose C/C++ runtime lives
# in /usr/<triple>. Target libraries: the sysroot scripts/cross-sysroot.sh <debarch> unpacks
# into build/cache/<debarch>/sysroot (override with -DGW_CROSS_SYSROOT=...). Tests run under
# qemu-user with that sysroot as the guest root (CMAKE_CROSSCOMPILING_EMULATOR).
# Host tools the build runs (flatc, nanopb_generator.py, python3) are the host's: programs are
# never looked for in the target root.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${GW_CROSS_PROCESSOR})
set(CMAKE_LIBRARY_ARCHITECTURE ${GW_CROSS_TRIPLE})

set(CMAKE_C_COMPILER ${GW_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${GW_CROSS_TRIPLE}-g++)

if(NOT GW_CROSS_SYSROOT)
  if(DEFINED ENV{GW_CROSS_SYSROOT})
    set(GW_CROSS_SYSROOT $ENV{GW_CROSS_SYSROOT})
  else()
    get_filename_component(GW_CROSS_SYSROOT
                           ${CMAKE_CURRENT_LIST_DIR}/../build/cache/${GW_CROSS_DEBARCH}/sysroot ABSOLUTE)
  endif()
endif()
set(GW_CROSS_SYSROOT ${GW_CROSS_SYSROOT} CACHE PATH "Target libraries (scripts/cross-sysroot.sh)")
if(NOT EXISTS ${GW_CROSS_SYSROOT}.stamp AND NOT EXISTS ${GW_CROSS_SYSROOT}/usr/include)
  message(FATAL_ERROR "No target sysroot at ${GW_CROSS_SYSROOT}: run "
                      "scripts/cross-sysroot.sh ${GW_CROSS_DEBARCH} (or scripts/cross.sh)")
endif()
# Try-compile projects re-read this file: hand them the same sysroot.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES GW_CROSS_SYSROOT)

# Headers and libraries: the unpacked target packages, then the cross compiler's own root. Not
# CMAKE_SYSROOT: the C library headers are the cross compiler's, not in the unpacked sysroot.
set(CMAKE_FIND_ROOT_PATH ${GW_CROSS_SYSROOT} /usr/${GW_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (host pkgconf) reads only the target's .pc files and prefixes their paths.
set(ENV{PKG_CONFIG_SYSROOT_DIR} ${GW_CROSS_SYSROOT})
set(ENV{PKG_CONFIG_LIBDIR}
    "${GW_CROSS_SYSROOT}/usr/lib/${GW_CROSS_TRIPLE}/pkgconfig:${GW_CROSS_SYSROOT}/usr/share/pkgconfig")
unset(ENV{PKG_CONFIG_PATH})

# The linker resolves the unpacked libraries' own dependencies (libspng -> libz) in the sysroot.
set(_gw_rpath_link "-Wl,-rpath-link,${GW_CROSS_SYSROOT}/usr/lib/${GW_CROSS_TRIPLE}:${GW_CROSS_SYSROOT}/lib/${GW_CROSS_TRIPLE}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_gw_rpath_link}")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "${_gw_rpath_link}")

# ctest (and add_custom_command on target executables) run target binaries under qemu-user,
# with the sysroot (target libraries + the cross toolchain's glibc) as the guest root.
set(CMAKE_CROSSCOMPILING_EMULATOR ${GW_CROSS_QEMU} -L ${GW_CROSS_SYSROOT})

# Floating-point contraction stays at GCC's default (-ffp-contract=fast for GNU C++), on purpose:
# aarch64 fuses a*b+c into one FMA (one rounding) where x86-64 without -mfma rounds twice, so
# float results can differ in the last bit between targets. -ffp-contract=off would not make the
# targets bit-identical anyway (armhf has no NEON: Eigen reduces in a different order; libm
# differs), and FMA is what makes the 15 M instructions/frame budget on the board. So: the
# pipeline's outputs are compared across targets within tolerances (the board test: frame ±1,
# levels within a stated tolerance); byte-exact golden files (the .gwrec seed corpus, CAN frame
# encodings) must come from exact inputs - integers, or one rounding per value - never from
# a*b+c in test code (drivers/recording/gwrec_session_test.cpp MakeFrame).
