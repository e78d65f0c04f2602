// graspwatch calibrate (host/calibrate_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/calibrate_job.h"

namespace gw::cli {

void AddCalibrateCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "calibrate", "Measure camera_T_base with the marker board on the hand base (a session or a sensor)");
  auto o = std::make_shared<host::CalibrateJobOptions>();
  cmd->add_option("session", o->session, "TUM-style folder or FILE.gwrec (its board.yaml is the default board)");
  auto* sensor = cmd->add_option("--sensor", o->sensor,
                                 "OpenNI2 device URI instead of a session (\"\" the first device; graspwatch://PATH a "
                                 "session served as a device)");
  cmd->add_option("--board", o->board, "board.yaml (default: the session's own board.yaml)")->check(kNonEmptyPath);
  cmd->add_option("--frames", o->frames, "frames averaged")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--write", o->write,
                  "replace camera_T_base in this rig.yaml or graspwatch.yaml (atomically; comments and other keys "
                  "kept; the previous file kept as FILE.bak)")
      ->check(kNonEmptyPath);
  cmd->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  cmd->callback([o, sensor, &exit_code] {
    o->use_sensor = sensor->count() > 0;
    exit_code = host::CalibrateJob(*o);
  });
}

}  // namespace gw::cli
