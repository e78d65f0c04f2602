#!/usr/bin/env bash
# The Debian package (issue #5, cmake/packaging.cmake): builds `graspwatch` in an existing build
# tree, runs cpack there, and checks the .deb:
#   - control: Package, Architecture (the tree's target), conffiles, maintainer scripts (sh -n);
#   - Depends: every DT_NEEDED soname of the packaged binary is provided by a package named in
#     Depends (looked up independently: dpkg -S for installed/cross libraries, dpkg-deb -c over the
#     cached target .debs of a cross build);
#   - files: the binary (of the right ELF machine), /etc/graspwatch/graspwatch.yaml, the URDFs,
#     the systemd unit, udev rules and the networkd file;
#   - the installed configuration is valid (`graspwatch config --file`, under qemu-user for a
#     cross build) and names a URDF the package installs;
#   - the unit passes `systemd-analyze verify` (only "/usr/bin/graspwatch is not executable" -
#     it is not installed on this machine - is allowed);
#   - the udev rules parse (a strict line parser: udevadm verify needs systemd >= 254, and
#     Debian 12 has 252);
#   - lintian, if installed (its findings are printed, not counted).
# Prints `package: N passed, M failed, K skipped` (a check whose tool is missing is skipped and
# named, never left out silently); exit status 0 only when nothing failed.
# Usage: scripts/package.sh [BUILD_DIR ...]   (default: build/aarch64 if configured, plus
#        build/host)                            GW_JOBS=n for the build (default 2)
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
jobs=${GW_JOBS:-2}
dirs=("$@")
if ((${#dirs[@]} == 0)); then
  [ -f build/aarch64/CMakeCache.txt ] && dirs+=(build/aarch64)
  [ -f build/host/CMakeCache.txt ] && dirs+=(build/host)
fi
pass=0; fail=0; skip=0
ok() { echo "  ok   $*"; pass=$((pass + 1)); }
skipped() { echo "  SKIP $*"; skip=$((skip + 1)); }
bad() { echo "  FAIL $*"; fail=$((fail + 1)); }
check() { local what=$1; shift; if "$@" >/dev/null 2>&1; then ok "$what"; else bad "$what"; fi; }

check_udev_rules() {  # strict syntax of udev rules files (keys, operators, quoting, labels)
  python3 - "$@" <<'EOF'
import re, sys
keys = {"ACTION", "DEVPATH", "KERNEL", "KERNELS", "NAME", "SYMLINK", "SUBSYSTEM", "SUBSYSTEMS",
        "DRIVER", "DRIVERS", "ATTR", "ATTRS", "SYSCTL", "ENV", "CONST", "TAG", "TAGS", "TEST",
        "PROGRAM", "RESULT", "OWNER", "GROUP", "MODE", "SECLABEL", "RUN", "LABEL", "GOTO",
        "IMPORT", "OPTIONS", "DEVTYPE"}
with_attr = {"ATTR", "ATTRS", "SYSCTL", "ENV", "CONST", "TEST", "RUN", "IMPORT", "SECLABEL"}
tok = re.compile(r'\s*([A-Z]+)(\{[^}]+\})?\s*(==|!=|\+=|-=|:=|=)\s*"([^"\\]*(?:\\.[^"\\]*)*)"\s*(,|$)')
errors = 0
for path in sys.argv[1:]:
    labels, gotos = set(), []
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        line = line.rstrip("\n")
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        pos, match_keys = 0, 0
        while pos < len(line):
            m = tok.match(line, pos)
            if not m:
                print(f"{path}:{n}: cannot parse at column {pos + 1}: {line[pos:]!r}"); errors += 1; break
            key, attr, op, val = m.group(1), m.group(2), m.group(3), m.group(4)
            if key not in keys or (attr and key not in with_attr) or (key in {"ATTR", "ATTRS", "ENV"} and not attr):
                print(f"{path}:{n}: bad key {key}{attr or ''}"); errors += 1
            if op in ("==", "!="): match_keys += 1
            if key == "LABEL": labels.add(val)
            if key == "GOTO": gotos.append((n, val))
            if key == "MODE" and not re.fullmatch(r"0[0-7]{3}", val):
                print(f"{path}:{n}: MODE {val!r} is not an octal mode"); errors += 1
            pos = m.end()
            if m.group(5) == "" and pos < len(line):
                print(f"{path}:{n}: missing comma"); errors += 1; break
    for n, g in gotos:
        if g not in labels:
            print(f"{path}:{n}: GOTO {g} has no LABEL"); errors += 1
sys.exit(1 if errors else 0)
EOF
}

for dir in "${dirs[@]}"; do
  echo "=== package $dir ==="
  if [ ! -f "$dir/CMakeCache.txt" ]; then bad "$dir is not a configured build tree"; continue; fi
  # Re-configure (packaging.cmake may be newer than the tree), then the binary only.
  if ! cmake "$dir" >/dev/null || ! cmake --build "$dir" --target graspwatch -j "$jobs" >/dev/null; then
    bad "$dir: configure/build graspwatch"; continue
  fi
  rm -rf "$dir/packages"
  if ! (cd "$dir" && cpack -G DEB -B "$PWD/packages" 2>&1 | sed -n 's/^CPack: - package: /  built /p; /packaging: Depends/s/^-- /  /p'); then
    bad "$dir: cpack"; continue
  fi
  deb=$(ls "$dir"/packages/graspwatch_*.deb 2>/dev/null | head -1)
  if [ -z "$deb" ]; then bad "$dir: no .deb written"; continue; fi
  arch=$(sed -n 's/^set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "\(.*\)")/\1/p' "$dir/CPackConfig.cmake")
  sysroot=$(sed -n 's/^GW_CROSS_SYSROOT:PATH=//p' "$dir/CMakeCache.txt")
  echo "  $deb ($arch)"
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  dpkg-deb -x "$deb" "$tmp/root"; dpkg-deb -e "$deb" "$tmp/DEBIAN"
  field() { dpkg-deb -f "$deb" "$1"; }
  check "Package: graspwatch" test "$(field Package)" = graspwatch
  check "Architecture: $arch" test "$(field Architecture)" = "$arch"
  check "conffiles lists /etc/graspwatch/graspwatch.yaml" grep -qx /etc/graspwatch/graspwatch.yaml "$tmp/DEBIAN/conffiles"
  for s in postinst prerm postrm; do
    check "$s is executable and parses (sh -n)" sh -c "test -x '$tmp/DEBIAN/$s' && sh -n '$tmp/DEBIAN/$s'"
  done
  for f in usr/bin/graspwatch etc/graspwatch/graspwatch.yaml \
           usr/share/graspwatch/hands/allegro_hand_v4_right.urdf \
           usr/share/graspwatch/hands/shadow_hand_e_right.urdf \
           usr/share/graspwatch/hands/robotiq_3f_gripper.urdf \
           usr/share/graspwatch/boards/hand_base_4tags.yaml \
           usr/lib/systemd/system/graspwatch.service usr/lib/udev/rules.d/70-graspwatch-sensors.rules \
           usr/lib/systemd/network/80-graspwatch-can.network usr/share/doc/graspwatch/copyright; do
    check "file /$f" test -f "$tmp/root/$f"
  done
  case "$arch" in arm64) machine=AArch64 ;; armhf) machine=ARM ;; amd64) machine=X86-64 ;; *) machine=? ;; esac
  check "/usr/bin/graspwatch is an ELF for $machine" sh -c "readelf -h '$tmp/root/usr/bin/graspwatch' | grep -q 'Machine:.*$machine'"

  # Depends: each NEEDED soname's package, found independently of packaging_depends.cmake.
  depends=$(field Depends)
  echo "  Depends: $depends"
  check "Depends has adduser (postinst)" sh -c "echo '$depends' | grep -qw adduser"
  check "Depends has libapriltag3 (graspwatch calibrate's detector)" sh -c "echo '$depends' | grep -qw libapriltag3"
  for so in $(readelf -d "$tmp/root/usr/bin/graspwatch" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    pkg=""
    if [ -n "$sysroot" ]; then
      for d in "$sysroot"/../debs/*_"$arch".deb; do
        # grep without -q reads the whole listing: -q's early exit would SIGPIPE dpkg-deb and
        # pipefail would call the match a failure.
        if dpkg-deb -c "$d" 2>/dev/null | grep "/$so\( \|$\)" > /dev/null; then pkg=$(dpkg-deb -f "$d" Package); break; fi
      done
    fi
    if [ -z "$pkg" ]; then
      pkg=$(dpkg -S "*/$so" 2>/dev/null | tr ',' '\n' | sed 's/^ *//; s/: .*//' |
            grep -E "(:$arch|-$arch-cross)\$" | head -1 | sed "s/:$arch\$//; s/-$arch-cross\$//")
    fi
    if [ -z "$pkg" ]; then bad "no package found that ships $so ($arch)"; continue; fi
    check "Depends names $pkg (for $so)" sh -c "echo '$depends' | tr ',' '\n' | sed 's/^ *//; s/ .*//' | grep -qx '$pkg'"
  done

  # The installed configuration: a URDF the package ships, and valid for graspwatch itself.
  urdf=$(sed -n 's/^  urdf: //p' "$tmp/root/etc/graspwatch/graspwatch.yaml")
  check "the config's URDF $urdf is in the package" test -f "$tmp/root$urdf"
  sed "s|^  urdf: /|  urdf: $tmp/root/|" "$tmp/root/etc/graspwatch/graspwatch.yaml" > "$tmp/check.yaml"
  run=()
  if [ "$arch" != "$(dpkg --print-architecture)" ]; then
    case "$arch" in arm64) run=(qemu-aarch64-static -L "$sysroot") ;; armhf) run=(qemu-arm-static -L "$sysroot") ;; esac
  fi
  check "graspwatch config --file (the installed yaml)" "${run[@]}" "$tmp/root/usr/bin/graspwatch" config --file "$tmp/check.yaml"

  if command -v systemd-analyze >/dev/null; then
    check "systemd-analyze verify graspwatch.service" sh -c \
      "systemd-analyze verify '$tmp/root/usr/lib/systemd/system/graspwatch.service' 2>&1 | tee '$tmp/verify.log' | grep -v 'is not executable' | grep -q . && exit 1; exit 0"
    sed 's/^/    /' "$tmp/verify.log"
  else
    skipped "systemd-analyze verify graspwatch.service (systemd-analyze is not installed: Debian package systemd)"
  fi
  check "udev rules parse (strict line parser)" check_udev_rules "$tmp/root/usr/lib/udev/rules.d/70-graspwatch-sensors.rules"
  if command -v lintian >/dev/null; then
    echo "  lintian (informational):"; lintian --no-tag-display-limit "$deb" 2>&1 | sed 's/^/    /' || true
  fi
  rm -rf "$tmp"; trap - EXIT
done
echo "package: $pass passed, $fail failed, $skip skipped"
[ "$fail" -eq 0 ]
