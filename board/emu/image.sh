#!/usr/bin/env bash
# The emulated board's system image (issue #5): Debian's arm64 kernel with its CAN modules and
# an initramfs (cpio newc, gzip) holding busybox (/init), iproute2's ip, can-utils, the
# cross-built graspwatch and every library they load, all from Debian arm64 packages.
#
# Packages are fetched with `apt-get download` (arm64) and unpacked with `dpkg-deb -x` into a
# cache outside the clone (GW_BOARD_CACHE, default /var/cache/graspwatch/board), so a fresh
# clone (CI) reuses them; nothing is installed for arm64 (dpkg multiarch would replace host
# packages). Stamps:
#   <cache>/pkgs.stamp          name:arch=version of every package; re-resolved only when apt's
#                               package lists or this script are newer than it
#   <cache>/initramfs-<key>.cpio.gz   key = hash of the package stamp, this script, the guest's
#                               init and the graspwatch binary: rebuilt only when one changes
#                               (the newest 3 are kept)
# Data (sessions) and results do not go into the image: the guest mounts a 9p share
# (board/emu/init), so a new test session needs no new image.
#
# Usage: board/emu/image.sh GRASPWATCH_BINARY
#   prints two lines: the kernel Image path and the initramfs path. Progress goes to stderr.
set -euo pipefail
self=$(realpath "$0")
here=$(dirname "$self")
gw_bin=${1:?usage: image.sh GRASPWATCH_BINARY}
[ -x "$gw_bin" ] || { echo "image: $gw_bin is not an executable" >&2; exit 2; }
cache=${GW_BOARD_CACHE:-/var/cache/graspwatch/board}
mkdir -p "$cache/debs"
arch=arm64
triple=aarch64-linux-gnu
log() { echo "image: $*" >&2; }
t_start=$EPOCHREALTIME  # GW_IMAGE_TRACE=1: elapsed seconds per step
trace() { [ -z "${GW_IMAGE_TRACE:-}" ] || log "$(awk -v a="$t_start" -v b="$EPOCHREALTIME" 'BEGIN{printf "%.2f", b-a}') s: $*"; }

# What goes on the board. The kernel package is the one linux-image-arm64 points at (not the
# cloud flavour: it has no CAN drivers). The libraries are those the programs below load; the
# DT_NEEDED closure check names any that is missing here.
base_pkgs=(busybox-static can-utils iproute2 libc6 libgcc-s1 libstdc++6
           libbpf1 libelf1 libmnl0 libbsd0 libmd0 libcap2 zlib1g libzstd1
           libyaml-cpp0.7 libtinyxml2-9 libspng0 libflatbuffers2 libopenni2-0 libusb-1.0-0 libudev1 libjpeg62-turbo
           libapriltag3)
# Modules to load (their dependencies come first, found in the modules' .modinfo).
modules=(can can-raw can-bcm can-isotp can-dev vcan sja1000 kvaser_pci
         virtio_pci 9pnet 9pnet_virtio netfs fscache 9p)
# Programs copied from the packages (path in the unpacked root -> /bin/<name>).
programs=(bin/ip usr/bin/candump usr/bin/cansend usr/bin/cangen usr/bin/canbusload)

