// graspwatch bench (host/bench_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "cli/sim_command.h"
#include "host/bench_job.h"

namespace gw::cli {

void AddBenchCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("bench", "Time the pipeline per stage on a synthetic 640x480 sequence");
  auto o = std::make_shared<host::BenchJobOptions>();
  cmd->add_option("--frames", o->frames, "frames to process")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--distinct", o->distinct, "distinct frames rendered and cycled through")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)")->check(kNonEmptyPath);
  cmd->add_option("--object", o->sim.object, "sponge, brick, glass, insole, block or can")->capture_default_str()->check(ObjectKindCheck());
  cmd->add_option("--seed", o->sim.seed, "simulation seed")->capture_default_str();
  cmd->callback([o, &exit_code] { exit_code = host::BenchJob(*o); });
}

}  // namespace gw::cli
