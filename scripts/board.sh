#!/usr/bin/env bash
# The board test (issue #5): the cross-built graspwatch on an emulated arm64 board (Debian's
# arm64 kernel under qemu-system-aarch64, TCG) with real SocketCAN: vcan0, and three kvaser_pci
# controllers on one QEMU can-bus (the kernel's sja1000 driver): can0 the hand
# (`graspwatch handsim`, Allegro FINGER_POSE every 3 ms), can1 graspwatch (`graspwatch run`),
# can2 a third node (candump, and the foreign flood).
#
# Phases (elapsed seconds printed for each):
#   build    the `board` preset (build/aarch64, the cross tests' tree: graspwatch only)
#   host     build/host/bin/graspwatch (built with the host preset if missing; GW_HOST_GRASPWATCH)
#   image    board/emu/image.sh: kernel + initramfs from Debian arm64 packages (cached)
#   session  a simulated slip of the sponge (graspwatch sim), frames 90..159 (deformation,
#            contact lost, object fell), as a .gwrec; cached by the simulator's sources. The host's
#            `graspwatch replay` of it gives the expected events. And a 40-frame session with the
#            marker board (board/boards/sim_hand_back_4tags.yaml) for `graspwatch calibrate`.
#   boot     one boot runs every case (board/emu/board-test.sh): main, stale, link, flood, calibrate
#   check    board/emu/check.py: one line per check
# Ends with `board: N passed, M failed`; exit 0 only if none failed.
#
# Usage: scripts/board.sh [--icount [--config FILE]] [--keep]
#   --icount  instead: graspwatch bench inside the board under -icount shift=0,align=off
#             (1 guest ns = 1 instruction): aarch64 instructions per frame per stage (a figure)
#   --config  the bench's configuration (e.g. board/graspwatch-paper.yaml: supervoxels and the
#             tracker); default the built-in one
# Environment: GW_BOARD_CACHE (default /var/cache/graspwatch/board), GW_BOARD_JOBS (2),
#   GW_BOARD_SCALE (session slowed down this much: the emulated CPU is ~10x slower than the
#   real board's; 5), GW_BOARD_OUT (build/board-test).
set -uo pipefail
root=$(cd "$(dirname "$(realpath "$0")")/.." && pwd)
cd "$root"
mode=test
bench_config=""
while (($#)); do
  case $1 in
    --icount) mode=icount ;;
    --config)
      bench_config=${2:-}
      [ -f "$bench_config" ] || { echo "$0: --config: '$bench_config' is no file" >&2; exit 2; }
      shift ;;
    --keep) ;;
    *) echo "usage: $0 [--icount [--config FILE]]" >&2; exit 2 ;;
  esac
  shift
done
[ -z "$bench_config" ] || [ $mode = icount ] || { echo "$0: --config goes with --icount" >&2; exit 2; }
export GW_BOARD_CACHE=${GW_BOARD_CACHE:-/var/cache/graspwatch/board}
jobs=${GW_BOARD_JOBS:-2}
scale=${GW_BOARD_SCALE:-1}
out=${GW_BOARD_OUT:-$root/build/board-test}
t_all=$SECONDS
t_phase=$SECONDS
phase() { echo "board: phase $1: $((SECONDS - t_phase)) s"; t_phase=$SECONDS; }
die() { echo "board: $*" >&2; echo "board: 0 passed, 1 failed"; exit 1; }

for tool in qemu-system-aarch64 aarch64-linux-gnu-g++ cpio dpkg-deb apt-get python3; do
  command -v $tool > /dev/null || die "missing $tool (apt-get install --no-install-recommends qemu-system-arm g++-aarch64-linux-gnu cpio python3)"
done

# build
scripts/cross-sysroot.sh arm64 > /dev/null || die "cross-sysroot.sh arm64 failed"
source scripts/build-env.sh  # compiler cache (ccache)
if [ ! -f build/aarch64/build.ninja ]; then
  cmake --preset board "${gw_cmake_args[@]}" > build-board-configure.log 2>&1 || { cat build-board-configure.log; die "configure failed"; }
  rm -f build-board-configure.log
fi
cmake --build --preset board -j "$jobs" > /dev/null || { cmake --build --preset board -j 1 2>&1 | tail -30; die "build failed"; }
phase build

# host: the same sources built for the host (the expected events come from its replay)
if [ $mode = icount ]; then
  host_gw=/bin/true  # the bench needs no host side
elif [ -n "${GW_HOST_GRASPWATCH:-}" ]; then
  host_gw=$GW_HOST_GRASPWATCH
else
  host_gw=build/host/bin/graspwatch
  [ -f build/host/build.ninja ] || cmake --preset host > /dev/null || die "host configure failed"
  cmake --build --preset host -j "$jobs" --target graspwatch > /dev/null || die "host build failed"
fi
[ -x "$host_gw" ] || die "no host graspwatch at $host_gw"
phase host

