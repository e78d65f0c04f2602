#include "host/run_source.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "host/sensor_recovery.h"

namespace gw::host {
namespace {

Status Prefixed(const char* what, const Status& s) {
  return *what ? Status(s.code(), "%s: %s", what, s.message()) : s;
}

Status OpenSession(const RunSourceOptions& o, const DeploymentConfig& deployment, const RunLoopConfig& cfg,
                   std::int64_t t0_us, RunSource& out) {
  Result<std::unique_ptr<SessionReplay>> r = SessionReplay::Open(o.session, deployment);
  if (!r.ok()) return Prefixed(o.session.c_str(), r.status());
  out.replay = std::move(*r);
  for (const std::string& w : out.replay->info().warnings) std::fprintf(stderr, "graspwatch run: warning: %s\n", w.c_str());
  auto* s = new SessionFrameSource(out.replay->reader(), t0_us, o.frames);
  out.source.reset(s);
  out.pipeline = &out.replay->pipeline();
  out.model = &out.replay->model();
  out.log_to_loop = [s](std::int64_t log_us) { return s->ToLoopUs(static_cast<double>(log_us) * 1e-6); };
  if (!o.publish_joints) return Status::Ok();
  if (!out.replay->info().can.empty()) {
    std::size_t skipped = 0;
    ScheduleSessionCan(out.replay->info(), *s, out.hand, &skipped);
    if (skipped > 0) std::fprintf(stderr, "graspwatch run: can.log: %zu FD frames skipped\n", skipped);
    return Status::Ok();
  }
  // No can.log: each frame's joints.csv sample, published at the frame's time.
  const std::vector<int>& column = out.replay->joint_columns();
  s->set_on_load([&out, column, input = cfg.joints, plan = cfg.plan, q = std::vector<float>(column.size()),
                  counter = std::uint8_t{0}](const rec::FrameView& v, std::int64_t due) mutable {
    for (std::size_t a = 0; a < column.size(); ++a) q[a] = v.joints[static_cast<std::size_t>(column[a])];
    const Status e = ScheduleJointSample(q, counter++, due, input, plan, *out.model, out.hand);
    if (!e.ok() && out.joint_error.ok()) out.joint_error = e;
  });
  return Status::Ok();
}

// A live sensor (or an .oni file) through OpenNI2: its intrinsics (from the field of view) and
// depth unit replace the configuration's; the joints come from the bus.
Status OpenSensor(const RunSourceOptions& o, const DeploymentConfig& deployment, std::int64_t t0_us, RunSource& out) {
  oni2::OpenNi2Options so;
  so.uri = o.sensor == "first" ? "" : o.sensor;
  // The acquisition thread notices a Stop within one wait: short, because the watchdog's Stop
  // blocks the loop (its heartbeat) that long while the sensor is stalled.
  so.wait_timeout_ms = 20;
  Result<std::unique_ptr<oni2::OpenNi2Source>> dev = oni2::OpenNi2Source::Open(so);
  if (!dev.ok()) return Prefixed(o.sensor.c_str(), dev.status());
  out.sensor = std::move(*dev);
  DeploymentConfig dc = deployment;
  dc.pipeline.intrinsics = out.sensor->intrinsics();
  dc.pipeline.depth_scale = static_cast<float>(out.sensor->depth_units_per_metre());
  Result<std::unique_ptr<PipelineHost>> h = PipelineHost::Create(dc);
  GW_RETURN_IF_ERROR(h.status());
  out.host = std::move(*h);
  if (Status st = out.sensor->Start(); !st.ok()) return Prefixed(o.sensor.c_str(), st);
  out.source = std::make_unique<oni2::OpenNi2FrameSource>(*out.sensor);
  out.recovery = MakeSensorRecovery(*out.sensor, o.quiet);
  out.pipeline = &out.host->pipeline();
  out.model = &out.host->model();
  out.log_to_loop = [t0_us](std::int64_t log_us) { return t0_us + log_us; };
  return Status::Ok();
}

Status OpenSimulation(const RunSourceOptions& o, const DeploymentConfig& deployment, const RunLoopConfig& cfg,
                      std::int64_t t0_us, RunSource& out) {
  SimOptions so = o.sim;
  // `frames` limits the source; the sequence needs room for its motion onset (frame 30).
  if (o.frames > 0) so.frames = std::max(o.frames, 60);
  DeploymentConfig dc;
  if (Status st = MakeSimulation(so, deployment, out.gen, dc); !st.ok()) return Prefixed("simulation", st);
  Result<std::unique_ptr<PipelineHost>> h = PipelineHost::Create(dc);
  GW_RETURN_IF_ERROR(h.status());
  out.host = std::move(*h);
  auto* s = new SimFrameSource(out.gen, t0_us, o.frames);
  out.source.reset(s);
  out.pipeline = &out.host->pipeline();
  out.model = &out.host->model();
  out.log_to_loop = [t0_us](std::int64_t log_us) { return t0_us + log_us; };
  if (!o.publish_joints) return Status::Ok();
  for (int i = 0; i < s->frames(); ++i) {
    const Status st = ScheduleJointSample(out.gen.joints(i), static_cast<std::uint8_t>(i), s->DueUs(i), cfg.joints,
                                          cfg.plan, *out.model, out.hand);
    if (!st.ok()) return Prefixed("simulated hand", st);
  }
  out.hand.Finish();
  return Status::Ok();
}

}  // namespace

Status OpenRunSource(const RunSourceOptions& o, const DeploymentConfig& deployment, const RunLoopConfig& cfg,
                     std::int64_t t0_us, RunSource& out) {
  if (!o.session.empty()) return OpenSession(o, deployment, cfg, t0_us, out);
  if (!o.sensor.empty()) return OpenSensor(o, deployment, t0_us, out);
  return OpenSimulation(o, deployment, cfg, t0_us, out);
}

}  // namespace gw::host
