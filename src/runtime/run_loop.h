#pragma once
/// \file
/// RunLoop: what the board runs (`graspwatch run`). One CanBus carries the kinematics in and
/// the module's frames out; a FrameSource delivers depth (+ colour) frames:
///
///   bus RX ─▶ JointTrack (GW_JOINTS or Allegro FINGER_POSE; latest sample + receive time)
///          └▶ service request id ─▶ ServicePort (optional)
///   FrameSource ─▶ joint age <= stale_us ? ─▶ Pipeline ─▶ GW_MEASUREMENT, GW_EVENT ─┐
///                 └ else: counted, not processed (no events from stale kinematics) │
///   every status_period_us: GW_STATUS (state, fps, error bits, uptime) ───────────────┤
///   ServicePort::PopTx ───────────────────────────────────────────────────────────────┤
///                                                            TxQueue (priority) ─▶ bus.Send
///
/// Status error bits (protocol/status_frame.h), each about the time since the previous status:
///  - kErrorSensorStalled: no depth frame for stall_us (sensor.stall_ms, 200 ms; also before
///    the first frame; the frame watchdog's rule too). The Tick that first sees it sends a
///    status at once (out of the period, counted in stalls), so the bit is on the bus within
///    stall_us + one Tick of the last frame; it clears with the first status after a frame;
///  - kErrorJointsStale: the latest joint sample is older than stale_us (or none yet), or a
///    frame was skipped as stale in the window;
///  - kErrorCan: the bus's error counters (error frames, bus-off, error passive/warning,
///    overflow, rx/tx dropped) grew, a Receive failed, Send refused a frame or the TX queue
///    dropped one;
///  - kErrorOverload: a frame took longer than frame_period_us to process (loop clock), or the
///    source skipped frames that came due while the loop was busy;
///  - kErrorCalibrationDrift: the latest drift check (DriftMonitor, optional: set_drift) that
///    saw the marker board found its camera_T_base off the rig; set until a check finds it
///    within the limits again.
/// Drift check (issue #19): every frame taken is offered to the DriftMonitor (it copies it
/// only when its checker is idle and a check is due; never blocks, never allocates), and the
/// monitor is polled once per Tick. A check that says drifted while none did before queues one
/// calibration-drift GW_EVENT (BusOutput::EncodeDrift) and sends a status at once (out of the
/// period, as a stall onset); further drifted checks send nothing until a check within the
/// limits re-arms it. Checks that did not see the board change nothing.
/// A Send refused with kUnavailable leaves the frame queued (retried next Tick; the queue's
/// capacity bounds what waits, its evictions and rejections are the drop counts); any other
/// Send error removes the frame and counts it in tx_errors.
/// Maintenance (issue #4): while the service port holds maintenance() the state is
/// kMaintenance and depth frames are taken but not processed (no events, no measurements;
/// counted in maintenance_frames). On leaving it, a configuration written meanwhile
/// (config_generation() moved) comes into force: the pipeline is rebuilt in place
/// (Pipeline::Rebuild over its start-up memory; the only time it is rebuilt); should that fail,
/// the previous configuration is rebuilt and the failure counted (rebuild_failures). The state
/// is then kIdle until the next processed frame.
/// Run settings (protocol/run_settings.h) written meanwhile come into force at the same moment
/// (written_settings(): stall_us = sensor.stall_ms x stall_scale, also the watchdog's).
/// Sensor recovery (issue #6, optional: AttachRecovery): a FrameWatchdog over the caller's
/// SensorActions (openni2/openni2_frame_source.h: an OpenNI2 sensor's stream stop / USB reset /
/// stream start), told of every frame taken and ticked at the end of every Tick, after the TX
/// flush, on the loop's thread: the heartbeat with the stalled bit is on the bus before an
/// attempt runs, and no attempt runs while a frame is being processed (attempts run only when
/// no frame came for stall_us; the actions block the loop for as long as they take, the longest
/// in longest_recovery_us()). Not ticked once the source is at its end (a file played out).
/// Diagnostics: every Tick the port is shown the latest processed frame's stage timings, the
/// pipeline's signature histogram, the loop's counters and the watchdog's (ServicePort::Observe).
/// Service frames go only into free TX slots (less one for a due status), so no frame of ours
/// evicts one from the middle of an ISO-TP transfer.
/// Time comes only from the injected LoopClock, so tests are deterministic.
/// Memory: the TX queue on the caller's span, the pipeline's arena (the caller's); the loop
/// itself (watchdog included) allocates nothing after Init (checked in run_loop_test with
/// core/alloc_counter.h).
/// Tick is O(RX frames drained + one pipeline frame + TX queue capacity^2) (+ one frame copied
/// when a drift check takes it).

