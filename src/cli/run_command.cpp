// graspwatch run: the board's main job (issue #4). Joints in over CAN, depth frames from a
// source, events / measurements / heartbeat out over CAN (RunLoop).
//   --can IFACE      SocketCAN, real time: joints from the bus, frames to the bus
//   --can-log IN     a candump log as the bus input (joints), on the source's time line
//   (neither)        the embedded default: a LoopbackBus; the simulated hand (or the session's
//                    can.log / joints.csv) publishes the joints on it, the module's frames are
//                    read back, decoded, and printed / written to --tx-log
// The source: --sim (default; --object --kind --grasp --seed) or --session DIR.
// Without --can the clock is simulated (as fast as the pipeline goes) unless --realtime.
// The service channel (0x7A0 / 0x7A8, unless --no-service): reads of the configuration and the
// diagnostics at any time; writes in maintenance (SetMaintenance from IDLE). --config FILE is
// both the configuration loaded and where accepted writes are persisted (atomically,
// drivers/config/config_store.h): FILE is rewritten with its own values plus the fields the
// service changed (a simulated camera or a session's config never leaks into it). Without
// --config, writes are applied in memory only and each reply says "applied, not persisted".
// The sensor (issue #6): sensor.stall_ms (the file's, default 200 ms) is the heartbeat's
// sensor-stalled threshold; with --sensor the loop also drives a frame watchdog (RunLoop::
// AttachRecovery over OpenNi2Recovery): streams stopped, the USB device reset (libusb, the
// device matching the opened one's VID:PID and bus; the plugin's sessions and .oni files have
// no USB device: a counted no-op), streams reopened, with back-off; counted in the diagnostics
// and the summary.
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "can/candump_log_bus.h"
#include "can/loopback_bus.h"
#include "can/socketcan_bus.h"
#include "cli/commands.h"
#include "cli/frame_sources.h"
#include "clock/steady_loop_clock.h"
#include "runtime/run_loop.h"
#include "cli/session_replay.h"
#include "cli/sim_command.h"
#include "cli/sim_source.h"
#include "protocol/frame_receiver.h"
#include "runtime/bus_output.h"
#include "recording/session_text.h"
#include "systemd/sd_notify.h"
#include "openni2/openni2_frame_source.h"
#include "usb/usb_sensors.h"
#include <cstring>

#include "service/service_channel.h"
#include "config/config_store.h"

namespace gw::cli {
namespace {

// SIGINT / SIGTERM (Ctrl-C, systemctl stop): leave the loop, flush the logs, print the summary.
std::atomic<bool> g_run_stop{false};
void OnRunStopSignal(int) { g_run_stop = true; }

struct RunOptions {
  std::string can;
  std::string can_log;
  std::string tx_log;
  std::string session;
  std::string sensor;  // OpenNI2 device URI, FILE.oni, or "first"
  std::string config;
  std::string joints = "generic";
  bool sim = false;
  SimOptions sim_opt;
  double stale_ms = 50.0;
  double time_scale = 1.0;
  int frames = 0;
  int tx_capacity = 32;
  bool realtime = false;
  bool print_frames = false;
  bool no_service = false;
  bool quiet = false;
};

// A log as the bus input: each frame is delivered once the loop clock has reached its time
// (mapped onto the loop's time line), so the log replays in step with the sensor.
class PacedBus final : public can::CanBus {
 public:
  PacedBus(can::CanBus& inner, LoopClock& clock, std::function<std::int64_t(std::int64_t)> to_loop)
      : inner_(inner), clock_(clock), to_loop_(std::move(to_loop)) {}
  Status Receive(can::BusFrame& out, bool& got) override {
    got = false;
    if (!have_) {
      GW_RETURN_IF_ERROR(inner_.Receive(next_, have_));
      if (!have_) return Status::Ok();
      next_.t_us = to_loop_(next_.t_us);
    }
    if (next_.t_us > clock_.NowUs()) return Status::Ok();
    out = next_;
    have_ = false;
    got = true;
    return Status::Ok();
  }
  // A log is input only: what the module sends is taken (the observer records it).
  Status Send(const can::BusFrame&) override { return Status::Ok(); }
  bool AtEnd() const override { return !have_ && inner_.AtEnd(); }
  const can::BusCounters& counters() const override { return inner_.counters(); }
  const char* name() const override { return inner_.name(); }
  std::int64_t NextDueUs() {
    if (!have_) {
      if (!inner_.Receive(next_, have_).ok() || !have_) return kNeverUs;
      next_.t_us = to_loop_(next_.t_us);
    }
    return next_.t_us;
  }

