// graspwatch demo (host/demo_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "cli/sim_command.h"
#include "host/demo_job.h"

namespace gw::cli {

void AddDemoCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("demo", "Simulated sensor and hand: a grasp supervised end to end");
  auto o = std::make_shared<host::DemoJobOptions>();
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)");
  cmd->add_option("--object", o->sim.object, "sponge, brick, glass, insole, block or can")->capture_default_str()->check(ObjectKindCheck());
  cmd->add_option("--kind", o->sim.kind, "grasp, slip or no_contact")->capture_default_str()->check(SequenceKindCheck());
  cmd->add_option("--grasp", o->sim.grasp, "grasp variant 0..2")->capture_default_str()->check(CLI::Range(0, 2));
  cmd->add_option("--frames", o->sim.frames, "frames")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->sim.seed, "simulation seed")->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "events and the summary only");
  cmd->add_flag("--verbose,-v", o->verbose, "one line of measurements per frame");
  cmd->callback([o, &exit_code] { exit_code = host::DemoJob(*o); });
}

}  // namespace gw::cli
