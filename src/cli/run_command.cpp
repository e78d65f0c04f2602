// graspwatch run: the board's main job (host/run_job.h): the command line parsed into the
// run's wiring, nothing else.
#include <memory>

#include "cli/commands.h"
#include "cli/sim_command.h"
#include "host/run_job.h"

namespace gw::cli {

void AddRunCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "The board's run loop: joints in over CAN, events and status out over CAN");
  auto o = std::make_shared<host::RunJobOptions>();
  cmd->add_option("--can", o->can, "SocketCAN interface (e.g. can0): joints in, frames out, real time");
  cmd->add_option("--can-log", o->can_log, "candump log as the bus input (joints), on the source's time line");
  cmd->add_option("--tx-log", o->tx_log, "write the module's output frames as a candump -l log");
  cmd->add_option("--session", o->session, "frames from a recorded session (folder or .gwrec)");
  cmd->add_flag("--sim", o->sim, "frames from the simulator (the default)");
  cmd->add_option("--sensor", o->sensor, "frames from an OpenNI2 sensor: device URI (graspwatch sensors lists them), "
                                         "FILE.oni, or 'first' (the first device)");
  AddSimOptions(cmd, o->sim_opt);
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)")->check(kNonEmptyPath);
  cmd->add_option("--joint-frames", o->joints, "joint input: generic (GW_JOINTS) or allegro (FINGER_POSE)")
      ->capture_default_str()
      ->check(CLI::IsMember({"generic", "allegro"}));
  cmd->add_option("--stale-ms", o->stale_ms, "joint samples older than this are stale")->capture_default_str();
  cmd->add_option("--time-scale", o->time_scale,
                  "with --session on --can: play the session this many times slower than recorded (a board slower "
                  "than the camera, e.g. emulated); the joints' stale rule stays in real time")
      ->capture_default_str();
  cmd->add_option("--board", o->board,
                  "marker board of the drift check (calibration.check_hz; default: the session's board.yaml)")
      ->check(kNonEmptyPath);
  cmd->add_option("--tx-capacity", o->tx_capacity, "TX queue capacity, frames")->capture_default_str()->check(CLI::Range(1, 4096));
  cmd->add_flag("--realtime", o->realtime, "pace the simulated sensor and bus by the real clock");
  cmd->add_flag("--no-service", o->no_service, "do not answer service requests (0x7A0)");
  cmd->add_flag("--print-frames", o->print_frames, "print every output frame as a candump line");
  cmd->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  cmd->callback([o, cmd, &exit_code] {
    // --frames (from the simulator's options) also limits a session, when given.
    o->frames = cmd->count("--frames") > 0 ? o->sim_opt.frames : 0;
    exit_code = host::RunJob(*o);
  });
}

}  // namespace gw::cli
