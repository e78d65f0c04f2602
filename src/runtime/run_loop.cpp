#include "runtime/run_loop.h"

#include <algorithm>

namespace gw {

Status RunLoop::Init(const RunLoopConfig& cfg, Pipeline& pipeline, const HandModel& model, can::CanBus& bus,
                     FrameSource& source, LoopClock& clock, std::span<can::TxQueue::Entry> tx_storage) {
  initialized_ = false;
  if (cfg.stale_us <= 0 || cfg.status_period_us <= 0 || cfg.frame_period_us <= 0 || cfg.stall_us <= 0) {
    return InvalidArgument("run loop: stale, status, frame and stall periods must be positive");
  }
  if (!(cfg.stall_scale > 0.0)) return InvalidArgument("run loop: stall_scale must be positive");
  if (cfg.max_rx_per_tick <= 0) return InvalidArgument("run loop: max_rx_per_tick must be positive");
  if (cfg.service_request_id > can::kMaxStandardId) {
    return InvalidArgument("run loop: service request id 0x%X is not an 11-bit id", cfg.service_request_id);
  }
  GW_RETURN_IF_ERROR(joints_.Configure(cfg.plan, cfg.joints, model));
  GW_RETURN_IF_ERROR(tx_.Init(tx_storage, cfg.plan));
  cfg_ = cfg;
  pipeline_ = &pipeline;
  bus_ = &bus;
  source_ = &source;
  clock_ = &clock;
  bus_output_ = BusOutput(cfg.plan);
  status_seq_ = can::E2eSender();
  state_ = can::ModuleState::kStarting;
  counters_ = RunCounters{};
  start_us_ = clock.NowUs();
  last_frame_us_ = start_us_;
  // The first heartbeat goes out on the first Tick: a listener learns at once that we are up.
  next_status_us_ = start_us_;
  frame_times_n_ = 0;
  frame_times_head_ = 0;
  window_stale_ = false;
  window_overload_ = false;
  can_at_status_ = CanErrorSnapshot();
  skipped_at_status_ = source.skipped();
  errors_seen_ = 0;
  in_maintenance_ = false;
  stalled_ = false;
  actions_ = nullptr;
  longest_recovery_us_ = 0;
  applied_generation_ = service_ != nullptr ? service_->config_generation() : 0;
  drifted_ = false;
  last_drift_ = DriftReading{};
  for (std::uint64_t& ns : out_.stage_ns) ns = 0;
  initialized_ = true;
  return Status::Ok();
}

WatchdogConfig RunLoop::WatchdogSettings() const {
  WatchdogConfig w;
  w.stall_us = cfg_.stall_us;
  w.backoff_initial_us = cfg_.recovery_backoff_us;
  w.backoff_max_us = cfg_.recovery_backoff_max_us;
  return w;
}

Status RunLoop::AttachRecovery(SensorActions* actions) {
  if (!initialized_) return FailedPrecondition("run loop: Init before AttachRecovery");
  actions_ = nullptr;
  if (actions == nullptr) return Status::Ok();
  GW_RETURN_IF_ERROR(watchdog_.Init(WatchdogSettings(), *actions, clock_->NowUs()));
  actions_ = actions;
  longest_recovery_us_ = 0;
  return Status::Ok();
}

RunLoop::BusErrorSnapshot RunLoop::CanErrorSnapshot() const {
  BusErrorSnapshot s;
  if (bus_ != nullptr) {
    const can::BusCounters& c = bus_->counters();
    s.bus = c.error_frames + c.bus_off + c.error_passive + c.error_warning + c.rx_overflow + c.rx_dropped +
            c.tx_dropped;
  }
  s.tx = counters_.tx_refused + counters_.tx_errors + tx_.dropped();
  s.rx = counters_.rx_failures + counters_.rx_error_frames;
  return s;
}

Status RunLoop::Tick() {
  if (!initialized_) return FailedPrecondition("run loop: Init first");
  ++counters_.ticks;
  const std::int64_t now = clock_->NowUs();
  DrainRx(now);
  GW_RETURN_IF_ERROR(FollowMaintenance());

  SensorFrame frame;
  bool got = false;
  if (!source_->AtEnd()) {
    const Status s = source_->Next(now, frame, got);
    if (!s.ok()) return s;
  }
  if (got) GW_RETURN_IF_ERROR(HandleFrame(frame, now));
  const bool drift_onset = PollDrift(now);

  // The stall is reported when it begins, not at the next period (issue #6: the bit within
  // sensor.stall_ms of the last frame, where a 100 ms period alone would add up to 100 ms).
  const bool stalled = now - last_frame_us_ >= cfg_.stall_us;
  const bool stall_onset = stalled && !stalled_;
  stalled_ = stalled;
  if (stall_onset) ++counters_.stalls;
  const bool status_due = now >= next_status_us_ || stall_onset || drift_onset;

  if (service_ != nullptr) {
    ShowDiagnostics();
    service_->SetState(state_);
    service_->Tick(now);
    // Only into free slots, less one for the status this Tick may still queue: a higher-priority
    // frame evicting a frame from the middle of an ISO-TP transfer would break the transfer
    // (the endpoint keeps what is not taken for the next Tick).
    const std::size_t reserve = status_due ? 1 : 0;
    const std::size_t room = tx_.capacity() - tx_.size();
    const std::size_t budget = room > reserve ? room - reserve : 0;
    can::CanFrame f;
    for (std::size_t i = 0; i < budget && service_->PopTx(f, now); ++i) Queue(f, now);
  }

  if (now >= next_status_us_) {
    SendStatus(now);
    next_status_us_ += cfg_.status_period_us;
    if (next_status_us_ <= now) {
      // The loop was away for more than a period: count the slots, then keep the phase of now.
      const std::int64_t missed = (now - next_status_us_) / cfg_.status_period_us + 1;
      counters_.status_slots_missed += static_cast<std::uint64_t>(missed);
      next_status_us_ += missed * cfg_.status_period_us;
    }
  } else if (stall_onset || drift_onset) {
    SendStatus(now);  // out of the period, which keeps its phase
  }
  FlushTx(now);
  TickRecovery(now);
  return Status::Ok();
}

bool RunLoop::PollDrift(std::int64_t now_us) {
  if (drift_ == nullptr) return false;
  DriftReading r;
  if (!drift_->Poll(r)) return false;
  ++counters_.drift_checks;
  if (!r.board_seen) {
    // The hand in front of the board is not a rig that came back (nor one that moved).
    ++counters_.drift_unseen;
    return false;
  }
  last_drift_ = r;
  if (!r.drifted) {
    drifted_ = false;  // re-armed: the next drift is a new episode
    return false;
  }
  if (drifted_) return false;  // one event per episode
  drifted_ = true;
  const BusOutputResult sent = bus_output_.EncodeDrift(r.frame, [&](const can::CanFrame& cf, BusFrameKind) {
    ++counters_.drift_events;
    ++counters_.events;
    Queue(cf, now_us);
  });
  counters_.encode_errors += sent.errors;
  return true;
}

void RunLoop::TickRecovery(std::int64_t now_us) {
  // A file played out is not a stalled sensor; nothing to recover.
  if (actions_ == nullptr || source_->AtEnd()) return;
  const std::uint64_t attempts = watchdog_.counters().recovery_attempts;
  watchdog_.Tick(now_us);
  if (watchdog_.counters().recovery_attempts != attempts) {
    longest_recovery_us_ = std::max(longest_recovery_us_, clock_->NowUs() - now_us);
  }
}

void RunLoop::ApplySettings(const RunSettings& settings) {
  ++counters_.settings_applied;
  cfg_.stall_us = static_cast<std::int64_t>(static_cast<double>(settings.sensor.stall_ms) * 1000.0 * cfg_.stall_scale);
  // The handler validated the settings, and the back-off times were valid at AttachRecovery.
  if (actions_ != nullptr) (void)watchdog_.Reconfigure(WatchdogSettings());
  if (drift_ != nullptr) drift_->Apply(settings);
}

Status RunLoop::FollowMaintenance() {
  const bool want = service_ != nullptr && service_->maintenance();
  if (want == in_maintenance_) return Status::Ok();
  in_maintenance_ = want;
  if (want) {
    ++counters_.maintenance_entered;
    state_ = can::ModuleState::kMaintenance;
    return Status::Ok();
  }
  state_ = can::ModuleState::kIdle;
  if (service_ == nullptr || service_->config_generation() == applied_generation_) return Status::Ok();
  applied_generation_ = service_->config_generation();
  if (const RunSettings* settings = service_->written_settings()) ApplySettings(*settings);
  const PipelineConfig* written = service_->written_config();
  if (written == nullptr) return Status::Ok();
  // The calibration is not the service's to write: it stays what the pipeline runs with.
  PipelineConfig next = *written;
  const PipelineConfig previous = pipeline_->config();
  next.camera_T_base = previous.camera_T_base;
  if (pipeline_->Rebuild(next).ok()) {
    ++counters_.rebuilds;
    return Status::Ok();
  }
  ++counters_.rebuild_failures;
  const Status back = pipeline_->Rebuild(previous);
  if (!back.ok()) return Status(back.code(), "run loop: the pipeline cannot be rebuilt: %s", back.message());
  return Status::Ok();
}

void RunLoop::ShowDiagnostics() {
  LoopDiagnostics d;
  d.stage_ns = out_.stage_ns;
  d.signature = pipeline_->signature().values();
  d.counters = &counters_;
  d.tx_dropped = tx_.dropped();
  d.bus_errors = CanErrorSnapshot().bus;
  d.source_skipped = source_->skipped();
  d.watchdog = actions_ != nullptr ? &watchdog_.counters() : nullptr;
  service_->Observe(d);
}

void RunLoop::DrainRx(std::int64_t now_us) {
  for (int i = 0; i < cfg_.max_rx_per_tick; ++i) {
    can::BusFrame bf;
    bool got = false;
    const Status s = bus_->Receive(bf, got);
    if (!s.ok()) {
      ++counters_.rx_failures;
      // kDataLoss (a malformed log line) is skipped by the bus; anything else: try next Tick.
      if (s.code() == StatusCode::kDataLoss) continue;
      return;
    }
    if (!got) return;
    ++counters_.rx_frames;
    if (bf.error) {
      ++counters_.rx_error_frames;
      continue;
    }
    if (!bf.IsClassicData()) {
      ++counters_.rx_not_classic;
      continue;
    }
    const can::CanFrame f = bf.ToClassic();
    if (!f.extended && f.id == cfg_.service_request_id) {
      if (service_ == nullptr) {
        ++counters_.service_unrouted;
        continue;
      }
      ++counters_.service_frames;
      if (!service_->OnFrame(f, now_us).ok()) ++counters_.service_errors;
      continue;
    }
    // The joint sample's age counts from when this loop saw it (the loop clock), not from the
    // bus's timestamp, which may be on another clock (kernel, log file).
    can::Received r;
    (void)joints_.Receive(f, now_us, r);  // rejections are counted by the track / receiver
  }
}

Status RunLoop::HandleFrame(const SensorFrame& f, std::int64_t now_us) {
  ++counters_.frames;
  last_frame_us_ = now_us;
  if (actions_ != nullptr) watchdog_.OnFrame(now_us);
  // Before the pipeline: the check may take this frame (a copy, when its checker is idle).
  if (drift_ != nullptr) drift_->Offer(f, now_us);
  frame_times_[frame_times_head_] = now_us;
  frame_times_head_ = (frame_times_head_ + 1) % kFpsWindow;
  if (frame_times_n_ < kFpsWindow) ++frame_times_n_;

  RunFrame rf;
  rf.frame = &f;
  rf.joint_age_us = joints_.Age(now_us);
  if (in_maintenance_) {
    ++counters_.maintenance_frames;
    if (observer_ != nullptr) observer_->OnFrame(rf);
    return Status::Ok();
  }
  if (joints_.Stale(now_us, cfg_.stale_us)) {
    // No events from stale kinematics: the frame is not shown to the monitor at all.
    ++counters_.stale_frames;
    window_stale_ = true;
    if (observer_ != nullptr) observer_->OnFrame(rf);
    return Status::Ok();
  }
  if (!pipeline_->CheckJoints(joints_.joints()).ok()) {
    // A sample no hand can have (corrupt, or another hand's): no pose and no events from it;
    // the status reports the joints as unusable, as stale ones.
    ++counters_.refused_frames;
    window_stale_ = true;
    if (observer_ != nullptr) observer_->OnFrame(rf);
    return Status::Ok();
  }
  const std::int64_t t0 = clock_->NowUs();
  const Status s = pipeline_->Process(FrameInput{f.index, f.depth, f.rgb, joints_.joints()}, out_);
  const std::int64_t t1 = clock_->NowUs();
  if (!s.ok()) return Status(s.code(), "frame %u: %s", f.index, s.message());
  ++counters_.processed;
  if (t1 - t0 > cfg_.frame_period_us) {
    ++counters_.overload_frames;
    window_overload_ = true;
  }
  // A grasp that ended this frame reset the pipeline: idle again, until the next touch.
  if (out_.grasp_ended) ++counters_.grasps_ended;
  state_ = out_.touched ? can::ModuleState::kSupervising : can::ModuleState::kIdle;

  const BusOutputResult sent =
      bus_output_.Encode(out_.measurements, out_.events, [&](const can::CanFrame& cf, BusFrameKind kind) {
        ++(kind == BusFrameKind::kMeasurement ? counters_.measurements : counters_.events);
        Queue(cf, now_us);
      });
  counters_.encode_errors += sent.errors;
  rf.processed = true;
  rf.out = &out_;
  if (observer_ != nullptr) observer_->OnFrame(rf);
  return Status::Ok();
}

void RunLoop::Queue(const can::CanFrame& f, std::int64_t now_us) {
  // A refusal or an eviction is counted by the queue (per class); nothing else to do here.
  if (tx_.Push(f).ok() && observer_ != nullptr) observer_->OnQueued(f, now_us);
}

std::uint8_t RunLoop::ErrorBits(std::int64_t now_us) const {
  std::uint8_t bits = 0;
  if (now_us - last_frame_us_ >= cfg_.stall_us) bits |= can::kErrorSensorStalled;
  if (window_stale_ || joints_.Stale(now_us, cfg_.stale_us)) bits |= can::kErrorJointsStale;
  const BusErrorSnapshot c = CanErrorSnapshot();
  if (c.bus != can_at_status_.bus || c.tx != can_at_status_.tx || c.rx != can_at_status_.rx) bits |= can::kErrorCan;
  if (window_overload_ || source_->skipped() != skipped_at_status_) bits |= can::kErrorOverload;
  if (drifted_) bits |= can::kErrorCalibrationDrift;
  return bits;
}

float RunLoop::fps(std::int64_t now_us) const {
  if (frame_times_n_ < 2 || now_us - last_frame_us_ >= cfg_.stall_us) return 0.0f;
  const int newest = (frame_times_head_ + kFpsWindow - 1) % kFpsWindow;
  const int oldest = (frame_times_head_ + kFpsWindow - frame_times_n_) % kFpsWindow;
  const std::int64_t span = frame_times_[newest] - frame_times_[oldest];
  if (span <= 0) return 0.0f;
  return static_cast<float>(static_cast<double>(frame_times_n_ - 1) * 1e6 / static_cast<double>(span));
}

void RunLoop::SendStatus(std::int64_t now_us) {
  can::StatusMessage msg;
  msg.state = state_;
  msg.fps = std::clamp(fps(now_us), 0.0f, 655.35f);
  msg.errors = ErrorBits(now_us);
  const std::int64_t up = (now_us - start_us_) / 1'000'000;
  msg.uptime_s = static_cast<std::uint32_t>(std::clamp<std::int64_t>(up, 0, can::kMaxUptime));
  can::CanFrame cf;
  if (can::EncodeStatus(msg, status_seq_.Next(), cfg_.plan.status, cf).ok()) {
    ++counters_.status_frames;
    Queue(cf, now_us);
  } else {
    ++counters_.encode_errors;
  }
  errors_seen_ = static_cast<std::uint8_t>(errors_seen_ | msg.errors);
  window_stale_ = false;
  window_overload_ = false;
  can_at_status_ = CanErrorSnapshot();
  skipped_at_status_ = source_->skipped();
}

void RunLoop::FlushTx(std::int64_t now_us) {
  while (const can::CanFrame* f = tx_.Front()) {
    const Status s = bus_->Send(can::BusFrame::FromClassic(*f, now_us));
    if (s.code() == StatusCode::kUnavailable) {
      ++counters_.tx_refused;  // kept at the head of the queue: retried next Tick
      return;
    }
    if (s.ok()) {
      ++counters_.tx_sent;
      if (observer_ != nullptr) observer_->OnSent(*f, now_us);
    } else {
      ++counters_.tx_errors;
    }
    tx_.Pop();
  }
}

std::int64_t RunLoop::NextDueUs() const {
  return std::min(source_->NextDueUs(), next_status_us_);
}

}  // namespace gw