 private:
  can::CanBus& inner_;
  LoopClock& clock_;
  std::function<std::int64_t(std::int64_t)> to_loop_;
  can::BusFrame next_;
  bool have_ = false;
};

// A session played `scale` times slower than it was recorded (a board slower than the
// session's camera, e.g. the emulated one): frame k is due at t0 + scale * (its time - t0) on
// the loop clock. The inner source keeps its own time line; only the clock it is shown is
// scaled.
class ScaledFrameSource final : public FrameSource {
 public:
  ScaledFrameSource(std::unique_ptr<FrameSource> inner, std::int64_t t0_us, double scale)
      : inner_(std::move(inner)), t0_us_(t0_us), scale_(scale) {}
  Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override {
    GW_RETURN_IF_ERROR(inner_->Next(ToInner(now_us), out, got));
    if (got) out.t_us = ToLoop(out.t_us);
    return Status::Ok();
  }
  bool AtEnd() const override { return inner_->AtEnd(); }
  std::int64_t NextDueUs() const override {
    const std::int64_t due = inner_->NextDueUs();
    return due == kNeverUs ? kNeverUs : ToLoop(due);
  }
  std::uint64_t skipped() const override { return inner_->skipped(); }

 private:
  std::int64_t ToInner(std::int64_t t) const {
    return t0_us_ + static_cast<std::int64_t>(std::floor(static_cast<double>(t - t0_us_) / scale_));
  }
  std::int64_t ToLoop(std::int64_t t) const {
    return t0_us_ + static_cast<std::int64_t>(std::ceil(static_cast<double>(t - t0_us_) * scale_));
  }
  std::unique_ptr<FrameSource> inner_;
  std::int64_t t0_us_;
  double scale_;
};

// What leaves the module: decoded (event lines, counts) and optionally logged / printed.
class OutputSink {
 public:
  Status Open(const RunOptions& o, const can::CanIdPlan& plan) {
    quiet_ = o.quiet;
    print_ = o.print_frames;
    GW_RETURN_IF_ERROR(rx_.Configure(plan, 0));
    if (!o.tx_log.empty()) {
      log_.open(o.tx_log);
      if (!log_) return Unavailable("cannot write %s", o.tx_log.c_str());
    }
    return Status::Ok();
  }
  void Frame(const can::CanFrame& f, std::int64_t t_us) {
    ++frames_;
    if (log_.is_open() || print_) {
      const std::string line = rec::FormatCandumpLine(rec::ToCanRecord(f, static_cast<double>(t_us) * 1e-6));
      if (log_.is_open()) log_ << line;
      if (print_) std::fputs(line.c_str(), stdout);
    }
    can::Received r;
    if (!rx_.Receive(f, r).ok()) {
      ++decode_errors_;
      return;
    }
    if (r.kind == can::FrameKind::kEvent) {
      ++events_;
      if (!quiet_) std::printf("%s\n", EventLine(static_cast<double>(t_us) * 1e-6, FromWire(r.event.event)).c_str());
    } else if (r.kind == can::FrameKind::kStatus) {
      ++status_;
      errors_ = static_cast<std::uint8_t>(errors_ | r.status.errors);
    } else if (r.kind == can::FrameKind::kMeasurement) {
      ++measurements_;
    }
  }
  bool Close() { return !log_.is_open() || static_cast<bool>(log_.flush()); }
  std::uint64_t frames_ = 0, events_ = 0, status_ = 0, measurements_ = 0, decode_errors_ = 0;
  std::uint8_t errors_ = 0;

