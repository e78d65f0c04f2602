// graspwatch demo (host/demo_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "cli/sim_command.h"
#include "host/demo_job.h"

namespace gw::cli {

void AddDemoCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("demo", "Simulated sensor and hand: a grasp supervised end to end");
  auto o = std::make_shared<host::DemoJobOptions>();
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)")->check(kNonEmptyPath);
  AddSimOptions(cmd, o->sim);  // the simulator's options, as graspwatch sim and run
  cmd->add_flag("--quiet", o->quiet, "events and the summary only");
  cmd->add_flag("--verbose,-v", o->verbose, "one line of measurements per frame");
  cmd->callback([o, &exit_code] { exit_code = host::DemoJob(*o); });
}

}  // namespace gw::cli