stamp=$cache/pkgs.stamp
pkgroot=$cache/root  # every package unpacked together
fresh() {  # the package stamp is newer than this script and apt's lists
  [ -f "$stamp" ] && [ -d "$pkgroot" ] && [ "$stamp" -nt "$self" ] &&
    [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*_Packages*' -newer "$stamp" -print -quit 2>/dev/null)" ]
}

if ! fresh; then
  kernel=$(apt-cache depends "linux-image-arm64:$arch" 2>/dev/null |
           sed -n 's/^ *Depends: \(linux-image-[0-9][^:]*-arm64\)\(:arm64\)\{0,1\}$/\1/p' | head -1)
  if [ -z "$kernel" ]; then
    if [ -f "$stamp" ] && [ -d "$pkgroot" ]; then
      log "cannot resolve linux-image-arm64 (apt-get update?); using the cached packages"
      touch "$stamp"
    else
      log "cannot resolve linux-image-arm64:$arch (dpkg --add-architecture arm64 && apt-get update)"
      exit 1
    fi
  else
    pkgs=("$kernel" "${base_pkgs[@]}")
    declare -A cand=()
    while IFS=' ' read -r n v; do cand[$n]=$v; done < <(
      apt-cache policy "${pkgs[@]/%/:$arch}" 2>/dev/null |
        awk '/^[^ ].*:$/ {name=substr($0, 1, length($0)-1)} /^  Candidate:/ {print name, $2}')
    list=""
    for p in "${pkgs[@]}"; do
      v=${cand[$p:$arch]:-}
      if [ -z "$v" ] || [ "$v" = "(none)" ]; then log "no candidate for $p:$arch (apt-get update?)"; exit 1; fi
      list+="$p:$arch=$v"$'\n'
    done
    list=${list%$'\n'}
    if [ -f "$stamp" ] && [ -d "$pkgroot" ] && [ "$(cat "$stamp")" = "$list" ]; then
      touch "$stamp"
    else
      log "fetching and unpacking $(wc -l <<< "$list") arm64 packages into $cache"
      files=(); fetch=()
      while IFS= read -r line; do
        spec=${line%%=*}; v=${line#*=}; name=${spec%:*}
        f="$cache/debs/${name}_${v//:/%3a}_${arch}.deb"
        files+=("$f")
        [ -s "$f" ] || fetch+=("$name:$arch=$v")
      done <<< "$list"
      if ((${#fetch[@]})); then
        (cd "$cache/debs" && apt-get download -qq "${fetch[@]}" 2>&1 | grep -v "unsandboxed as root" >&2 || true)
      fi
      for f in "${files[@]}"; do [ -s "$f" ] || { log "download failed: $f"; exit 1; }; done
      rm -rf "$pkgroot.new" "$stamp"
      mkdir -p "$pkgroot.new"
      for f in "${files[@]}"; do dpkg-deb -x "$f" "$pkgroot.new"; done
      rm -rf "$pkgroot"
      mv "$pkgroot.new" "$pkgroot"
      printf '%s\n' "$list" > "$stamp"
      # Drop .debs no longer listed (old kernels are 60 MB each).
      for f in "$cache"/debs/*.deb; do
        keep=0
        for g in "${files[@]}"; do [ "$f" = "$g" ] && keep=1; done
        [ $keep = 1 ] || rm -f "$f"
      done
    fi
  fi
fi

trace "packages ready"
kver=$(sed -n 's/^linux-image-\([0-9][^:]*-arm64\):.*/\1/p' "$stamp")
kernel_image=$pkgroot/boot/vmlinuz-$kver
moddir=$pkgroot/lib/modules/$kver
[ -f "$kernel_image" ] && [ -d "$moddir" ] || { log "kernel $kver not unpacked in $pkgroot"; exit 1; }

trace "kernel found"
key=$( { cat "$stamp"; sha256sum "$self" "$here/init" "$gw_bin" | cut -d' ' -f1; } | sha256sum | cut -c1-16)
initrd=$cache/initramfs-$key.cpio.gz
if [ -s "$initrd" ]; then
  touch "$initrd"
  printf '%s\n%s\n' "$kernel_image" "$initrd"
  exit 0
fi

# A path of the unpacked root with its symlinks resolved inside the root (Debian's packages
# have absolute links, e.g. /lib/ld-linux-aarch64.so.1 -> /lib/aarch64-linux-gnu/...).
in_root() {
  local p=$1 t i
  for ((i = 0; i < 40; ++i)); do
    [ -L "$pkgroot$p" ] || { echo "$pkgroot$p"; return 0; }
    t=$(readlink "$pkgroot$p")
    if [[ "$t" == /* ]]; then p=$t; else p=$(dirname "$p")/$t; fi
  done
  log "symlink loop at $1"; exit 1
}

trace "building"
log "building $initrd"
work=$(mktemp -d "$cache/work.XXXXXX")
trap 'rm -rf "$work"' EXIT
r=$work/root
mkdir -p "$r"/{bin,sbin,usr/bin,lib/modules,lib/$triple,etc,proc,sys,dev,tmp,mnt/host,root,run}
cp "$pkgroot/bin/busybox" "$r/bin/busybox"
cp "$here/init" "$r/init"
chmod 755 "$r/init"
cp "$gw_bin" "$r/usr/bin/graspwatch"
for p in "${programs[@]}"; do cp "$(in_root "/$p")" "$r/usr/bin/${p##*/}"; done
# A console for the kernel to hand to /init (devtmpfs replaces /dev afterwards).
mknod -m 600 "$r/dev/console" c 5 1 2>/dev/null || true

# Modules in dependency order, flattened into /lib/modules/<name>.ko; /etc/modules lists them.
declare -A loaded=()
modpath() {  # module name (- and _ alike) -> its file, from the kernel's modules.order
  local re=${1//[-_]/[-_]}
  local rel
  rel=$(grep -m1 "/$re\.ko\$" "$moddir/modules.order" || true)
  [ -n "$rel" ] && echo "$moddir/$rel"
}
trace "files copied"
order=()
add_module() {
  local m=$1 f dep
  f=$(modpath "$m")
  [ -n "$f" ] || { log "module $m not in $moddir"; exit 1; }
  local n=${f##*/}; n=${n%.ko}
  [ -z "${loaded[$n]:-}" ] || return 0
  for dep in $(strings "$f" | sed -n 's/^depends=//p' | tr ',' ' '); do add_module "$dep"; done
  loaded[$n]=1
  order+=("$n")
  cp "$f" "$r/lib/modules/$n.ko"
}
for m in "${modules[@]}"; do add_module "$m"; done
printf '%s\n' "${order[@]}" > "$r/etc/modules"

# Libraries: the DT_NEEDED closure of every program, from the unpacked packages.
trace "modules copied"
libdirs=("/lib/$triple" "/usr/lib/$triple" "/lib")
declare -A have=()
missing=""
copy_needed() {
  local need d found
  for need in $(LC_ALL=C readelf -d "$1" 2>/dev/null | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [ -z "${have[$need]:-}" ] || continue
    found=""
    for d in "${libdirs[@]}"; do
      if [ -e "$pkgroot$d/$need" ] || [ -L "$pkgroot$d/$need" ]; then found=$(in_root "$d/$need"); break; fi
    done
    if [ -z "$found" ]; then missing+="  $(basename "$1") needs $need"$'\n'; have[$need]=missing; continue; fi
    have[$need]=1
    cp "$found" "$r/lib/$triple/$need"
    copy_needed "$r/lib/$triple/$need"
  done
}
for b in "$r"/usr/bin/*; do copy_needed "$b"; done
if [ -n "$missing" ]; then
  printf 'image: unresolved libraries (add their packages to base_pkgs):\n%s' "$missing" >&2
  exit 1
fi
cp "$(in_root /lib/ld-linux-aarch64.so.1)" "$r/lib/ld-linux-aarch64.so.1"
# The loader's search path (no ld.so.cache on the board).
printf '/lib/%s\n' "$triple" > "$r/etc/ld.so.conf"

trace "libraries copied"
(cd "$r" && find . -print0 | LC_ALL=C sort -z | cpio --null -o -H newc -R 0:0 --quiet) | gzip -6 > "$work/initramfs.cpio.gz"
mv "$work/initramfs.cpio.gz" "$initrd"
trace "archive written"
ls -1t "$cache"/initramfs-*.cpio.gz | tail -n +4 | xargs -r rm -f
log "initramfs $(du -h "$initrd" | cut -f1) ($(wc -l < "$r/etc/modules") modules)"
printf '%s\n%s\n' "$kernel_image" "$initrd"
