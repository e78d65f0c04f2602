// graspwatch monitor: the bus monitor (host/monitor_job.h); the command line parsed into its
// options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/monitor_job.h"

namespace gw::cli {

void AddMonitorCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("monitor", "Decode graspwatch CAN traffic (live SocketCAN or a candump log), check it");
  auto o = std::make_shared<host::MonitorJobOptions>();
  cmd->add_option("log", o->log, "candump -l log to read (instead of --can)");
  cmd->add_option("--can", o->iface, "SocketCAN interface to listen on, e.g. can0 (until Ctrl-C)");
  cmd->add_flag("--fd", o->fd, "receive CAN FD frames too (with --can)");
  cmd->add_option("--hand-id", o->hand_id, "Allegro hand id 0..3 whose FINGER_POSE frames to decode (default 0)");
  cmd->add_option("--joints", o->joints, "generic joint count of GW_JOINTS samples (0 = none expected)");
  cmd->add_flag("--quiet,-q", o->quiet, "print only the summary");
  cmd->callback([o, &exit_code] { exit_code = host::MonitorJob(*o); });
}

}  // namespace gw::cli