#include <cstdint>
#include <limits>
#include <span>

#include "app/pipeline.h"
#include "runtime/joint_track.h"
#include "protocol/can_bus.h"
#include "protocol/run_settings.h"
#include "protocol/status_frame.h"
#include "protocol/tx_queue.h"
#include "runtime/bus_output.h"
#include "runtime/frame_watchdog.h"

namespace gw {

inline constexpr std::int64_t kNeverUs = std::numeric_limits<std::int64_t>::max();

/// Microseconds on one monotonic time line (real or simulated).
class LoopClock {
 public:
  virtual ~LoopClock() = default;
  [[nodiscard]] virtual std::int64_t NowUs() = 0;
};

/// A clock the caller sets; optionally it moves on by `advance_per_read` at every read (a
/// test's way to make work take time).
class ManualLoopClock final : public LoopClock {
 public:
  [[nodiscard]] std::int64_t NowUs() override {
    const std::int64_t t = now_;
    now_ += advance_per_read_;
    return t;
  }
  void Set(std::int64_t t_us) { now_ = t_us; }
  void Advance(std::int64_t dt_us) { now_ += dt_us; }
  void set_advance_per_read(std::int64_t dt_us) { advance_per_read_ = dt_us; }
  [[nodiscard]] std::int64_t now() const { return now_; }

 private:
  std::int64_t now_ = 0;
  std::int64_t advance_per_read_ = 0;
};

/// One depth (+ colour) frame as a source delivers it.
struct SensorFrame {
  std::uint32_t index = 0;
  std::int64_t t_us = 0;                 ///< capture time on the loop clock
  std::span<const std::uint16_t> depth;  ///< valid until the source's next Next()
  std::span<const std::uint8_t> rgb;     ///< empty: no colour
};

/// The sensor side: the simulator, a recorded session, a camera.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// OK + got: the newest frame captured at or before now_us (older ones not yet taken are
  /// skipped and counted in skipped()). OK + !got: none due. Errors: the source's (fatal).
  [[nodiscard]] virtual Status Next(std::int64_t now_us, SensorFrame& out, bool& got) = 0;
  /// No frame will ever come again.
  [[nodiscard]] virtual bool AtEnd() const = 0;
  /// When the next frame is due (kNeverUs: unknown or at the end), for a simulated clock.
  [[nodiscard]] virtual std::int64_t NextDueUs() const { return kNeverUs; }
  /// Frames passed over because a newer one was due when Next was called.
  [[nodiscard]] virtual std::uint64_t skipped() const { return 0; }
};

struct RunCounters;

/// What the loop shows the service port each Tick (views valid during the call).
struct LoopDiagnostics {
  std::span<const std::uint64_t> stage_ns;  ///< FrameOutput::stage_ns of the latest processed frame
  std::span<const float> signature;         ///< the pipeline's current signature histogram
  const RunCounters* counters = nullptr;
  std::uint64_t tx_dropped = 0;      ///< TX queue drops (evicted + rejected)
  std::uint64_t bus_errors = 0;      ///< the bus's error counters, summed
  std::uint64_t source_skipped = 0;  ///< frames the source passed over
  const WatchdogCounters* watchdog = nullptr;  ///< the sensor recovery's (null: none attached)
};

