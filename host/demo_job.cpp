#include "host/demo_job.h"

#include <cstdio>
#include <string>

#include "host/sim_source.h"

namespace gw::host {
namespace {


}  // namespace

int DemoJob(const DemoJobOptions& o) {
  Result<DeploymentConfig> base = host::LoadDeployment(o.config);
  if (!base.ok()) {
    std::fprintf(stderr, "graspwatch demo: %s\n", base.status().message());
    return 2;
  }
  sim::SequenceGenerator gen;
  DeploymentConfig cfg;
  Status s = host::MakeSimulation(o.sim, *base, gen, cfg);
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch demo: simulation: %s\n", s.message());
    return 2;
  }
  Result<std::unique_ptr<host::PipelineHost>> host = host::PipelineHost::Create(cfg);
  if (!host.ok()) {
    std::fprintf(stderr, "graspwatch demo: %s\n", host.status().message());
    return 2;
  }
  Pipeline& pipeline = (*host)->pipeline();
  std::printf("graspwatch demo: simulated Kinect v1 + %s hand, %s, %s variant %d, %d frames at 30 Hz\n",
              o.sim.hand.c_str(), o.sim.object.c_str(), o.sim.kind.c_str(), o.sim.grasp, gen.frames());
  std::printf("  hand motion starts at frame %d, first contact at %d, deformation (>= 3 mm) from %d\n",
              gen.spec().onset_frame, gen.first_contact_frame(), gen.deformed_frame());
  sim::SequenceFrame fr;
  FrameOutput out;
  int tp = 0, tn = 0, fp = 0, fn = 0;
  double total_ms = 0;
  FsmState last = FsmState::kUndeformed;
  for (int i = 0; i < gen.frames(); ++i) {
    s = gen.Render(i, fr);
    if (!s.ok()) {
      std::fprintf(stderr, "graspwatch demo: render frame %d: %s\n", i, s.message());
      return 2;
    }
    s = pipeline.Process(FrameInput{static_cast<std::uint32_t>(i), fr.image.depth, fr.image.rgb, fr.joints}, out);
    if (!s.ok()) {
      std::fprintf(stderr, "graspwatch demo: frame %d: %s\n", i, s.message());
      return 1;
    }
    total_ms += static_cast<double>(out.total_ns) * 1e-6;
    const FrameMeasurements& m = out.measurements;
    if (!o.quiet && m.fsm != last) {
      std::printf("frame %3d  t=%5.2fs  fsm %s -> %s  (level %.3f, threshold %.3f)\n", i, i / 30.0,
                  FsmStateName(last), FsmStateName(m.fsm), out.detector.level, out.detector.threshold);
    }
    if (o.verbose) {
      std::printf("  %3d crop %5u hand %5u vox %5u table -%5u obj %5u curv %5u H %.2e O %.2e I %.2e "
                  "cmean %.4f level %.3f thr %.3f %s%s\n",
                  i, out.counts.crop, out.counts.hand_marked, out.counts.voxels, out.counts.table_removed,
                  out.counts.object, out.counts.curvature_valid, m.hand_volume, m.object_volume,
                  m.intersection_volume, out.curvature_mean, out.detector.level, out.detector.threshold,
                  gen.truth(i).deformed ? "D" : "-", out.stage_status.ok() ? "" : out.stage_status.message());
    }
    last = m.fsm;
    for (const GraspEvent& e : out.events) {
      std::printf("frame %3d  t=%5.2fs  EVENT %-13s deformation %.3f  intersection I/O %.3f\n", i, i / 30.0,
                  EventKindName(e.kind), e.deformation_level, e.intersection_level);
    }
    const bool predicted = m.fsm == FsmState::kDeformed;
    const bool truth = gen.truth(i).deformed;
    tp += predicted && truth;
    tn += !predicted && !truth;
    fp += predicted && !truth;
    fn += !predicted && truth;
  }
  const double sens = tp + fn ? static_cast<double>(tp) / (tp + fn) : 1.0;
  const double spec = tn + fp ? static_cast<double>(tn) / (tn + fp) : 1.0;
  const double acc = static_cast<double>(tp + tn) / gen.frames();
  std::printf("per-frame vs truth 'deformed': sensitivity %.3f  specificity %.3f  accuracy %.3f  "
              "(TP %d TN %d FP %d FN %d); pipeline %.2f ms/frame mean\n",
              sens, spec, acc, tp, tn, fp, fn, total_ms / gen.frames());
  return 0;
}

}  // namespace gw::host
