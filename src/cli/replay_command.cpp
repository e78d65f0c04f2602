// graspwatch replay (host/replay_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/replay_job.h"

namespace gw::cli {

void AddReplayCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("replay", "Run the pipeline on a recorded session (folder or .gwrec)");
  auto o = std::make_shared<host::ReplayJobOptions>();
  cmd->add_option("session", o->session, "TUM-style folder or FILE.gwrec")->required();
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)")->check(kNonEmptyPath);
  cmd->add_option("--csv", o->csv, "write one CSV row per frame (columns: see README)");
  cmd->add_option("--events", o->events, "write the event lines to this file");
  cmd->add_option("--candump", o->candump,
                  "write the CAN frames the replay would send (GW_MEASUREMENT per frame, GW_EVENT per event; "
                  "protocol/graspwatch.dbc) as a candump -l log");
  cmd->add_option("--joints", o->joints, "joint source: csv (joints.csv) or can (the session's can.log)")
      ->capture_default_str()
      ->check(CLI::IsMember({"csv", "can"}));
  cmd->add_option("--joint-frames", o->joint_frames, "with --joints can: generic (GW_JOINTS) or allegro (FINGER_POSE)")
      ->capture_default_str()
      ->check(CLI::IsMember({"generic", "allegro"}));
  cmd->add_option("--stale-ms", o->stale_ms, "with --joints can: frames whose joint sample is older are not processed")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  cmd->callback([o, &exit_code] { exit_code = host::ReplayJob(*o); });
}

}  // namespace gw::cli
