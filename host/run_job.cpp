#include "host/run_job.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "can/candump_log_bus.h"
#include "can/loopback_bus.h"
#include "can/socketcan_bus.h"
#include "clock/steady_loop_clock.h"
#include "config/config_store.h"
#include "host/drift_check.h"
#include "host/log_epoch.h"
#include "host/output_sink.h"
#include "host/paced_bus.h"
#include "host/run_source.h"
#include "host/run_summary.h"
#include "markerboard/board_yaml.h"
#include "service/service_channel.h"
#include "systemd/sd_notify.h"

namespace gw::host {
namespace {

// SIGINT / SIGTERM (Ctrl-C, systemctl stop): leave the loop, flush the logs, print the summary.
std::atomic<bool> g_run_stop{false};
void OnRunStopSignal(int) { g_run_stop = true; }

int Fail(const char* what, const Status& s, int code = 2) {
  std::fprintf(stderr, "graspwatch run: %s%s%s\n", what, *what ? ": " : "", s.message());
  return code;
}

Status CheckOptions(const RunJobOptions& o) {
  if (!o.can.empty() && !o.can_log.empty()) return InvalidArgument("--can and --can-log exclude each other");
  if (o.sim && !o.session.empty()) return InvalidArgument("--sim and --session exclude each other");
  if (!o.sensor.empty() && (o.sim || !o.session.empty())) return InvalidArgument("--sensor excludes --sim and --session");
  if (!(o.stale_ms > 0.0)) return InvalidArgument("--stale-ms must be positive");
  if (!(o.time_scale >= 1.0) || o.time_scale > 1000.0) return InvalidArgument("--time-scale must be in 1..1000");
  if (o.time_scale != 1.0 && (o.session.empty() || !o.can_log.empty() || o.can.empty())) {
    return InvalidArgument("--time-scale is for a session on a live bus (--session with --can)");
  }
  return Status::Ok();
}

// The bus the loop runs on: SocketCAN, a paced candump log, or the loopback pair whose far end
// (b) the simulated hand publishes on and the output is read back from.
struct RunBus {
  can::LoopbackPair pair{4096, false};
  can::SocketCanBus socket;
  can::CandumpLogBus log_in;
  std::unique_ptr<PacedBus> paced;
  can::CanBus* bus = &pair.a();
  bool loopback() { return bus == &pair.a(); }
};

Status OpenBus(const RunJobOptions& o, LoopClock& clock, const RunSource& src, RunBus& out) {
  if (!o.can.empty()) {
    can::SocketCanOptions so;
    so.interface = o.can;
    so.reopen_ms = 200;  // the interface may go away (driver reload, adapter re-plugged): reopen it
    // ~2000 frames: a full 1 Mbit/s bus (~8000 frames/s) for the length of a slow frame.
    so.rcvbuf_bytes = 2 << 20;
    if (Status st = out.socket.Open(so); !st.ok()) return Status(st.code(), "%s: %s", o.can.c_str(), st.message());
    out.bus = &out.socket;
  } else if (!o.can_log.empty()) {
    can::CandumpLogOptions lo;
    lo.read_path = o.can_log;
    if (Status st = out.log_in.Open(lo); !st.ok()) return st;  // its message names the log
    out.paced = std::make_unique<PacedBus>(out.log_in, clock, src.log_to_loop);
    out.bus = out.paced.get();
  }
  return Status::Ok();
}

void PrintBanner(const RunJobOptions& o, const RunLoopConfig& cfg, bool real_time) {
  const bool live = !o.can.empty();
  std::fprintf(stderr, "graspwatch run: %s joints (%s) on %s, %s source, stale after %.0f ms, %s clock, sensor stalled "
               "after %.0f ms\n",
               JointInputName(cfg.joints), live ? "bus" : (o.can_log.empty() ? "simulated hand" : o.can_log.c_str()),
               live ? o.can.c_str() : (o.can_log.empty() ? "loopback" : "log"),
               !o.sensor.empty() ? o.sensor.c_str() : o.session.empty() ? "simulated" : o.session.c_str(), o.stale_ms,
               real_time ? "real" : "simulated", static_cast<double>(cfg.stall_us) * 1e-3);
}

// Under systemd (Type=notify, WatchdogSec; board/systemd/graspwatch.service): ready now, a
// keep-alive from the loop (rate-limited to a quarter of the interval), stopping at the end.
// Not under systemd ($NOTIFY_SOCKET unset) every call is a no-op.
sysd::Notifier NotifyReady() {
  Result<sysd::Notifier> notify = sysd::Notifier::FromEnvironment();
  if (!notify.ok()) {
    std::fprintf(stderr, "graspwatch run: systemd notification off: %s\n", notify.status().message());
    notify = sysd::Notifier();
  }
  if (Status ns = notify->Ready("supervising on the bus"); !ns.ok())
    std::fprintf(stderr, "graspwatch run: READY=1 not sent: %s\n", ns.message());
  return std::move(*notify);
}

// The drift check's checker, when calibration.check_hz asks for one or a board is given.
// Errors: kInvalidArgument (check_hz > 0 and no board), the board file's, the checker's.
Status OpenDriftCheck(const RunJobOptions& o, const RunSettings& settings, RunSource& src,
                      std::unique_ptr<BoardDriftCheck>& out) {
  const bool session_board = src.replay != nullptr && !src.replay->reader().info().board_yaml.empty();
  if (settings.calibration.check_hz <= 0.0f && o.board.empty()) return Status::Ok();
  calib::MarkerBoard board;
  if (!o.board.empty()) {
    Result<calib::MarkerBoard> b = board::LoadBoardYaml(o.board);
    GW_RETURN_IF_ERROR(b.status());
    board = *b;
  } else if (session_board) {
    const std::string name = o.session + " (its board.yaml)";
    Result<calib::MarkerBoard> b = board::ParseBoardYaml(src.replay->reader().info().board_yaml, name);
    GW_RETURN_IF_ERROR(b.status());
    board = *b;
  } else {
    return InvalidArgument("calibration.check_hz %g needs the marker board: --board FILE (or a session with its "
                           "board.yaml)", static_cast<double>(settings.calibration.check_hz));
  }
  DriftCheckOptions d;
  d.board = board;
  const PipelineConfig& pc = src.pipeline->config();
  d.camera = BoardCamera{pc.intrinsics, pc.depth_scale};
  d.rig = Eigen::Isometry3d(pc.camera_T_base.matrix().cast<double>());
  d.settings = settings.calibration;
  d.time_scale = o.time_scale;
  Result<std::unique_ptr<BoardDriftCheck>> c = BoardDriftCheck::Create(d);
  if (!c.ok()) return Status(c.status().code(), "drift check: %s", c.status().message());
  out = std::move(c).value();
  return Status::Ok();
}

void PrintDriftSummary(const BoardDriftCheck& c, const RunLoop& loop) {
  const DriftCheckStats s = c.stats();
  const RunCounters& k = loop.counters();
  const double mean_ms = s.checks > 0 ? static_cast<double>(s.detect_ns_total) / static_cast<double>(s.checks) * 1e-6 : 0.0;
  std::printf("  drift check: %llu checks (%llu without the board, %llu skipped busy), %llu calibration-drift "
              "events, %s; detection %.1f ms mean, %.1f ms max",
              static_cast<unsigned long long>(k.drift_checks), static_cast<unsigned long long>(k.drift_unseen),
              static_cast<unsigned long long>(s.busy), static_cast<unsigned long long>(k.drift_events),
              loop.drifted() ? "drifted" : "within the limits", mean_ms, static_cast<double>(s.detect_ns_max) * 1e-6);
  if (k.drift_checks > k.drift_unseen) {
    std::printf("; last board: %.2f mm, %.3f deg from the rig (frame %u)", static_cast<double>(loop.last_drift().drift_mm),
                static_cast<double>(loop.last_drift().drift_deg), loop.last_drift().frame);
  }
  std::printf("\n");
}

}  // namespace

int RunJob(const RunJobOptions& o) {
  if (Status st = CheckOptions(o); !st.ok()) return Fail("", st);
  Result<JointInput> input = ParseJointInput(o.joints);
  if (!input.ok()) return Fail("--joint-frames", input.status());
  const bool live = !o.can.empty();

  // The configuration, loaded once. The run settings (sensor.stall_ms) are the file's whatever
  // the source: a session overrides the camera and the hand, not these.
  Result<DeploymentConfig> deployment = LoadDeployment(o.config);
  if (!deployment.ok()) return Fail("config", deployment.status());
  const RunSettings run_settings = deployment->run;

  RunLoopConfig cfg;
  cfg.joints = *input;
  cfg.stale_us = static_cast<std::int64_t>(o.stale_ms * 1000.0);
  // A slowed session has longer frame periods (the overload threshold) and frame gaps (stall).
  cfg.frame_period_us = static_cast<std::int64_t>(static_cast<double>(cfg.frame_period_us) * o.time_scale);
  cfg.stall_scale = o.time_scale;
  cfg.stall_us = static_cast<std::int64_t>(static_cast<double>(run_settings.sensor.stall_ms) * 1000.0 * o.time_scale);

  // The clock: real for a live bus, a sensor or --realtime, else simulated from t0 = 0.
  SteadyLoopClock steady;
  ManualLoopClock manual;
  const bool real_time = live || o.realtime || !o.sensor.empty();  // a sensor runs on its own clock
  LoopClock& clock = real_time ? static_cast<LoopClock&>(steady) : manual;
  const std::int64_t t0 = real_time ? steady.NowUs() : 0;

  RunSource src;
  const RunSourceOptions so{o.session, o.sensor, o.sim_opt, o.frames, o.can.empty() && o.can_log.empty(), o.quiet};
  if (Status st = OpenRunSource(so, *deployment, cfg, t0, src); !st.ok()) return Fail("", st);
  RunBus bus;
  if (Status st = OpenBus(o, clock, src, bus); !st.ok()) return Fail("", st);
  OutputSink sink;
  // Logged frames carry epoch times: the loop's t0 is now on the wall clock.
  const std::int64_t log_epoch = LoopEpochOffsetUs(t0, WallClockUs());
  if (Status st = sink.Open({o.tx_log, o.print_frames, o.quiet, log_epoch}, cfg.plan); !st.ok()) return Fail("", st);
  SentObserver sent(sink);

  std::vector<can::TxQueue::Entry> tx(static_cast<std::size_t>(std::max(1, o.tx_capacity)));
  // The service channel on 0x7A0 / 0x7A8: reads of the running configuration and diagnostics.
  PipelineConfig live_config = src.pipeline->config();
  std::unique_ptr<ServiceChannel> service;
  ChangedFieldsStore config_store;
  if (!o.no_service) {
    ServiceChannelOptions sco;
    sco.model = src.model;
    sco.arena_bytes = src.pipeline->arena_region().size();
    sco.settings = run_settings;
    if (!o.config.empty()) {
      config_store.store.path = o.config;
      config_store.store.deployment = *deployment;
      config_store.live = &live_config;
      sco.persist = &PersistChangedFields;
      sco.persist_ctx = &config_store;
    }
    service = std::make_unique<ServiceChannel>();
    if (Status ch = service->Init(live_config, sco); !ch.ok()) return Fail("service channel", ch);
    config_store.live_settings = &service->handler().settings();
  }
  // Live: the session's frame 0 is due when the loop starts, not when the process did (opening
  // the session, the bus and the service channel takes a while on a small board, and the
  // frames would start late). The first heartbeat goes out in the first Tick, at that time:
  // a hand that starts its time line there (graspwatch handsim) runs in step with the frames.
  if (live && src.replay) {
    const std::int64_t start = steady.NowUs();
    src.source.reset(new SessionFrameSource(src.replay->reader(), start, o.frames));
    if (o.time_scale != 1.0) src.source = std::make_unique<ScaledFrameSource>(std::move(src.source), start, o.time_scale);
  }
  RunLoop loop;
  if (!real_time) manual.Set(t0);
  if (Status st = loop.Init(cfg, *src.pipeline, *src.model, *bus.bus, *src.source, clock, tx); !st.ok()) return Fail("", st);
  if (!bus.loopback()) loop.set_observer(&sent);  // a log input has no listener: what was sent is the output
  if (src.recovery) {
    if (Status st = loop.AttachRecovery(src.recovery.get()); !st.ok()) return Fail("", st);
  }
  if (service) loop.set_service(service.get());
  std::unique_ptr<BoardDriftCheck> drift;
  if (Status st = OpenDriftCheck(o, run_settings, src, drift); !st.ok()) return Fail("", st);
  if (drift) loop.set_drift(drift.get());

  // The handlers first: once the banner is out, a signal ends the run with its summary.
  std::signal(SIGINT, OnRunStopSignal);
  std::signal(SIGTERM, OnRunStopSignal);
  if (!o.quiet) PrintBanner(o, cfg, real_time);
  sysd::Notifier notify = NotifyReady();
  const std::int64_t wall_start = steady.NowUs();
  std::int64_t end_at = kNeverUs;
  while (!g_run_stop) {
    notify.MaybeWatchdog(steady.NowUs()).IgnoreError();  // a lost keep-alive shows as a watchdog restart
    std::int64_t due = std::min(loop.NextDueUs(), src.hand.NextDueUs());
    if (bus.paced) due = std::min(due, bus.paced->NextDueUs());
    if (real_time) {
      const std::int64_t now = clock.NowUs();
      if (due > now) std::this_thread::sleep_for(std::chrono::microseconds(std::min<std::int64_t>(due - now, 1000)));
    } else if (due != kNeverUs && due > manual.now()) {
      manual.Set(due);
    } else if (due == kNeverUs) {
      manual.Advance(1000);
    }
    src.hand.Publish(clock.NowUs(), bus.pair.b());
    if (Status st = loop.Tick(); !st.ok()) return Fail("", st, 1);
    if (!src.joint_error.ok()) return Fail("session joints", src.joint_error, 1);
    if (bus.loopback()) {
      can::BusFrame f;
      bool got = true;
      while (bus.pair.b().Receive(f, got).ok() && got) sink.Frame(f.ToClassic(), f.t_us);
    }
    // The source is done: one more heartbeat period for the queue to drain, then stop.
    if (src.source->AtEnd() && end_at == kNeverUs) end_at = clock.NowUs() + cfg.status_period_us;
    if (loop.done() || clock.NowUs() >= end_at) break;
  }
  notify.Stopping().IgnoreError();  // best effort: systemd also sees the exit
  if (!sink.Close()) return Fail("", Unavailable("write error on %s", o.tx_log.c_str()), 1);
  if (!o.quiet) {
    PrintRunSummary({&loop, &sink, bus.bus, live ? bus.socket.reopened() : 0,
                     static_cast<double>(steady.NowUs() - wall_start) * 1e-6, src.recovery.get()});
    if (drift) PrintDriftSummary(*drift, loop);
  }
  // A --can-log with lines that are no candump frames was not replayed whole: not a clean run.
  if (!o.can_log.empty() && bus.bus->counters().rx_dropped > 0) {
    std::fprintf(stderr, "graspwatch run: %s: %llu lines are no candump frames (rx dropped): not replayed whole\n", o.can_log.c_str(),
                 static_cast<unsigned long long>(bus.bus->counters().rx_dropped));
    return 1;
  }
  return 0;
}

}  // namespace gw::host
