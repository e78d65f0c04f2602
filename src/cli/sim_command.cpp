// graspwatch sim: renders a simulated grasp session (sim/) and writes it as a TUM-style
// folder, or as a .gwrec recording when --out ends in .gwrec.
#include <algorithm>
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "cli/sim_command.h"
#include "host/simulate_session.h"

namespace gw::cli {
namespace {

struct SimCommandOptions {
  std::string out;
  host::SimOptions sim;
  bool no_noise = false;
  bool no_rgb = false;
  bool quiet = false;
};

}  // namespace

namespace {

int Run(const SimCommandOptions& o) {
  host::SimOptions so = o.sim;
  so.noise = !o.no_noise;
  host::SimSummary sum;
  Status s = host::SimulateSession(so, o.out, !o.no_rgb, o.quiet, &sum);
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch sim: %s\n", s.message());
    return 2;
  }
  if (!o.quiet)
    std::printf("graspwatch sim: wrote %s: %s %s variant %d seed %u, %d frames; motion from %d, contact %d, "
                "deformed (>= 3 mm) from %d\n",
                o.out.c_str(), so.object.c_str(), so.kind.c_str(), so.grasp, so.seed, sum.frames, sum.onset,
                sum.first_contact, sum.deformed);
  return 0;
}

}  // namespace

void AddSimOptions(CLI::App* cmd, host::SimOptions& sim) {
  cmd->add_option("--object", sim.object, "sponge, brick, glass or insole")->capture_default_str()->check(CLI::IsMember({"sponge", "brick", "glass", "insole"}));
  cmd->add_option("--kind", sim.kind, "grasp, slip or no_contact")->capture_default_str()->check(CLI::IsMember({"grasp", "slip", "no_contact"}));
  cmd->add_option("--grasp", sim.grasp, "grasp (pose) variant 0..2")->capture_default_str()->check(CLI::Range(0, 2));
  cmd->add_option("--frames", sim.frames, "frames at 30 Hz")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", sim.seed, "noise seed")->capture_default_str();
}

void AddSimCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("sim", "Render a simulated grasp session to a TUM-style folder or a .gwrec file");
  auto o = std::make_shared<SimCommandOptions>();
  cmd->add_option("--out,-o", o->out, "output folder (new or empty), or FILE.gwrec")->required();
  AddSimOptions(cmd, o->sim);
  cmd->add_flag("--no-noise", o->no_noise, "ideal depth (no Kinect noise)");
  cmd->add_flag("--no-rgb", o->no_rgb, "depth only");
  cmd->add_flag("--quiet,-q", o->quiet, "no progress or summary");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace gw::cli
