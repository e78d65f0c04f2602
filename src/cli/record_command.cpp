// graspwatch record (host/record_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/record_job.h"

namespace gw::cli {

void AddRecordCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("record", "Record an OpenNI2 sensor, .oni file or session to FILE.oni or a session");
  auto a = std::make_shared<host::RecordJobOptions>();
  cmd->add_option("--out,-o", a->out, "FILE.oni, FILE.gwrec (an existing file only with --force) or a new folder")->required();
  cmd->add_flag("--force", a->force, "replace an existing FILE.oni or FILE.gwrec");
  cmd->add_option("--source,-s", a->source, "OpenNI2 URI, FILE.oni, or a session (folder / .gwrec); default: first device");
  cmd->add_option("--frames,-n", a->frames, "frames to record (default: all of a file or session)");
  cmd->add_option("--depth-unit", a->depth_unit, "mm (DEPTH_1_MM) or 100um (DEPTH_100_UM)")
      ->check(CLI::IsMember({"mm", "100um"}));
  cmd->add_flag("--quiet,-q", a->quiet, "no progress");
  cmd->callback([a, &exit_code] { exit_code = host::RecordJob(*a); });
}

}  // namespace gw::cli
