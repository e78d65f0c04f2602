# Cross toolchain: 32-bit Arm Linux, hard-float (ARMv7-A + VFPv3-D16, Debian armhf) with Debian's
# g++-arm-linux-gnueabihf 12. Used by the `armhf` preset; target libraries from
# scripts/cross-sysroot.sh armhf; tests run under qemu-arm-static. See linux-cross.cmake.
set(GW_CROSS_TRIPLE arm-linux-gnueabihf)
set(GW_CROSS_DEBARCH armhf)
set(GW_CROSS_PROCESSOR armv7l)
set(GW_CROSS_QEMU qemu-arm-static)
# -Wno-psabi: silence GCC's note that the AAPCS passing of some std::vector iterators changed in
# GCC 7.1 (printed for every instantiation; nothing here mixes code from older compilers).
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