/// The seam for the service channel (service/service_channel.h wraps service/service_endpoint.h):
/// request frames go to OnFrame, responses come back through PopTx into the TX queue.
/// Implementations must not allocate per frame.
class ServicePort {
 public:
  virtual ~ServicePort() = default;
  /// One request frame (id RunLoopConfig::service_request_id). Errors are counted, not fatal.
  [[nodiscard]] virtual Status OnFrame(const can::CanFrame& frame, std::int64_t now_us) = 0;
  virtual void Tick(std::int64_t now_us) = 0;
  /// Next response frame, false when none.
  virtual bool PopTx(can::CanFrame& out, std::int64_t now_us) = 0;
  /// The module state the loop reports (kMaintenance may come from the service side: state()).
  virtual void SetState(can::ModuleState state) = 0;
  /// True while the service side holds the module in maintenance (frames not processed).
  [[nodiscard]] virtual bool maintenance() const { return false; }
  /// Moves with every accepted configuration write; the loop rebuilds the pipeline from
  /// written_config() when it leaves maintenance and this moved.
  [[nodiscard]] virtual std::uint32_t config_generation() const { return 0; }
  /// The configuration the service side holds (null: none).
  [[nodiscard]] virtual const PipelineConfig* written_config() const { return nullptr; }
  /// The run settings the service side holds (null: none); taken with written_config().
  [[nodiscard]] virtual const RunSettings* written_settings() const { return nullptr; }
  /// Once per Tick: the diagnostics (copy what is needed; no allocation).
  virtual void Observe(const LoopDiagnostics& d) { (void)d; }
};

/// What one finished drift check found (host/drift_check.h measures it).
struct DriftReading {
  std::uint32_t frame = 0;  ///< the checked frame's index
  bool board_seen = false;  ///< false: the board was not measured (hidden, too few tags)
  bool drifted = false;     ///< beyond calibration.max_drift_mm / max_drift_deg
  float drift_mm = 0.0f;    ///< |t_board - t_rig|
  float drift_deg = 0.0f;   ///< angle of R_board · R_rigᵀ
};

/// The seam for the marker board's drift check (issue #19): the detection runs elsewhere (its
/// own thread, host/drift_check.h); the loop only offers frames and polls results, on its own
/// thread. Implementations must neither block nor allocate in Offer and Poll.
class DriftMonitor {
 public:
  virtual ~DriftMonitor() = default;
  /// Each frame the loop takes (processed or not; views valid during the call only).
  virtual void Offer(const SensorFrame& frame, std::int64_t now_us) = 0;
  /// A check finished since the previous Poll: true and `out`; else false.
  virtual bool Poll(DriftReading& out) = 0;
  /// Run settings written through the service channel, on leaving maintenance.
  virtual void Apply(const RunSettings& settings) { (void)settings; }
};

struct RunLoopConfig {
  can::CanIdPlan plan;
  JointInput joints = JointInput::kGeneric;
  std::int64_t stale_us = 50'000;          ///< joint sample older than this: stale
  std::int64_t status_period_us = 100'000; ///< GW_STATUS every 100 ms (>= 10 Hz)
  std::int64_t frame_period_us = 33'333;   ///< processing longer than this: overload
  std::int64_t stall_us = 200'000;         ///< no depth frame for this long: sensor stalled (sensor.stall_ms)
  /// A written sensor.stall_ms becomes stall_us = ms x 1000 x this (graspwatch run --time-scale:
  /// a session played that many times slower has that much longer frame gaps).
  double stall_scale = 1.0;
  std::int64_t recovery_backoff_us = 250'000;      ///< the watchdog's first back-off
  std::int64_t recovery_backoff_max_us = 8'000'000; ///< it doubles up to this
  std::uint32_t service_request_id = 0x7A0;
  int max_rx_per_tick = 256;               ///< frames drained per Tick (the rest wait)
};

