#!/usr/bin/env bash
# Installs the Debian packages graspwatch builds with. Idempotent: does nothing (and needs no
# network) when they are already installed. Run as root on Debian 12.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkgconf libeigen3-dev doctest-dev libcli11-dev libtinyxml2-dev
      libyaml-cpp-dev libspng-dev libapriltag-dev flatbuffers-compiler libflatbuffers-dev gnuplot-nox libopenni2-dev libusb-1.0-0-dev
      clang libclang-rt-14-dev python3-canmatrix python3-lxml python3-crcmod python3-can can-utils nanopb libnanopb-dev
      gcc-arm-none-eabi libnewlib-arm-none-eabi tshark
      g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user-static qemu-system-arm ccache cpio)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
