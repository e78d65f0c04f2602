// graspwatch report (host/report_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/report_job.h"

namespace gw::cli {

void AddReportCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("report", "Replay a session and draw H, O, I, curvature, deformation and FSM (PNG)");
  auto o = std::make_shared<host::ReportJobOptions>();
  cmd->add_option("session", o->session, "TUM-style folder or FILE.gwrec")->required();
  cmd->add_option("--out,-o", o->out, "FILE.png (the replay CSV goes to FILE.csv, which must not exist unless --force)")->required();
  cmd->add_flag("--force", o->force, "replace an existing FILE.csv");
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)")->check(kNonEmptyPath);
  cmd->callback([o, &exit_code] { exit_code = host::ReportJob(*o); });
}

}  // namespace gw::cli
