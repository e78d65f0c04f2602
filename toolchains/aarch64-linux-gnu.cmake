# Cross toolchain: 64-bit Arm Linux (aarch64, Debian arm64) with Debian's g++-aarch64-linux-gnu
# 12. Used by the `aarch64` preset; target libraries from scripts/cross-sysroot.sh arm64; tests
# run under qemu-aarch64-static. See linux-cross.cmake.
set(GW_CROSS_TRIPLE aarch64-linux-gnu)
set(GW_CROSS_DEBARCH arm64)
set(GW_CROSS_PROCESSOR aarch64)
set(GW_CROSS_QEMU qemu-aarch64-static)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