 private:
  can::FrameReceiver rx_;
  std::ofstream log_;
  bool quiet_ = false;
  bool print_ = false;
};

// A live bus: the frames the loop sent are the output.
class SentObserver final : public RunObserver {
 public:
  explicit SentObserver(OutputSink& sink) : sink_(sink) {}
  void OnFrame(const RunFrame&) override {}
  void OnSent(const can::CanFrame& f, std::int64_t now_us) override { sink_.Frame(f, now_us); }

 private:
  OutputSink& sink_;
};

std::string ErrorNames(std::uint8_t bits) {
  std::string s;
  const char* names[] = {"sensor-stalled", "joints-stale", "can", "overload"};
  for (int i = 0; i < 4; ++i)
    if (bits & (1u << i)) s += (s.empty() ? "" : ",") + std::string(names[i]);
  return s.empty() ? "none" : s;
}

// The persistence behind `--config FILE`: the file's deployment, rewritten with only the
// fields a write changed relative to the running configuration.
struct RunConfigStore {
  ConfigStore store;                  // path + the deployment as the file has it
  const PipelineConfig* live = nullptr;  // the running configuration before the write
  const RunSettings* live_settings = nullptr;  // the running settings before the write
};

Status PersistChangedFields(const PipelineConfig& candidate, const RunSettings& candidate_settings, void* ctx) {
  auto* s = static_cast<RunConfigStore*>(ctx);
  PipelineConfig merged = s->store.deployment.pipeline;
  RunSettings merged_settings = s->store.deployment.run;
  PipelineConfig before = *s->live;
  RunSettings before_settings = *s->live_settings;
  PipelineConfig cand = candidate;
  RunSettings cand_settings = candidate_settings;
  for (const service::ConfigFieldInfo& f : service::ConfigFields()) {
    const service::FieldValue a = service::ReadField(f, before, before_settings);
    const service::FieldValue b = service::ReadField(f, cand, cand_settings);
    if (a.real == b.real && a.integer == b.integer && a.flag == b.flag) continue;
    std::size_t bytes = 4;
    if (f.kind == service::FieldKind::kBool) bytes = sizeof(bool);
    if (f.kind == service::FieldKind::kU16) bytes = 2;
    if (f.kind == service::FieldKind::kSize) bytes = sizeof(std::size_t);
    std::memcpy(service::FieldAddress(f, merged, merged_settings), service::FieldAddress(f, cand, cand_settings), bytes);
  }
  Status valid = ValidatePipelineConfig(merged);
  if (valid.ok()) valid = ValidateRunSettings(merged_settings);
  if (!valid.ok()) return Status(valid.code(), "%s: the merged file would be invalid: %s", s->store.path.c_str(), valid.message());
  return PersistToConfigStore(merged, merged_settings, &s->store);
}

int Fail(const char* what, const Status& s, int code = 2) {
  std::fprintf(stderr, "graspwatch run: %s%s%s\n", what, *what ? ": " : "", s.message());
  return code;
}

// The watchdog's actions on the opened sensor. The reset: libusb's, on the USB device that
// matches the opened one (VID:PID, bus/address from OpenNI2's URI; then the port path, which a
// re-enumeration keeps), looked up again at every reset. No USB ids (the graspwatch plugin's
// sessions, .oni files) or no libusb in this build: a counted no-op.
std::unique_ptr<oni2::OpenNi2Recovery> MakeRecovery(oni2::OpenNi2Source& sensor, bool quiet) {
  const oni2::OpenNi2DeviceInfo& info = sensor.info();
  if (info.is_file || (info.usb_vendor_id == 0 && info.usb_product_id == 0)) {
    const std::string what = info.is_file ? "a file" : "vendor '" + info.vendor + "'";
    return std::make_unique<oni2::OpenNi2Recovery>(sensor, nullptr, "no-op (no USB device: " + what + ")");
  }
  usb::SensorLocation where = usb::LocationFromUri(info.usb_vendor_id, info.usb_product_id, info.uri);
  char ids[16];
  std::snprintf(ids, sizeof ids, "%04x:%04x", info.usb_vendor_id, info.usb_product_id);
  std::string name = std::string("libusb reset of ") + ids;
  Result<std::unique_ptr<usb::UsbSensors>> opened = usb::UsbSensors::Open();
  if (!opened.ok()) {
    if (!quiet) std::fprintf(stderr, "graspwatch run: warning: USB reset unavailable: %s\n", opened.status().message());
    const Status why = opened.status();
    return std::make_unique<oni2::OpenNi2Recovery>(sensor, [why] { return why; }, name + " (unavailable)");
  }
  std::shared_ptr<usb::UsbSensors> bus(std::move(*opened));
  Result<std::vector<usb::AttachedSensor>> attached = bus->List();
  Result<usb::AttachedSensor> found = attached.ok() ? usb::MatchSensor(*attached, where) : Result<usb::AttachedSensor>(attached.status());
  if (found.ok()) {
    where.bus = found->bus;
    where.port_path = found->port_path;
    name = "libusb reset of " + found->Describe();
  } else if (!quiet) {
    std::fprintf(stderr, "graspwatch run: warning: the sensor's USB device: %s\n", found.status().message());
  }
  auto reset = [bus, where]() -> Status {
    Result<std::vector<usb::AttachedSensor>> now = bus->List();
    if (!now.ok()) return now.status();
    Result<usb::AttachedSensor> s = usb::MatchSensor(*now, where);
    if (!s.ok()) return s.status();
    return bus->Reset(*s);
  };
  return std::make_unique<oni2::OpenNi2Recovery>(sensor, reset, name);
}

int Run(const RunOptions& o) {
  if (!o.can.empty() && !o.can_log.empty()) return Fail("", InvalidArgument("--can and --can-log exclude each other"));
  if (o.sim && !o.session.empty()) return Fail("", InvalidArgument("--sim and --session exclude each other"));
  if (!o.sensor.empty() && (o.sim || !o.session.empty()))
    return Fail("", InvalidArgument("--sensor excludes --sim and --session"));
  if (!(o.stale_ms > 0.0)) return Fail("", InvalidArgument("--stale-ms must be positive"));
  if (!(o.time_scale >= 1.0) || o.time_scale > 1000.0) return Fail("", InvalidArgument("--time-scale must be in 1..1000"));
  if (o.time_scale != 1.0 && (o.session.empty() || !o.can_log.empty() || o.can.empty())) {
    return Fail("", InvalidArgument("--time-scale is for a session on a live bus (--session with --can)"));
  }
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

  // Source and pipeline.
  std::unique_ptr<SessionReplay> replay;
  std::unique_ptr<PipelineHost> host;
  sim::SequenceGenerator gen;
  std::unique_ptr<oni2::OpenNi2Source> sensor;  // declared before `source`, which reads it
  std::unique_ptr<oni2::OpenNi2Recovery> recovery;    // acts on `sensor`
  std::unique_ptr<FrameSource> source;
  Pipeline* pipeline = nullptr;
  const HandModel* model = nullptr;
  ScheduledFrames hand;  // the joints the default bus carries
  std::function<std::int64_t(std::int64_t)> log_to_loop;
  Status joint_error;  // a joints.csv sample the wire cannot carry
  if (!o.session.empty()) {
    Result<std::unique_ptr<SessionReplay>> r = SessionReplay::Open(o.session, *deployment);
    if (!r.ok()) return Fail(o.session.c_str(), r.status());
    replay = std::move(*r);
    for (const std::string& w : replay->info().warnings) std::fprintf(stderr, "graspwatch run: warning: %s\n", w.c_str());
    auto* s = new SessionFrameSource(replay->reader(), t0, o.frames);
    source.reset(s);
    pipeline = &replay->pipeline();
    model = &replay->model();
    log_to_loop = [s](std::int64_t log_us) { return s->ToLoopUs(static_cast<double>(log_us) * 1e-6); };
    if (o.can.empty() && o.can_log.empty()) {
      if (!replay->info().can.empty()) {
        std::size_t skipped = 0;
        ScheduleSessionCan(replay->info(), *s, hand, &skipped);
        if (skipped > 0) std::fprintf(stderr, "graspwatch run: can.log: %zu FD frames skipped\n", skipped);
      } else {
        // No can.log: each frame's joints.csv sample, published at the frame's time.
        const std::vector<int>& column = replay->joint_columns();
        s->set_on_load([&, column, q = std::vector<float>(column.size()), counter = std::uint8_t{0}](
                           const rec::FrameView& v, std::int64_t due) mutable {
          for (std::size_t a = 0; a < column.size(); ++a) q[a] = v.joints[static_cast<std::size_t>(column[a])];
          const Status e = ScheduleJointSample(q, counter++, due, cfg.joints, cfg.plan, *model, hand);
          if (!e.ok() && joint_error.ok()) joint_error = e;
        });
      }
    }
  }
  else if (!o.sensor.empty()) {
    // A live sensor (or an .oni file) through OpenNI2: its intrinsics (from the field of view)
    // and depth unit replace the configuration's; the joints come from the bus.
    oni2::OpenNi2Options so;
    so.uri = o.sensor == "first" ? "" : o.sensor;
    // The acquisition thread notices a Stop within one wait: short, because the watchdog's Stop
    // blocks the loop (its heartbeat) that long while the sensor is stalled.
    so.wait_timeout_ms = 20;
    Result<std::unique_ptr<oni2::OpenNi2Source>> dev = oni2::OpenNi2Source::Open(so);
    if (!dev.ok()) return Fail(o.sensor.c_str(), dev.status());
    sensor = std::move(*dev);
    DeploymentConfig dc = *deployment;
    dc.pipeline.intrinsics = sensor->intrinsics();
    dc.pipeline.depth_scale = static_cast<float>(sensor->depth_units_per_metre());
    Result<std::unique_ptr<PipelineHost>> h = PipelineHost::Create(dc);
    if (!h.ok()) return Fail("", h.status());
    host = std::move(*h);
    if (Status st = sensor->Start(); !st.ok()) return Fail(o.sensor.c_str(), st);
    source = std::make_unique<oni2::OpenNi2FrameSource>(*sensor);
    recovery = MakeRecovery(*sensor, o.quiet);
    pipeline = &host->pipeline();
    model = &host->model();
    log_to_loop = [t0](std::int64_t log_us) { return t0 + log_us; };
  }
  else {
    SimOptions so = o.sim_opt;
    // --frames limits the source; the sequence needs room for its motion onset (frame 30).
    if (o.frames > 0) so.frames = std::max(o.frames, 60);
    DeploymentConfig dc;
    Status st = MakeSimulation(so, *deployment, gen, dc);
    if (!st.ok()) return Fail("simulation", st);
    Result<std::unique_ptr<PipelineHost>> h = PipelineHost::Create(dc);
    if (!h.ok()) return Fail("", h.status());
    host = std::move(*h);
    auto* s = new SimFrameSource(gen, t0, o.frames);
    source.reset(s);
    pipeline = &host->pipeline();
    model = &host->model();
    log_to_loop = [t0](std::int64_t log_us) { return t0 + log_us; };
    if (o.can.empty() && o.can_log.empty()) {
      for (int i = 0; i < s->frames(); ++i) {
        st = ScheduleJointSample(gen.joints(i), static_cast<std::uint8_t>(i), s->DueUs(i), cfg.joints, cfg.plan, *model,
                                 hand);
        if (!st.ok()) return Fail("simulated hand", st);
      }
      hand.Finish();
    }
  }

  // The bus.
  can::LoopbackPair pair(4096, false);
  can::SocketCanBus socket;
  can::CandumpLogBus log_in;
  std::unique_ptr<PacedBus> paced;
  can::CanBus* bus = &pair.a();
  if (live) {
    can::SocketCanOptions so;
    so.interface = o.can;
    so.reopen_ms = 200;  // the interface may go away (driver reload, adapter re-plugged): reopen it
    // ~2000 frames: a full 1 Mbit/s bus (~8000 frames/s) for the length of a slow frame.
    so.rcvbuf_bytes = 2 << 20;
    Status st = socket.Open(so);
    if (!st.ok()) return Fail(o.can.c_str(), st);
    bus = &socket;
  } else if (!o.can_log.empty()) {
    can::CandumpLogOptions lo;
    lo.read_path = o.can_log;
    Status st = log_in.Open(lo);
    if (!st.ok()) return Fail(o.can_log.c_str(), st);
    paced = std::make_unique<PacedBus>(log_in, clock, log_to_loop);
    bus = paced.get();
  }

  OutputSink sink;
  Status st = sink.Open(o, cfg.plan);
  if (!st.ok()) return Fail("", st);
  SentObserver sent(sink);
  const bool loopback = bus == &pair.a();

  std::vector<can::TxQueue::Entry> tx(static_cast<std::size_t>(std::max(1, o.tx_capacity)));
  // The service channel on 0x7A0 / 0x7A8: reads of the running configuration and diagnostics.
  PipelineConfig live_config = pipeline->config();
  std::unique_ptr<ServiceChannel> service;
  RunConfigStore config_store;
  if (!o.no_service) {
    ServiceChannelOptions so;
    so.model = model;
    so.arena_bytes = pipeline->arena_region().size();
    so.settings = run_settings;
    if (!o.config.empty()) {
      config_store.store.path = o.config;
      config_store.store.deployment = *deployment;
      config_store.live = &live_config;
      so.persist = &PersistChangedFields;
      so.persist_ctx = &config_store;
    }
    service = std::make_unique<ServiceChannel>();
    if (Status ch = service->Init(live_config, so); !ch.ok()) return Fail("service channel", ch);
    config_store.live_settings = &service->handler().settings();
  }
  // Live: the session's frame 0 is due when the loop starts, not when the process did (opening
  // the session, the bus and the service channel takes a while on a small board, and the
  // frames would start late). The first heartbeat goes out in the first Tick, at that time:
  // a hand that starts its time line there (graspwatch handsim) runs in step with the frames.
  if (live && replay) {
    const std::int64_t start = steady.NowUs();
    source.reset(new SessionFrameSource(replay->reader(), start, o.frames));
    if (o.time_scale != 1.0) source = std::make_unique<ScaledFrameSource>(std::move(source), start, o.time_scale);
  }
  RunLoop loop;
  if (!real_time) manual.Set(t0);
  st = loop.Init(cfg, *pipeline, *model, *bus, *source, clock, tx);
  if (!st.ok()) return Fail("", st);
  if (!loopback) loop.set_observer(&sent);  // a log input has no listener: what was sent is the output
  if (recovery) {
    st = loop.AttachRecovery(recovery.get());
    if (!st.ok()) return Fail("", st);
  }
  if (service) loop.set_service(service.get());

  if (!o.quiet)
    std::fprintf(stderr, "graspwatch run: %s joints (%s) on %s, %s source, stale after %.0f ms, %s clock, sensor stalled "
                 "after %.0f ms\n",
                 JointInputName(cfg.joints), live ? "bus" : (o.can_log.empty() ? "simulated hand" : o.can_log.c_str()),
                 live ? o.can.c_str() : (o.can_log.empty() ? "loopback" : "log"),
                 !o.sensor.empty() ? o.sensor.c_str() : o.session.empty() ? "simulated" : o.session.c_str(), o.stale_ms,
                 real_time ? "real" : "simulated", static_cast<double>(cfg.stall_us) * 1e-3);
  // Under systemd (Type=notify, WatchdogSec; board/systemd/graspwatch.service): ready now, a
  // keep-alive from the loop (rate-limited to a quarter of the interval), stopping at the end.
  // Not under systemd ($NOTIFY_SOCKET unset) every call is a no-op.
  Result<sysd::Notifier> notify = sysd::Notifier::FromEnvironment();
  if (!notify.ok()) {
    std::fprintf(stderr, "graspwatch run: systemd notification off: %s\n", notify.status().message());
    notify = sysd::Notifier();
  }
  if (Status ns = notify->Ready("supervising on the bus"); !ns.ok())
    std::fprintf(stderr, "graspwatch run: READY=1 not sent: %s\n", ns.message());
  const std::int64_t wall_start = steady.NowUs();
  std::int64_t end_at = kNeverUs;
  std::signal(SIGINT, OnRunStopSignal);
  std::signal(SIGTERM, OnRunStopSignal);
  while (!g_run_stop) {
    notify->MaybeWatchdog(steady.NowUs()).IgnoreError();  // a lost keep-alive shows as a watchdog restart
    std::int64_t due = std::min(loop.NextDueUs(), hand.NextDueUs());
    if (paced) due = std::min(due, paced->NextDueUs());
    if (real_time) {
      const std::int64_t now = clock.NowUs();
      if (due > now) std::this_thread::sleep_for(std::chrono::microseconds(std::min<std::int64_t>(due - now, 1000)));
    } else if (due != kNeverUs && due > manual.now()) {
      manual.Set(due);
    } else if (due == kNeverUs) {
      manual.Advance(1000);
    }
    hand.Publish(clock.NowUs(), pair.b());
    st = loop.Tick();
    if (!st.ok()) return Fail("", st, 1);
    if (!joint_error.ok()) return Fail("session joints", joint_error, 1);
    if (loopback) {
      can::BusFrame f;
      bool got = true;
      while (pair.b().Receive(f, got).ok() && got) sink.Frame(f.ToClassic(), f.t_us);
    }
    // The source is done: one more heartbeat period for the queue to drain, then stop.
    if (source->AtEnd() && end_at == kNeverUs) end_at = clock.NowUs() + cfg.status_period_us;
    if (loop.done() || clock.NowUs() >= end_at) break;
  }
  notify->Stopping().IgnoreError();  // best effort: systemd also sees the exit
  if (!sink.Close()) return Fail("", Unavailable("write error on %s", o.tx_log.c_str()), 1);

  const RunCounters& c = loop.counters();
  const can::TxQueue& q = loop.tx();
  if (!o.quiet) {
    std::printf("graspwatch run: %llu frames, %llu processed, %llu stale (not processed), %llu in maintenance, "
                "%llu overloaded; %llu events, %llu measurements, %llu status out; status errors seen: %s\n",
                static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.processed),
                static_cast<unsigned long long>(c.stale_frames), static_cast<unsigned long long>(c.maintenance_frames),
                static_cast<unsigned long long>(c.overload_frames),
                static_cast<unsigned long long>(c.events), static_cast<unsigned long long>(c.measurements),
                static_cast<unsigned long long>(c.status_frames), ErrorNames(loop.errors_seen()).c_str());
    std::printf("  tx: %llu sent, %llu refused by the bus (retried), queue high water %zu/%zu, dropped: event %llu, "
                "status %llu, measurement %llu, other %llu\n",
                static_cast<unsigned long long>(c.tx_sent), static_cast<unsigned long long>(c.tx_refused),
                q.high_water(), q.capacity(),
                static_cast<unsigned long long>(q.counters(can::TxClass::kEvent).dropped()),
                static_cast<unsigned long long>(q.counters(can::TxClass::kStatus).dropped()),
                static_cast<unsigned long long>(q.counters(can::TxClass::kMeasurement).dropped()),
                static_cast<unsigned long long>(q.counters(can::TxClass::kOther).dropped()));
    const JointTrackCounters& j = loop.joints().counters();
    std::printf("  joints: %llu samples, %llu decode errors, %llu of the other input; rx %llu frames "
                "(%llu error frames); output decoded: %llu events, %llu status, %llu decode errors\n",
                static_cast<unsigned long long>(j.samples), static_cast<unsigned long long>(j.decode_errors),
                static_cast<unsigned long long>(j.other_input), static_cast<unsigned long long>(c.rx_frames),
                static_cast<unsigned long long>(c.rx_error_frames), static_cast<unsigned long long>(sink.events_),
                static_cast<unsigned long long>(sink.status_), static_cast<unsigned long long>(sink.decode_errors_));
    // The bus's own counts and what the loop cost (the board test bounds its CPU under load).
    const can::BusCounters& b = bus->counters();
    rusage ru{};
    (void)getrusage(RUSAGE_SELF, &ru);
    const double cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
    const double wall_s = static_cast<double>(steady.NowUs() - wall_start) * 1e-6;
    std::printf("  bus %s: rx %llu, tx %llu, rx dropped %llu, tx dropped %llu, error frames %llu (bus-off %llu, "
                "passive %llu, warning %llu, overflow %llu, restarted %llu), reopened %llu; cpu %.2f s in %.2f s\n",
                bus->name(), static_cast<unsigned long long>(b.rx_frames), static_cast<unsigned long long>(b.tx_frames),
                static_cast<unsigned long long>(b.rx_dropped), static_cast<unsigned long long>(b.tx_dropped),
                static_cast<unsigned long long>(b.error_frames), static_cast<unsigned long long>(b.bus_off),
                static_cast<unsigned long long>(b.error_passive), static_cast<unsigned long long>(b.error_warning),
                static_cast<unsigned long long>(b.rx_overflow), static_cast<unsigned long long>(b.restarted),
                static_cast<unsigned long long>(live ? socket.reopened() : 0), cpu_s, wall_s);
    std::printf("  sensor: %llu stalls (no frame for %.0f ms)", static_cast<unsigned long long>(c.stalls),
                static_cast<double>(loop.stall_us()) * 1e-3);
    if (const FrameWatchdog* wd = loop.watchdog()) {
      const WatchdogCounters& w = wd->counters();
      std::printf("; watchdog: %llu attempts, %llu stream stops (%llu failed), %llu resets (%llu failed), %llu stream "
                  "starts (%llu failed), %llu recoveries, last back-off %lld ms, longest attempt %.1f ms",
                  static_cast<unsigned long long>(w.recovery_attempts), static_cast<unsigned long long>(w.stream_stops),
                  static_cast<unsigned long long>(w.stream_stop_failures), static_cast<unsigned long long>(w.resets),
                  static_cast<unsigned long long>(w.reset_failures), static_cast<unsigned long long>(w.stream_starts),
                  static_cast<unsigned long long>(w.stream_start_failures), static_cast<unsigned long long>(w.recoveries),
                  static_cast<long long>(w.last_backoff_us / 1000), static_cast<double>(loop.longest_recovery_us()) * 1e-3);
      if (recovery) {
        std::printf("; reset: %s", recovery->reset_name().c_str());
        if (!recovery->last_error().empty()) std::printf("; last failure: %s", recovery->last_error().c_str());
      }
    }
    std::printf("\n");
  }
  return 0;
}

}  // namespace

void AddRunCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "The board's run loop: joints in over CAN, events and status out over CAN");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("--can", o->can, "SocketCAN interface (e.g. can0): joints in, frames out, real time");
  cmd->add_option("--can-log", o->can_log, "candump log as the bus input (joints), on the source's time line");
  cmd->add_option("--tx-log", o->tx_log, "write the module's output frames as a candump -l log");
  cmd->add_option("--session", o->session, "frames from a recorded session (folder or .gwrec)");
  cmd->add_flag("--sim", o->sim, "frames from the simulator (the default)");
  cmd->add_option("--sensor", o->sensor, "frames from an OpenNI2 sensor: device URI (graspwatch sensors lists them), "
                                         "FILE.oni, or 'first' (the first device)");
  AddSimOptions(cmd, o->sim_opt);
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)");
  cmd->add_option("--joint-frames", o->joints, "joint input: generic (GW_JOINTS) or allegro (FINGER_POSE)")
      ->capture_default_str()
      ->check(CLI::IsMember({"generic", "allegro"}));
  cmd->add_option("--stale-ms", o->stale_ms, "joint samples older than this are stale")->capture_default_str();
  cmd->add_option("--time-scale", o->time_scale,
                  "with --session on --can: play the session this many times slower than recorded (a board slower "
                  "than the camera, e.g. emulated); the joints' stale rule stays in real time")
      ->capture_default_str();
  cmd->add_option("--tx-capacity", o->tx_capacity, "TX queue capacity, frames")->capture_default_str()->check(CLI::Range(1, 4096));
  cmd->add_flag("--realtime", o->realtime, "pace the simulated sensor and bus by the real clock");
  cmd->add_flag("--no-service", o->no_service, "do not answer service requests (0x7A0)");
  cmd->add_flag("--print-frames", o->print_frames, "print every output frame as a candump line");
  cmd->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  cmd->callback([o, cmd, &exit_code] {
    // --frames (from the simulator's options) also limits a session, when given.
    o->frames = cmd->count("--frames") > 0 ? o->sim_opt.frames : 0;
    exit_code = Run(*o);
  });
}

}  // namespace gw::cli
