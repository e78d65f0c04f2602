#!/usr/bin/env bash
# Prepares the target sysroot of a Linux cross build (issue #5) without installing anything for
# the target architecture: the Debian packages the project links against are fetched with
# `apt-get download` into /var/cache/graspwatch/sysroot/<arch> (outside the clone, so a fresh
# clone fetches nothing; GW_SYSROOT_DEBS overrides it) and unpacked with `dpkg-deb -x` into
# build/cache/<arch>/sysroot. Debian multiarch co-installation is not used (it would replace
# host packages such as libyaml-cpp-dev:amd64).
#
# The sysroot is also the root qemu-user runs the test binaries in (`-L <sysroot>`): the cross
# toolchain's own C/C++ runtime (/usr/<triple>/lib, libc6-<arch>-cross, libstdc++6-<arch>-cross)
# is symlinked into <sysroot>/lib/<triple> and the dynamic loader into <sysroot>/lib, so a single
# glibc build is seen, and an empty <sysroot>/etc/ld.so.cache keeps the guest loader away from
# the host's cache.
#
# Rebuilt only when the package list or a package version changes (stamp: <sysroot>.stamp, the
# list of name:arch=version). Needs network only then; with a matching stamp it does nothing.
# Adding the foreign architecture to dpkg (armhf) needs root; arm64/armhf libraries are never
# installed.
# Usage: scripts/cross-sysroot.sh arm64|aarch64|armhf     (prints the sysroot path on stdout)
set -euo pipefail
self=$(realpath "$0")
cd "$(dirname "$self")/.."
case "${1:-}" in
  arm64|aarch64) arch=arm64; triple=aarch64-linux-gnu; loader=ld-linux-aarch64.so.1 ;;
  armhf|arm) arch=armhf; triple=arm-linux-gnueabihf; loader=ld-linux-armhf.so.3 ;;
  *) echo "usage: $0 arm64|armhf" >&2; exit 2 ;;
esac

# Target libraries (-dev + their runtime library packages) and arch-independent header-only
# packages. Their C/C++ runtime dependencies (libc6, libgcc-s1, libstdc++6, libc6-dev) are the
# cross toolchain's and deliberately not fetched. The DT_NEEDED check below fails when a library
# package is missing from this list.
target_pkgs=(libyaml-cpp-dev libyaml-cpp0.7 libtinyxml2-dev libtinyxml2-9 libspng-dev libspng0
             zlib1g-dev zlib1g libflatbuffers-dev libflatbuffers2 libnanopb-dev
             libopenni2-dev libopenni2-0 libjpeg62-turbo libusb-1.0-0-dev libusb-1.0-0 libudev1
             libapriltag-dev libapriltag3)
all_pkgs=(libeigen3-dev doctest-dev libcli11-dev)

cache=build/cache/$arch
debs=${GW_SYSROOT_DEBS:-/var/cache/graspwatch/sysroot/$arch}
sysroot=$PWD/$cache/sysroot
stamp=$sysroot.stamp

if [ ! -d /usr/$triple/lib ]; then
  echo "cross-sysroot: /usr/$triple missing (apt-get install g++-$triple)" >&2
  exit 1
fi
if [ "$arch" != "$(dpkg --print-architecture)" ] &&
   ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
  echo "cross-sysroot: adding dpkg foreign architecture $arch (package lists only)" >&2
  dpkg --add-architecture "$arch"
  apt-get update -qq
fi

# build/cache/<arch>/debs points at the .deb cache: cmake/packaging.cmake reads the target
# libraries' shlibs files there (the .deb Depends of a cross build).
mkdir -p "$cache" "$debs"
if [ ! -e "$cache/debs" ] || [ -L "$cache/debs" ]; then ln -sfn "$debs" "$cache/debs"; fi