struct RunCounters {
  std::uint64_t ticks = 0;
  std::uint64_t frames = 0;          ///< taken from the source
  std::uint64_t processed = 0;       ///< fed to the pipeline
  std::uint64_t stale_frames = 0;    ///< not fed: joints older than stale_us (or none yet)
  std::uint64_t refused_frames = 0;  ///< not fed: a joint value beyond the hand's limits
                                     ///< (Pipeline::CheckJoints); flagged as stale joints
  std::uint64_t maintenance_frames = 0;  ///< not fed: the service side holds maintenance
  std::uint64_t maintenance_entered = 0; ///< times the loop entered maintenance
  std::uint64_t rebuilds = 0;        ///< pipeline rebuilt with a written configuration
  std::uint64_t rebuild_failures = 0;///< a written configuration did not build (previous kept)
  std::uint64_t overload_frames = 0; ///< processed slower than frame_period_us
  std::uint64_t events = 0;          ///< events queued
  std::uint64_t grasps_ended = 0;    ///< grasps the pipeline ended (FrameOutput::grasp_ended: re-armed)
  std::uint64_t measurements = 0;    ///< measurements queued
  std::uint64_t status_frames = 0;   ///< status frames queued
  std::uint64_t status_slots_missed = 0;  ///< status periods that passed without a Tick
  std::uint64_t encode_errors = 0;   ///< a pipeline value the codec refused
  std::uint64_t tx_sent = 0;         ///< frames Send accepted
  std::uint64_t tx_refused = 0;      ///< Send said kUnavailable (frame kept, retried)
  std::uint64_t tx_errors = 0;       ///< Send failed otherwise (frame removed)
  std::uint64_t rx_frames = 0;       ///< frames Receive delivered
  std::uint64_t rx_error_frames = 0; ///< of them, bus error frames
  std::uint64_t rx_not_classic = 0;  ///< of them, FD / RTR frames (not ours; ignored)
  std::uint64_t rx_failures = 0;     ///< Receive returned an error
  std::uint64_t service_frames = 0;  ///< frames to the service port
  std::uint64_t service_errors = 0;  ///< OnFrame errors
  std::uint64_t service_unrouted = 0;///< service requests with no port attached
  std::uint64_t stalls = 0;          ///< times the sensor-stalled condition began
  std::uint64_t settings_applied = 0;///< written run settings taken on leaving maintenance
  std::uint64_t drift_checks = 0;    ///< drift checks finished (DriftMonitor::Poll)
  std::uint64_t drift_unseen = 0;    ///< of them, without the board
  std::uint64_t drift_events = 0;    ///< calibration-drift events queued (one per episode)
};

/// What the observer sees for each depth frame.
struct RunFrame {
  const SensorFrame* frame = nullptr;
  std::int64_t joint_age_us = kNeverUs;
  bool processed = false;              ///< false: skipped (stale joints / maintenance)
  const FrameOutput* out = nullptr;    ///< when processed
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void OnFrame(const RunFrame& f) = 0;
  /// Every frame the loop queued, when it queued it.
  virtual void OnQueued(const can::CanFrame& f, std::int64_t now_us) { (void)f, (void)now_us; }
  /// Every frame Send accepted.
  virtual void OnSent(const can::CanFrame& f, std::int64_t now_us) { (void)f, (void)now_us; }
};

class RunLoop {
 public:
  /// Binds everything (all must outlive the loop) and configures the joint input for `model`
  /// (the pipeline's). Errors: kInvalidArgument for a non-positive period/timeout, empty TX
  /// storage, the plan, or the model vs the joint input (JointTrack::Configure).
  [[nodiscard]] Status Init(const RunLoopConfig& cfg, Pipeline& pipeline, const HandModel& model,
                            can::CanBus& bus, FrameSource& source, LoopClock& clock,
                            std::span<can::TxQueue::Entry> tx_storage);
  /// Attach (or detach with nullptr) the service channel.
  void set_service(ServicePort* port) {
    service_ = port;
    applied_generation_ = port != nullptr ? port->config_generation() : 0;
  }
  void set_observer(RunObserver* observer) { observer_ = observer; }
  /// Attach (or detach with nullptr) the drift check; detaching clears its status bit.
  void set_drift(DriftMonitor* monitor) {
    drift_ = monitor;
    drifted_ = false;
  }
  /// The latest drift check that saw the board said drifted (the status bit).
  [[nodiscard]] bool drifted() const { return drifted_; }
  /// The latest such check's reading.
  [[nodiscard]] const DriftReading& last_drift() const { return last_drift_; }
  /// Sensor recovery: a FrameWatchdog (stall_us, recovery_backoff_us .. recovery_backoff_max_us)
  /// driving `actions` (outlives the loop), armed now (the first frame is due within stall_us);
  /// nullptr detaches. Call after Init. Errors: kFailedPrecondition before Init, the
  /// watchdog's kInvalidArgument (back-off times).
  [[nodiscard]] Status AttachRecovery(SensorActions* actions);

