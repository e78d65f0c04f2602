// graspwatch sim: renders a simulated grasp session (sim/) and writes it as a TUM-style
// folder, or as a .gwrec recording when --out ends in .gwrec.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/sim_command.h"
#include "host/simulate_session.h"

namespace gw::cli {
namespace {

struct SimCommandOptions {
  std::string out;
  bool force = false;
  host::SimOptions sim;
  bool no_noise = false;
  bool no_rgb = false;
  bool quiet = false;
  bool plan_only = false;
  std::string board;
};

}  // namespace

namespace {

int Run(const SimCommandOptions& o) {
  host::SimOptions so = o.sim;
  so.noise = !o.no_noise;
  host::SimSummary sum;
  if (!o.plan_only && o.out.empty()) {
    std::fprintf(stderr, "graspwatch sim: --out is required (or --plan-only)\n");
    return 2;
  }
  Status s = o.plan_only ? host::PlanSession(so, &sum) : host::SimulateSession(so, o.out, !o.no_rgb, o.quiet, &sum, o.force, o.board);
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch sim: %s\n", s.message());
    return 2;
  }
  if (!o.quiet)
    std::printf("graspwatch sim: %s %s: %s %s variant %d seed %u, %s hand, %d frames; motion from %d, contact %d, "
                "deformed (>= 3 mm) from %d\n",
                o.plan_only ? "planned" : "wrote", o.plan_only ? "(nothing written)" : o.out.c_str(), so.object.c_str(),
                so.kind.c_str(), so.grasp, so.seed, so.hand.c_str(), sum.frames, sum.onset, sum.first_contact,
                sum.deformed);
  return 0;
}

}  // namespace

namespace {

// A CLI11 check from one of the simulator's parsers: the parser's own message on a bad name.
template <typename Parse>
CLI::Validator ParserCheck(const char* what, Parse parse) {
  return CLI::Validator(
      [parse](std::string& name) -> std::string {
        auto r = parse(name);
        return r.ok() ? std::string() : std::string(r.status().message());
      },
      what);
}

}  // namespace

CLI::Validator ObjectKindCheck() { return ParserCheck("OBJECT", sim::ParseObjectKind); }
CLI::Validator SequenceKindCheck() { return ParserCheck("KIND", sim::ParseSequenceKind); }
CLI::Validator HandKindCheck() { return ParserCheck("HAND", sim::ParseHandKind); }

void AddSimOptions(CLI::App* cmd, host::SimOptions& sim) {
  cmd->add_option("--object", sim.object, "sponge, brick, glass, insole, or the rigid controls block and can")
      ->capture_default_str()
      ->check(ObjectKindCheck());
  cmd->add_option("--kind", sim.kind, "grasp, slip or no_contact")->capture_default_str()->check(SequenceKindCheck());
  cmd->add_option("--grasp", sim.grasp, "grasp (pose) variant 0..2")->capture_default_str()->check(CLI::Range(0, 2));
  cmd->add_option("--frames", sim.frames, "frames at 30 Hz")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", sim.seed, "noise seed")->capture_default_str();
  cmd->add_option("--hand", sim.hand, "simulated hand (allegro, shadow, ...: the names sim/hand_animator.h parses)")
      ->capture_default_str()
      ->check(HandKindCheck());
  cmd->add_option("--camera-distance", sim.camera_distance, "camera to the object's centre, m")
      ->capture_default_str()
      ->check(CLI::Range(0.5f, 1.5f));
  cmd->add_option("--camera-elevation", sim.camera_elevation_deg, "view direction below the horizontal, degrees")
      ->capture_default_str()
      ->check(CLI::Range(20.0f, 70.0f));
  cmd->add_option("--camera-azimuth", sim.camera_azimuth_deg, "camera turned about the vertical, degrees")
      ->capture_default_str()
      ->check(CLI::Range(-3600.0f, 3600.0f));
  cmd->add_option("--focal", sim.focal, "focal length fx = fy at 640x480, px")
      ->capture_default_str()
      ->check(CLI::Range(500.0f, 600.0f));
  cmd->add_option_function<std::vector<float>>(
         "--principal-offset",
         [&sim](const std::vector<float>& v) {
           sim.principal_offset_u = v[0];
           sim.principal_offset_v = v[1];
         },
         "DU DV: principal point minus the image centre at 640x480, px (default 0 0)")
      ->expected(2)
      ->check(CLI::Range(-40.0f, 40.0f));
  cmd->add_option("--size-scale", sim.size_scale, "object dimensions times this")
      ->capture_default_str()
      ->check(CLI::Range(0.7f, 1.3f));
  cmd->add_option("--stiffness", sim.stiffness, "times the object's fingertip indentation limit (rigid objects stay 0)")
      ->capture_default_str()
      ->check(CLI::Range(0.25f, 2.0f));
}

void AddSimCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("sim", "Render a simulated grasp session to a TUM-style folder or a .gwrec file");
  auto o = std::make_shared<SimCommandOptions>();
  cmd->add_option("--out,-o", o->out, "output folder (new or empty), or FILE.gwrec (an existing one only with --force)");
  cmd->add_flag("--force", o->force, "replace an existing FILE.gwrec");
  AddSimOptions(cmd, o->sim);
  cmd->add_option("--board", o->board,
                  "board.yaml: draw the marker board on the hand base (its MA_T_FA) and store the file in the "
                  "session (the truth is the session's camera_T_base)")
      ->check(kNonEmptyPath);
  cmd->add_flag("--no-noise", o->no_noise, "ideal depth (no Kinect noise)");
  cmd->add_flag("--no-rgb", o->no_rgb, "depth only");
  cmd->add_flag("--quiet,-q", o->quiet, "no progress or summary");
  cmd->add_flag("--plan-only", o->plan_only,
                "plan the sequence (hand placement, finger stops, truth, the view check) and print the summary; "
                "render and write nothing (exit 2 if it cannot be staged)");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace gw::cli
