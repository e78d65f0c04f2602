// graspwatch: the one executable. Subcommands live in *_command.cpp next to this file.
#include <cstdio>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"graspwatch: visual grasp supervision at the edge (Mateo, Gil, Torres 2016)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", GW_VERSION);
  int exit_code = 0;
  gw::cli::AddDemoCommand(app, exit_code);
  gw::cli::AddBenchCommand(app, exit_code);
  gw::cli::AddConfigCommand(app, exit_code);
  gw::cli::AddSimCommand(app, exit_code);
  gw::cli::AddReplayCommand(app, exit_code);
  gw::cli::AddEvaluateCommand(app, exit_code);
  gw::cli::AddReportCommand(app, exit_code);
  gw::cli::AddConvertCommand(app, exit_code);
  gw::cli::AddRunCommand(app, exit_code);
  gw::cli::AddMonitorCommand(app, exit_code);
  gw::cli::AddServiceCommand(app, exit_code);
  gw::cli::AddHandsimCommand(app, exit_code);
  gw::cli::AddSensorsCommand(app, exit_code);
  gw::cli::AddRecordCommand(app, exit_code);
  gw::cli::AddCalibrateCommand(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Prints the help or version (exit 0) or the parser's message; a usage error is kUsageExit,
    // not CLI11's own codes (104..109 and others).
    return app.exit(e) == 0 ? 0 : gw::cli::kUsageExit;
  }
  return exit_code;
}
