// graspwatch run's loop on an OpenNI2 sensor for real (issue #6): a simulated grasp session
// served by the graspwatch OpenNI2 plugin, read by OpenNi2FrameSource on the real clock, with
// the frame watchdog attached through OpenNi2Recovery. The plugin delivers one frame per step
// (kPropertyStep), the test publishes that frame's joints on the bus first, so every frame is
// processed with its own joints. At frame 60 the plugin is told to stall (kPropertyStall); the
// loop raises the heartbeat's sensor-stalled bit, the watchdog stops the streams, runs the
// injected reset and restarts the streams, twice (the device "comes back" only after the second
// reset: until then the test does not step it); then frames resume from where they stopped and
// the grasp's events are those of a direct replay of the session.
#include <doctest/doctest.h>

#include <chrono>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "can/loopback_bus.h"
#include "host/frame_sources.h"
#include "openni2/openni2_frame_source.h"
#include "host/pipeline_host.h"
#include "clock/steady_loop_clock.h"
#include "runtime/run_loop.h"
#include "host/session_replay.h"
#include "host/simulate_session.h"
#include "openni2/graspwatch_device.h"
#include "openni2/oni_test_util.h"
#include "openni2/openni2_source.h"
#include "protocol/frame_receiver.h"

namespace gw::host {
namespace {

#if defined(__SANITIZE_ADDRESS__)
// Under ASan a frame takes ~10x longer: a wider stall threshold so that stepping never stalls.
constexpr std::int64_t kStallUs = 1'500'000;
#else
constexpr std::int64_t kStallUs = 300'000;
#endif

struct Collect final : RunObserver {
  std::vector<std::pair<std::uint32_t, EventKind>> events;
  int processed = 0;
  std::int64_t last_frame_us = 0;  // loop time of the latest frame taken
  void OnFrame(const RunFrame& f) override {
    last_frame_us = f.frame->t_us;
    if (!f.processed) return;
    ++processed;
    for (const GraspEvent& e : f.out->events) events.emplace_back(e.frame, e.kind);
  }
};

}  // namespace

TEST_CASE("run_loop + OpenNI2 plugin: commanded stall -> stalled heartbeat, stop/reset/start twice, frames and "
          "events resume") {
  oni2::testing::TempDir dir("run_oni_wd");
  const std::string session = dir.File("s.gwrec");
  SimOptions sim;
  sim.object = "sponge";
  sim.frames = 140;  // the sponge is deformed at frame 124
  sim.seed = 7;
  SimSummary summary;
  REQUIRE(SimulateSession(sim, session, /*rgb=*/false, /*quiet=*/true, &summary).ok());

  // The reference: a direct replay of the session.
  Result<std::unique_ptr<SessionReplay>> replay = SessionReplay::Open(session, "");
  REQUIRE_MESSAGE(replay.ok(), replay.status().message());
  std::vector<std::pair<std::uint32_t, EventKind>> reference;
  REQUIRE((*replay)->Run([&](const ReplayFrame& f) {
    for (const GraspEvent& e : f.out->events) reference.emplace_back(e.frame, e.kind);
  }).ok());
  REQUIRE(!reference.empty());
  const rec::SessionInfo& info = (*replay)->info();
  const int frames = static_cast<int>(info.frames);
  const int stall_at = 60;
  REQUIRE(reference.front().first > static_cast<std::uint32_t>(stall_at));  // events after the stall

  // The sensor: the plugin's device, depth in 100 um (exact for the session's 5000 units/m),
  // stalled from the start and stepped one frame at a time.
  oni2::OpenNi2Options o;
  o.uri = std::string(oni2::kUriScheme) + session;
  o.width = info.intrinsics.width;
  o.height = info.intrinsics.height;
  o.depth_unit = oni2::DepthUnit::k100Micrometre;
  o.wait_timeout_ms = 20;  // as graspwatch run: the watchdog's Stop waits up to one wait
  Result<std::unique_ptr<oni2::OpenNi2Source>> dev = oni2::OpenNi2Source::Open(o);
  REQUIRE_MESSAGE(dev.ok(), dev.status().message());
  oni2::OpenNi2Source& sensor = **dev;
  const int on = 1;
  const float fastest = 0.0f;
  REQUIRE(sensor.SetDeviceProperty(oni2::kPropertyStall, &on, sizeof on).ok());
  REQUIRE(sensor.SetDeviceProperty(oni2::kPropertySpeed, &fastest, sizeof fastest).ok());
  REQUIRE(sensor.Start().ok());

  // The pipeline as SessionReplay builds it, in the device's depth unit.
  Result<DeploymentConfig> base = LoadDeployment("");
  REQUIRE(base.ok());
  DeploymentConfig dc = *base;
  dc.pipeline.intrinsics = info.intrinsics;
  dc.pipeline.depth_scale = static_cast<float>(sensor.depth_units_per_metre());
  dc.pipeline.camera_T_base.matrix() = info.camera_T_base.cast<float>();
  dc.urdf_path = session + "/hand.urdf";
  dc.fingertip_links = info.fingertip_links;
  dc.palm_link = info.palm_link;
  Result<std::unique_ptr<PipelineHost>> host = PipelineHost::Create(dc, info.urdf);
  REQUIRE_MESSAGE(host.ok(), host.status().message());
  const HandModel& model = (*host)->model();

  oni2::OpenNi2FrameSource source(sensor);
  int resets = 0;
  bool device_back = true;
  oni2::OpenNi2Recovery recovery(
      sensor,
      [&] {
        if (++resets == 2) device_back = true;
        return Status::Ok();
      },
      "injected: the second reset ends the stall");

  can::LoopbackPair bus(4096, false);
  SteadyLoopClock clock;
  RunLoopConfig cfg;
  cfg.stall_us = kStallUs;
  cfg.recovery_backoff_us = 100'000;
  RunLoop loop;
  std::vector<can::TxQueue::Entry> tx(32);
  REQUIRE(loop.Init(cfg, (*host)->pipeline(), model, bus.a(), source, clock, tx).ok());
  REQUIRE(loop.AttachRecovery(&recovery).ok());
  Collect seen;
  loop.set_observer(&seen);

  // What left on the bus: the heartbeat with its loop-clock time.
  can::FrameReceiver rx;
  REQUIRE(rx.Configure(can::CanIdPlan{}, 0).ok());
  std::vector<std::pair<std::int64_t, std::uint8_t>> status;
  auto drain = [&] {
    can::BusFrame f;
    bool got = true;
    while (bus.b().Receive(f, got).ok() && got) {
      can::Received r;
      if (rx.Receive(f.ToClassic(), r).ok() && r.kind == can::FrameKind::kStatus) status.emplace_back(f.t_us, r.status.errors);
    }
  };
  auto tick = [&] {
    REQUIRE(loop.Tick().ok());
    drain();
  };

  std::int64_t last_before_stall = 0, resumed_at = 0;
  const std::vector<int>& column = (*replay)->joint_columns();
  std::vector<float> q(column.size());
  for (int k = 0; k < frames; ++k) {
    if (k == stall_at) {
      REQUIRE(sensor.SetDeviceProperty(oni2::kPropertyStall, &on, sizeof on).ok());
      device_back = false;
      last_before_stall = seen.last_frame_us;
      const std::int64_t give_up = last_before_stall + 20 * kStallUs;
      while (!device_back && clock.NowUs() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        tick();
      }
      REQUIRE(device_back);
    }
    // Frame k's joints on the bus, then frame k from the plugin, then one Tick takes both.
    rec::FrameView v;
    REQUIRE((*replay)->reader().View(static_cast<std::size_t>(k), v).ok());
    for (std::size_t a = 0; a < column.size(); ++a) q[a] = v.joints[static_cast<std::size_t>(column[a])];
    ScheduledFrames hand;
    REQUIRE(ScheduleJointSample(q, static_cast<std::uint8_t>(k), 0, JointInput::kGeneric, cfg.plan, model, hand).ok());
    hand.Finish();
    hand.Publish(clock.NowUs(), bus.b());
    const int one = 1;
    REQUIRE(sensor.SetDeviceProperty(oni2::kPropertyStep, &one, sizeof one).ok());
    REQUIRE_MESSAGE(sensor.WaitForFrame(5000), "frame " << k << " not delivered");
    const std::uint64_t before = loop.counters().frames;
    tick();
    REQUIRE(loop.counters().frames == before + 1);
    CHECK(source.last().device_index == k);
    if (k == stall_at) resumed_at = seen.last_frame_us;
  }
  // One more heartbeat period with no stall.
  const std::int64_t end = clock.NowUs() + cfg.status_period_us + 20'000;
  while (clock.NowUs() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    tick();
  }
  sensor.Stop();

  // Every frame processed with its own joints, in order: the direct replay's events.
  CHECK(seen.processed == frames);
  CHECK(loop.counters().stale_frames == 0);
  CHECK(seen.events == reference);
  // The heartbeat: flagged during the stall only, clean before and after it.
  std::int64_t first_flag = -1;
  for (const auto& [t, errors] : status) {
    const bool stalled = (errors & can::kErrorSensorStalled) != 0;
    if (t < last_before_stall) CHECK_FALSE(stalled);
    if (t > resumed_at + 50'000) CHECK_FALSE(stalled);
    if (stalled && first_flag < 0) first_flag = t;
  }
  REQUIRE(first_flag > last_before_stall);
  CHECK(first_flag < resumed_at);
  // The watchdog: one stall, two attempts of stop + reset + start, one recovery.
  const WatchdogCounters& k = loop.watchdog()->counters();
  CHECK(k.stalls == 1);
  CHECK(k.recovery_attempts == 2);
  CHECK(k.stream_stops == 2);
  CHECK(k.resets == 2);
  CHECK(k.stream_starts == 2);
  CHECK(k.stream_stop_failures + k.reset_failures + k.stream_start_failures == 0);
  CHECK(k.recoveries == 1);
  CHECK(resets == 2);
  CHECK(recovery.resets_skipped() == 0);
  CHECK(recovery.last_error().empty());
  CHECK(loop.counters().stalls == 1);
  MESSAGE("stall threshold " << kStallUs / 1000 << " ms; last frame -> first stalled heartbeat "
                             << (first_flag - last_before_stall) / 1000.0 << " ms; stall -> frames again "
                             << (resumed_at - last_before_stall) / 1000.0 << " ms; longest attempt (Stop + reset + Start) "
                             << loop.longest_recovery_us() / 1000.0 << " ms; " << seen.events.size() << " event(s)");
}

}  // namespace gw::host