# image
mapfile -t img < <(board/emu/image.sh build/aarch64/bin/graspwatch) || true
[ ${#img[@]} = 2 ] || die "image.sh failed"
kernel=${img[0]}; initrd=${img[1]}
phase image

rm -rf "$out"
mkdir -p "$out/share/out" "$out/data"
qemu_base=(qemu-system-aarch64 -M virt -cpu cortex-a53 -m 1G -nographic -no-reboot -nic none
           -kernel "$kernel" -initrd "$initrd" -append "console=ttyAMA0 panic=-1 quiet"
           -virtfs "local,path=$out/share,mount_tag=host,security_model=none,id=host")
boot() {  # boot LOG [qemu args...]: the guest's exit code (board-exit: N), 98 when none
  local log=$1; shift
  timeout 900 "${qemu_base[@]}" "$@" < /dev/null > "$log" 2>&1
  local rc
  rc=$(sed -n 's/^board-exit: \([0-9]*\).*/\1/p' "$log" | tail -1)
  echo "${rc:-98}"
}

if [ $mode = icount ]; then
  cp board/emu/board-test.sh "$out/share/run.sh"
  mkdir -p "$out/share/boardshare"
  cp -r board/graspwatch.yaml board/hands "$out/share/boardshare/"
  bench_args="--frames 30 --distinct 5"
  if [ -n "$bench_config" ]; then
    cp "$bench_config" "$out/share/boardshare/bench.yaml"
    bench_args+=" -c /mnt/host/boardshare/bench.yaml"
  fi
  cat > "$out/share/params.sh" <<EOF
CASES=bench
SHARE_PATH=$root/board
BENCH_ARGS="$bench_args"
EOF
  rc=$(boot "$out/console.log" -icount shift=0,align=off)
  phase boot
  echo "board: graspwatch bench on the emulated Cortex-A53 under -icount shift=0 (1 ns = 1 aarch64 instruction):"
  sed 's/^/  /' "$out/share/out/bench.txt"
  if [ "$rc" = 0 ] && [ "$(cat "$out/share/out/bench_rc" 2>/dev/null)" = 0 ]; then
    echo "board: 1 passed, 0 failed"; exit 0
  fi
  tail -20 "$out/console.log"
  echo "board: 0 passed, 1 failed"; exit 1
fi

# session: frames 90..159 of a simulated sponge slip, cached by what renders it. The first 20
# frames (the detector's calibration, R = 20) come before the first contact (frame 113 of the
# slip): from 100 the fingertip indentation's deformed event came on the board's last
# calibration frame (its first frame is stale: no joints yet) but the host's first detection
# frame, and the events' histogram levels differed (0 vs 0.09).
key=$( { echo "sponge slip 170 90 70 v1; calib sponge 40 v1"; find sim/ board/hands board/boards board/graspwatch.yaml host/simulate_session.cpp \
          host/sim_source.cpp drivers/recording -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.urdf' \
          -o -name '*.yaml' \) -print0 | LC_ALL=C sort -z | xargs -0 sha256sum; } | sha256sum | cut -c1-16)
sess=$GW_BOARD_CACHE/session-$key
if [ ! -s "$sess/session.gwrec" ] || [ ! -s "$sess/calib.gwrec" ]; then
  rm -rf "$sess.new"
  mkdir -p "$sess.new"
  "$host_gw" sim --out "$sess.new/full" --object sponge --kind slip --frames 170 --no-rgb -q || die "sim failed"
  board/emu/trim-session.sh "$sess.new/full" "$sess.new/slice" 90 70 || die "trim failed"
  "$host_gw" convert -q "$sess.new/slice" "$sess.new/session.gwrec" || die "convert failed"
  "$host_gw" sim --out "$sess.new/calib.gwrec" --object sponge --frames 40 \
    --board board/boards/sim_hand_back_4tags.yaml -q || die "sim --board failed"
  rm -rf "$sess.new/full" "$sess"
  mv "$sess.new" "$sess"
  ls -1dt "$GW_BOARD_CACHE"/session-* | tail -n +3 | xargs -r rm -rf
fi
"$host_gw" replay "$sess/session.gwrec" --events "$out/host_events.txt" -q || die "host replay failed"
"$host_gw" calibrate "$sess/calib.gwrec" --frames 10 > "$out/host_calibrate.txt" 2>&1 || die "host calibrate failed"
phase session

cp board/emu/board-test.sh "$out/share/run.sh"
cat > "$out/share/params.sh" <<EOF
CASES="${GW_BOARD_CASES:-main stale link flood calibrate}"
SESSION=session.gwrec
SCALE=$scale
LEAD=12
FAULT_FRAMES=60
STOP_S=0.5
DOWN_AT_S=1.0
DOWN_FOR_S=0.3
EOF
rc=$(boot "$out/console.log" -icount shift=0,align=off \
     -virtfs "local,path=$sess,mount_tag=data,security_model=none,id=data,readonly=on" \
     -object can-bus,id=canbus0 -device kvaser_pci,canbus=canbus0 -device kvaser_pci,canbus=canbus0 \
     -device kvaser_pci,canbus=canbus0)
grep '^guest:' "$out/console.log" | sed 's/^/  /'
phase boot

python3 board/emu/check.py --out "$out/share/out" --expected "$out/host_events.txt" --guest-rc "$rc" \
  --monitor "$host_gw" --host-calibrate "$out/host_calibrate.txt" --scale "$scale" --cases "${GW_BOARD_CASES:-main stale link flood calibrate}" > "$out/checks.txt" 2>&1 ||
  echo "FAIL check.py: exit $?" >> "$out/checks.txt"
cat "$out/checks.txt"
[ "$rc" = 0 ] || { echo "board: the guest's console ($out/console.log) ends:"; tail -25 "$out/console.log" | sed 's/^/  /'; }
phase check
passed=$(grep -c '^PASS ' "$out/checks.txt")
failed=$(grep -c '^FAIL ' "$out/checks.txt")
[ $((passed + failed)) -gt 0 ] || failed=1
echo "board: total $((SECONDS - t_all)) s"
echo "board: $passed passed, $failed failed"
[ "$failed" = 0 ]