# Fast path: the stamp is newer than this script (the package list) and than apt's package
# lists (the versions), so nothing can have changed.
if [ -f "$stamp" ] && [ -d "$sysroot" ] && [ "$stamp" -nt "$self" ] &&
   [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*_Packages*' -newer "$stamp" -print -quit)" ]; then
  echo "$sysroot"
  exit 0
fi

want=()
for p in "${target_pkgs[@]}"; do want+=("$p:$arch"); done
for p in "${all_pkgs[@]}"; do want+=("$p:all"); done
# One apt-cache call for every candidate version (each call reads the whole package cache).
declare -A cand=()
while IFS=' ' read -r n v; do cand[$n]=$v; done < <(
  apt-cache policy "${target_pkgs[@]/%/:$arch}" "${all_pkgs[@]}" 2>/dev/null |
    awk '/^[^ ].*:$/ {name=substr($0, 1, length($0)-1)} /^  Candidate:/ {print name, $2}')
list=""
for spec in "${want[@]}"; do
  name=${spec%:*}; a=${spec##*:}
  if [ "$a" = all ]; then v=${cand[$name]:-}; else v=${cand[$name:$a]:-}; fi
  if [ -z "$v" ] || [ "$v" = "(none)" ]; then
    echo "cross-sysroot: no candidate for $spec (apt-get update?)" >&2
    exit 1
  fi
  list+="$spec=$v"$'\n'
done
if [ -f "$stamp" ] && [ -d "$sysroot" ] && [ "$(cat "$stamp")" = "${list%$'\n'}" ]; then
  touch "$stamp"
  echo "$sysroot"
  exit 0
fi

echo "cross-sysroot: building $sysroot" >&2
files=()
fetch=()
while IFS= read -r line; do
  [ -n "$line" ] || continue
  spec=${line%%=*}; v=${line#*=}
  name=${spec%:*}; a=${spec##*:}
  f="$debs/${name}_${v//:/%3a}_${a}.deb"
  files+=("$f")
  if [ ! -s "$f" ]; then
    if [ "$a" = all ]; then fetch+=("$name=$v"); else fetch+=("$name:$a=$v"); fi
  fi
done <<< "$list"
if ((${#fetch[@]})); then
  # apt-get download writes to the current directory; as root it warns that the _apt sandbox
  # user cannot write there: harmless.
  (cd "$debs" && apt-get download -qq "${fetch[@]}" 2>&1 | grep -v "unsandboxed as root" >&2 || true)
fi
for f in "${files[@]}"; do
  [ -s "$f" ] || { echo "cross-sysroot: download failed: $f (stale package lists? apt-get update)" >&2; exit 1; }
done

rm -rf "$sysroot" "$stamp"
mkdir -p "$sysroot"
for f in "${files[@]}"; do dpkg-deb -x "$f" "$sysroot"; done

# Absolute symlinks (usr/lib/<triple>/libz.so -> /lib/<triple>/libz.so.1.2.13) point into the
# sysroot, not into the host.
while IFS= read -r -d '' l; do
  t=$(readlink "$l")
  if [[ "$t" == /* ]]; then ln -sfn "$sysroot$t" "$l"; fi
done < <(find "$sysroot" -type l -print0)

# The cross toolchain's runtime, so that <sysroot> is a complete root for qemu-user.
mkdir -p "$sysroot/lib/$triple" "$sysroot/etc"
for f in /usr/$triple/lib/*.so.*; do
  [ -e "$sysroot/lib/$triple/${f##*/}" ] || ln -s "$f" "$sysroot/lib/$triple/${f##*/}"
done
ln -sfn "/usr/$triple/lib/$loader" "$sysroot/lib/$loader"
: > "$sysroot/etc/ld.so.cache"

# Every library the sysroot ships must find its DT_NEEDED entries in the sysroot.
missing=""
while IFS= read -r -d '' so; do
  for need in $(LC_ALL=C readelf -d "$so" 2>/dev/null | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    if [ ! -e "$sysroot/lib/$triple/$need" ] && [ ! -e "$sysroot/usr/lib/$triple/$need" ]; then
      missing+="  ${so#$sysroot/} needs $need"$'\n'
    fi
  done
done < <(find "$sysroot/usr/lib/$triple" "$sysroot/lib/$triple" -name '*.so.*' -type f -print0)
if [ -n "$missing" ]; then
  printf 'cross-sysroot: unresolved libraries (add their packages to target_pkgs):\n%s' "$missing" >&2
  exit 1
fi

printf '%s\n' "${list%$'\n'}" > "$stamp"
echo "$sysroot"
