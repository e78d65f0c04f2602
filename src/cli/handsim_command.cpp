// graspwatch handsim: the simulated Allegro hand on SocketCAN (host/handsim_job.h); the command
// line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/handsim_job.h"

namespace gw::cli {

void AddHandsimCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "handsim", "Simulated Allegro hand: FINGER_POSE frames every 3 ms from a session's joints on a SocketCAN bus");
  auto o = std::make_shared<host::HandsimJobOptions>();
  cmd->add_option("--can", o->can, "SocketCAN interface (e.g. can0)")->required();
  cmd->add_option("--session", o->session, "the recorded session (folder or .gwrec) whose joints to stream")->required();
  cmd->add_option("--period-ms", o->period_ms, "send period (the Allegro hand: 3 ms)")->capture_default_str();
  cmd->add_option("--hand-id", o->hand_id, "Allegro hand id 0..3")->capture_default_str()->check(CLI::Range(0, 3));
  cmd->add_option("--lead-ms", o->lead_ms, "send frame k's pose this much before frame k is due")->capture_default_str();
  cmd->add_option("--time-scale", o->time_scale, "session time runs this many times slower (as run --time-scale)")
      ->capture_default_str();
  cmd->add_flag("--no-sync", o->no_sync, "start the session's time line at once, not at the first heartbeat");
  cmd->add_option("--sync-timeout-s", o->sync_timeout_s, "give up when no heartbeat comes within this")->capture_default_str();
  cmd->add_option("--stop-after-s", o->stop_after_s, "stop streaming this long after the time origin (joints go stale)");
  cmd->add_option("--tail-s", o->tail_s, "keep sending the last pose this long after the session's end")->capture_default_str();
  cmd->add_flag("--rt", o->realtime_priority, "run with SCHED_FIFO priority 50 (as a hand's driver would)");
  cmd->add_flag("--quiet,-q", o->quiet, "only the closing counters line");
  cmd->callback([o, &exit_code] { exit_code = host::HandsimJob(*o); });
}

}  // namespace gw::cli