  /// One iteration: drain the bus, take at most one due frame (process it if the joints are
  /// fresh), service channel, status if due, send what the bus takes. Errors (fatal): the
  /// source's and the pipeline's (kInvalidArgument: the frame does not match the config),
  /// naming the frame. Everything else is counted.
  [[nodiscard]] Status Tick();

  /// The source is at its end and the TX queue is empty.
  [[nodiscard]] bool done() const { return source_->AtEnd() && tx_.empty(); }
  /// The earliest time something is due (next frame or status), for a simulated clock.
  [[nodiscard]] std::int64_t NextDueUs() const;

  /// The error bits as of now_us (what a status sent now would carry).
  [[nodiscard]] std::uint8_t ErrorBits(std::int64_t now_us) const;
  [[nodiscard]] can::ModuleState state() const { return state_; }
  /// Depth frames per second taken from the source over (up to) the last 16 frames.
  [[nodiscard]] float fps(std::int64_t now_us) const;
  [[nodiscard]] const RunCounters& counters() const { return counters_; }
  [[nodiscard]] const can::TxQueue& tx() const { return tx_; }
  [[nodiscard]] const JointTrack& joints() const { return joints_; }
  /// Error bits of every status sent so far, OR-ed.
  [[nodiscard]] std::uint8_t errors_seen() const { return errors_seen_; }
  /// The stall threshold in force (RunLoopConfig::stall_us, or the last written sensor.stall_ms).
  [[nodiscard]] std::int64_t stall_us() const { return cfg_.stall_us; }
  /// The sensor recovery's watchdog, null when none is attached.
  [[nodiscard]] const FrameWatchdog* watchdog() const { return actions_ != nullptr ? &watchdog_ : nullptr; }
  /// The longest recovery attempt (stop + reset + start), loop-clock microseconds.
  [[nodiscard]] std::int64_t longest_recovery_us() const { return longest_recovery_us_; }

 private:
  struct BusErrorSnapshot {
    std::uint64_t bus = 0, tx = 0, rx = 0;
  };
  void DrainRx(std::int64_t now_us);
  Status FollowMaintenance();
  void ApplySettings(const RunSettings& settings);
  WatchdogConfig WatchdogSettings() const;
  void TickRecovery(std::int64_t now_us);
  void ShowDiagnostics();
  Status HandleFrame(const SensorFrame& f, std::int64_t now_us);
  void Queue(const can::CanFrame& f, std::int64_t now_us);
  void SendStatus(std::int64_t now_us);
  void FlushTx(std::int64_t now_us);
  bool PollDrift(std::int64_t now_us);
  BusErrorSnapshot CanErrorSnapshot() const;

  static constexpr int kFpsWindow = 16;

  RunLoopConfig cfg_;
  Pipeline* pipeline_ = nullptr;
  can::CanBus* bus_ = nullptr;
  FrameSource* source_ = nullptr;
  LoopClock* clock_ = nullptr;
  ServicePort* service_ = nullptr;
  RunObserver* observer_ = nullptr;
  DriftMonitor* drift_ = nullptr;
  bool drifted_ = false;
  DriftReading last_drift_;
  JointTrack joints_;
  can::TxQueue tx_;
  BusOutput bus_output_{can::CanIdPlan{}};
  can::E2eSender status_seq_;
  FrameOutput out_;
  can::ModuleState state_ = can::ModuleState::kStarting;
  RunCounters counters_;
  std::int64_t start_us_ = 0;
  std::int64_t last_frame_us_ = 0;
  std::int64_t next_status_us_ = 0;
  std::int64_t frame_times_[kFpsWindow] = {};
  int frame_times_n_ = 0;
  int frame_times_head_ = 0;
  // Window since the previous status.
  bool window_stale_ = false;
  bool window_overload_ = false;
  BusErrorSnapshot can_at_status_;
  std::uint64_t skipped_at_status_ = 0;
  std::uint8_t errors_seen_ = 0;
  bool initialized_ = false;
  bool in_maintenance_ = false;
  bool stalled_ = false;  // as of the latest Tick (onsets send a status at once)
  SensorActions* actions_ = nullptr;
  FrameWatchdog watchdog_;
  std::int64_t longest_recovery_us_ = 0;
  std::uint32_t applied_generation_ = 0;
};

}  // namespace gw
