# The board test's guest side (scripts/board.sh puts it on the 9p share as run.sh; board/emu/init
# runs it). busybox sh. Settings come from /mnt/host/params.sh; every case writes its bus log
# (candump -L), the programs' output and exit codes to /mnt/host/out/, which the host checks
# (board/emu/check.py).
#   main   handsim on can0 -> graspwatch run on can1 (kvaser_pci: the sja1000 driver), candump on can2
#   stale  on vcan0: the hand stops streaming after STOP_S; the module must flag it, send no events
#   link   as main, can1 goes down for DOWN_FOR_S and comes back; marker frames 7EE#01 / 7EE#02
#   flood  as main with a foreign node (can2) flooding the bus (cangen, no gap)
#   calibrate  graspwatch calibrate on the session with the marker board (libapriltag on arm64)
#   bench  graspwatch bench (under -icount: nanoseconds = instructions)
. /mnt/host/params.sh
OUT=/mnt/host/out
IP=/usr/bin/ip
up() { cut -d' ' -f1 /proc/uptime; }
mark() { echo "guest: $(up) s: $*"; }
mkdir -p $OUT /mnt/data

if [ "$CASES" = bench ]; then
  mark "bench $BENCH_ARGS"
  # The simulator looks for the hand models where graspwatch was built from.
  mkdir -p "${SHARE_PATH%/*}" && ln -s /mnt/host/boardshare "$SHARE_PATH"
  GRASPWATCH_SHARE=/mnt/host/boardshare graspwatch bench $BENCH_ARGS > $OUT/bench.txt 2>&1
  echo $? > $OUT/bench_rc
  cat $OUT/bench.txt
  exit 0
fi

mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,ro data /mnt/data || exit 10
cp /mnt/data/$SESSION /tmp/session.gwrec || exit 11
S=/tmp/session.gwrec
mark "session copied"
$IP link add dev vcan0 type vcan && $IP link set vcan0 up || exit 12
for i in 0 1 2; do
  $IP link set can$i type can bitrate 1000000 restart-ms 100 && $IP link set can$i up || exit 12
done
mark "links up: vcan0, can0..can2 at 1 Mbit/s"

RUN="graspwatch run --session $S --joint-frames allegro --time-scale $SCALE"
HAND="graspwatch handsim --session $S --time-scale $SCALE --lead-ms $LEAD --rt -q"
# Hand frames (0x080..0x08F), ours (0x040/0x041, 0x400), the link markers (0x7EE); not the flood.
FILTER=080:7F0,040:7FE,400:7FF,7EE:7FF

finish() {  # case: copy the logs to the share
  for f in /tmp/$1_*; do cp "$f" $OUT/; done
  mark "$1 done"
}

case_main() {
  candump -L can2,$FILTER > /tmp/main_bus.log & d=$!
  $HAND --can can0 > /tmp/main_hand.txt 2>&1 & h=$!
  timeout 300 $RUN --can can1 > /tmp/main_run.txt 2>&1; echo $? > /tmp/main_rc
  wait $h; echo $? > /tmp/main_hand_rc
  sleep 0.1; kill $d; wait $d
  finish main
}

case_stale() {
  candump -L vcan0 > /tmp/stale_bus.log & d=$!
  $HAND --can vcan0 --stop-after-s $STOP_S > /tmp/stale_hand.txt 2>&1 & h=$!
  timeout 300 $RUN --can vcan0 --frames $FAULT_FRAMES > /tmp/stale_run.txt 2>&1; echo $? > /tmp/stale_rc
  wait $h; echo $? > /tmp/stale_hand_rc
  sleep 0.1; kill $d; wait $d
  finish stale
}

case_link() {
  candump -L can2,$FILTER > /tmp/link_bus.log & d=$!
  $HAND --can can0 > /tmp/link_hand.txt 2>&1 & h=$!
  timeout 300 $RUN --can can1 --frames $FAULT_FRAMES > /tmp/link_run.txt 2>&1 &
  r=$!
  sleep $DOWN_AT_S
  cansend can2 7EE#01; $IP link set can1 down; mark "can1 down"
  sleep $DOWN_FOR_S
  $IP link set can1 up; cansend can2 7EE#02; mark "can1 up"
  $IP -s link show can1 > /tmp/link_ip_after_up.txt 2>&1
  wait $r; echo $? > /tmp/link_rc
  $IP -s -details link show can1 > /tmp/link_ip_end.txt 2>&1
  wait $h; echo $? > /tmp/link_hand_rc
  sleep 0.1; kill $d; wait $d
  finish link
}

case_flood() {
  candump -L can2,$FILTER > /tmp/flood_bus.log & d=$!
  # 8 frames every millisecond: a 1 Mbit/s bus is full at ~8000 8-byte frames/s.
  cangen can2 -g 1 -c 8 -i -x -I 5A5 -L 8 -D r & g=$!
  sleep 0.3
  $HAND --can can0 > /tmp/flood_hand.txt 2>&1 & h=$!
  timeout 300 $RUN --can can1 > /tmp/flood_run.txt 2>&1; echo $? > /tmp/flood_rc
  wait $h; echo $? > /tmp/flood_hand_rc
  kill $g; wait $g
  sleep 0.1; kill $d; wait $d
  finish flood
}

case_calibrate() {
  graspwatch calibrate /mnt/data/calib.gwrec --frames 10 > /tmp/calibrate_out.txt 2>&1; echo $? > /tmp/calibrate_rc
  finish calibrate
}

for c in $CASES; do
  mark "case $c"
  case_$c
done
exit 0
