#pragma once
/// \file
/// graspwatch handsim: the Allegro Hand v4 on a real SocketCAN bus, for the emulated board
/// (issue #5, scripts/board.sh). Streams FINGER_POSE frames (protocol/allegro_frames.h) as the
/// hand does: every --period-ms (3 ms), all four fingers, from a recorded session's joints.
///
/// Time line: session frame k (timestamp ts_k) is "now" from T0 + scale * (ts_k - ts_0) -
/// lead; each period the pose of the frame that is now is sent. T0 is when the module's first
/// heartbeat (GW_STATUS) is seen on the bus (--sync, the default: `graspwatch run --session`
/// plays frame 0 at the time of its first heartbeat), until then frame 0's pose is streamed, so
/// the module has fresh joints from its first frame on. --lead-ms makes the pose of frame k
/// arrive a little before the module takes frame k (a sample, 3 ms, plus the bus and the sync's
/// jitter), as a hand's joint readings precede the camera image they go with.
/// Faults: --stop-after-s stops the stream (the joints go stale), --tail-s keeps the last pose
/// going after the session's end.
/// Send: a frame the kernel refuses (ENOBUFS: the interface queue is full; ENETDOWN) is retried
/// until the next period is due, then counted as dropped; a period that starts later than one
/// period late is counted as late (a missed period).
/// Ends with one line of key=value counters on stdout (scripts/board.sh reads it).

#include <string>

namespace gw::host {

struct HandsimJobOptions {
  std::string can;
  std::string session;
  double period_ms = 3.0;
  int hand_id = 0;
  double lead_ms = 10.0;
  double time_scale = 1.0;
  bool no_sync = false;
  double sync_timeout_s = 120.0;
  double stop_after_s = -1.0;
  double tail_s = 1.0;
  bool realtime_priority = false;
  bool quiet = false;
};

/// Streams the session's poses until its end plus tail_s (or stop_after_s); the closing
/// counters line on stdout. Returns 0, or 2 when a setup step fails (the message on stderr).
int HandsimJob(const HandsimJobOptions& o);

}  // namespace gw::host
