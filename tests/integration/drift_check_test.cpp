// The marker board's drift check in the run loop (issue #19), end to end: a session simulated
// with the board (graspwatch sim --board board/boards/sim_hand_back_4tags.yaml), run as
// `graspwatch run --session` runs it (OpenRunSource: the session's frames, its joints on the
// loopback bus, the pipeline), with a BoardDriftCheck at 1 Hz on the loop clock; the module's
// frames are decoded with protocol/'s FrameReceiver.
//  - the rig offset by a known 10 mm, or by 2°: the drift is found within 2 checks, and one
//    calibration-drift GW_EVENT and the GW_STATUS bit are on the bus;
//  - the right rig, 300 frames: no event, no bit;
//  - the frame path (RunLoop::Tick: source, pipeline, Offer's copy, Poll) allocates nothing
//    with the check on, while the checker thread allocates beside it (per-thread count).
// The checker is made deterministic against the simulated clock by waiting, after each Tick,
// until the check in hand is done (BoardDriftCheck::WaitIdle): an infinitely fast checker; the
// allocation case does not wait.
#include "host/drift_check.h"

#include <doctest/doctest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "can/loopback_bus.h"
#include "core/alloc_counter.h"
#include "host/run_source.h"
#include "host/simulate_session.h"
#include "markerboard/board_yaml.h"
#include "protocol/event_frame.h"
#include "protocol/frame_receiver.h"
#include "protocol/status_frame.h"

namespace gw::host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFrames = 300;

// Removed when the test binary exits (~70 MB of frames).
struct TempSession {
  std::string path;
  ~TempSession() {
    std::error_code ec;
    if (!path.empty()) std::filesystem::remove_all(path, ec);
  }
};

// One simulated session with the board, rendered once for every case (~20 s).
const std::string& Session() {
  static TempSession session;
  static const std::string& path = session.path = [] {
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("gw_drift_" + std::to_string(::getpid()))).string();
    SimOptions opt;
    opt.frames = kFrames;
    opt.seed = 1;
    const Status s = SimulateSession(opt, dir, true, true, nullptr, true,
                                     std::string(GW_SOURCE_DIR) + "/board/boards/sim_hand_back_4tags.yaml");
    REQUIRE_MESSAGE(s.ok(), s.message());
    return dir;
  }();
  return path;
}

struct Outcome {
  std::vector<can::EventMessage> drift_events;
  int other_events = 0;
  int status_with_bit = 0, status = 0, decode_errors = 0;
  std::uint32_t first_bit_frame_checks = 0;  // checks finished when the bit was first on the bus
  std::vector<DriftReading> readings;        // every check, in order
  RunCounters counters;
  DriftCheckStats stats;
  std::uint64_t tick_allocations = 0;
  std::uint64_t ticks_counted = 0;
};

// Records every reading the loop polls (the monitor seen through the seam).
class Tap final : public DriftMonitor {
 public:
  explicit Tap(BoardDriftCheck& c) : c_(c) {}
  void Offer(const SensorFrame& f, std::int64_t now_us) override { c_.Offer(f, now_us); }
  bool Poll(DriftReading& out) override {
    if (!c_.Poll(out)) return false;
    if (n_ < readings_.size()) readings_[n_++] = out;  // preallocated: no allocation on the frame path
    return true;
  }
  std::vector<DriftReading> readings() const { return {readings_.begin(), readings_.begin() + n_}; }

 private:
  BoardDriftCheck& c_;
  std::vector<DriftReading> readings_ = std::vector<DriftReading>(64);
  std::size_t n_ = 0;
};

// `rig_offset` applied to the session's rig (camera_T_base) gives the rig the check compares
// with: the configured rig, off by a known amount. wait: the deterministic checker.
Outcome Run(const Eigen::Isometry3d& rig_offset, int frames, bool wait, int count_allocations_after = -1) {
  Result<DeploymentConfig> deployment = LoadDeployment("");
  REQUIRE(deployment.ok());
  RunLoopConfig cfg;
  RunSource src;
  const std::int64_t t0 = 0;
  RunSourceOptions so;
  so.session = Session();
  so.frames = frames;
  so.publish_joints = true;
  so.quiet = true;
  const Status opened = OpenRunSource(so, *deployment, cfg, t0, src);
  REQUIRE_MESSAGE(opened.ok(), opened.message());
  REQUIRE(src.replay != nullptr);
  Result<calib::MarkerBoard> board = board::ParseBoardYaml(src.replay->reader().info().board_yaml, "board.yaml");
  REQUIRE(board.ok());

  DriftCheckOptions d;
  d.board = *board;
  const PipelineConfig& pc = src.pipeline->config();
  d.camera = BoardCamera{pc.intrinsics, pc.depth_scale};
  const Eigen::Isometry3d truth(pc.camera_T_base.matrix().cast<double>());
  d.rig = rig_offset * truth;
  d.settings.check_hz = 1.0f;
  d.settings.max_drift_mm = 5.0f;
  d.settings.max_drift_deg = 1.0f;
  Result<std::unique_ptr<BoardDriftCheck>> made = BoardDriftCheck::Create(d);
  REQUIRE_MESSAGE(made.ok(), made.status().message());
  BoardDriftCheck& check = **made;
  Tap tap(check);

  can::LoopbackPair bus(4096, false);
  ManualLoopClock clock;
  clock.Set(t0);
  std::vector<can::TxQueue::Entry> tx(32);
  RunLoop loop;
  REQUIRE(loop.Init(cfg, *src.pipeline, *src.model, bus.a(), *src.source, clock, tx).ok());
  loop.set_drift(&tap);

  can::FrameReceiver rx;
  REQUIRE(rx.Configure(can::CanIdPlan{}, 0).ok());
  Outcome o;
  std::int64_t end_at = kNeverUs;
  while (true) {
    std::int64_t due = std::min(loop.NextDueUs(), src.hand.NextDueUs());
    if (due != kNeverUs && due > clock.now()) clock.Set(due);
    else if (due == kNeverUs) clock.Advance(1000);
    src.hand.Publish(clock.now(), bus.b());
    const bool counted = count_allocations_after >= 0 &&
                         loop.counters().frames >= static_cast<std::uint64_t>(count_allocations_after);
    const std::uint64_t before = alloc::ThreadCount();
    const Status s = loop.Tick();
    if (counted) {
      o.tick_allocations += alloc::ThreadCount() - before;
      ++o.ticks_counted;
    }
    REQUIRE_MESSAGE(s.ok(), s.message());
    if (wait) REQUIRE(check.WaitIdle(std::chrono::seconds(30)));
    can::BusFrame f;
    bool got = true;
    while (bus.b().Receive(f, got).ok() && got) {
      can::Received r;
      if (!rx.Receive(f.ToClassic(), r).ok()) {
        ++o.decode_errors;
        continue;
      }
      if (r.kind == can::FrameKind::kEvent) {
        if (r.event.event.kind == can::WireEventKind::kCalibrationDrift) o.drift_events.push_back(r.event);
        else ++o.other_events;
      } else if (r.kind == can::FrameKind::kStatus) {
        ++o.status;
        if ((r.status.errors & can::kErrorCalibrationDrift) != 0) {
          if (o.status_with_bit++ == 0) o.first_bit_frame_checks = static_cast<std::uint32_t>(loop.counters().drift_checks);
        }
      }
    }
    if (src.source->AtEnd() && end_at == kNeverUs) end_at = clock.now() + cfg.status_period_us;
    if (loop.done() || clock.now() >= end_at) break;
  }
  o.readings = tap.readings();
  o.counters = loop.counters();
  o.stats = check.stats();
  return o;
}

Eigen::Isometry3d Shift(double x_m, double y_m, double z_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return t;
}

// A rotation by `deg` about `axis` through the rig's camera_T_base origin (the hand base as
// the camera sees it): the rotation changes, the translation does not.
Eigen::Isometry3d TurnAboutBase(double deg, const Eigen::Vector3d& axis) {
  Result<DeploymentConfig> deployment = LoadDeployment("");
  REQUIRE(deployment.ok());
  // The session's rig: read it back as the test's runs do.
  Result<std::unique_ptr<rec::SessionReader>> r = rec::OpenSession(Session());
  REQUIRE(r.ok());
  const Eigen::Vector3d p = Eigen::Isometry3d((*r)->info().camera_T_base).translation();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  t.translation() = p - t.linear() * p;
  return t;
}

int ChecksUntilDrift(const Outcome& o) {
  for (std::size_t i = 0; i < o.readings.size(); ++i) {
    if (o.readings[i].board_seen && o.readings[i].drifted) return static_cast<int>(i) + 1;
  }
  return -1;
}

void Report(const char* what, const Outcome& o) {
  const double mean_ms = o.stats.checks > 0 ? static_cast<double>(o.stats.detect_ns_total) / o.stats.checks * 1e-6 : 0;
  MESSAGE(std::string(what) << ": " << o.counters.drift_checks << " checks (" << o.counters.drift_unseen << " without the board), "
               << "first drifted at check " << ChecksUntilDrift(o) << ", " << o.drift_events.size()
               << " calibration-drift events, " << o.status_with_bit << " of " << o.status
               << " status frames with the bit; detection " << mean_ms << " ms mean, "
               << static_cast<double>(o.stats.detect_ns_max) * 1e-6 << " ms max");
  for (const DriftReading& r : o.readings) {
    MESSAGE(std::string("  check at frame ") << r.frame << ": " << std::string(r.board_seen ? "" : "board not seen, ")
                                             << r.drift_mm << " mm, " << r.drift_deg << " deg"
                                             << std::string(r.drifted ? " DRIFTED" : ""));
  }
}

void CheckDetected(const Outcome& o) {
  CHECK(o.decode_errors == 0);
  const int n = ChecksUntilDrift(o);
  CHECK(n >= 1);
  CHECK(n <= 2);  // the bar: within 2 checks
  // One event per episode (the offset stays: one episode), carrying the checked frame's index.
  REQUIRE(o.drift_events.size() == 1);
  CHECK(o.counters.drift_events == 1);
  CHECK(o.drift_events[0].event.frame == o.readings[static_cast<std::size_t>(n - 1)].frame);
  CHECK(o.drift_events[0].event.deformation_level == 0.0f);
  // The bit: sent at once with the event (a status out of the period), and on every status after.
  CHECK(o.status_with_bit >= 1);
  CHECK(o.first_bit_frame_checks == static_cast<std::uint32_t>(n));
  CHECK((o.counters.drift_checks - o.counters.drift_unseen) >= 2);
}

}  // namespace

TEST_CASE("drift check: the rig off by 10 mm -> found within 2 checks; event and status bit on the bus") {
  const Outcome o = Run(Shift(0.010, 0.0, 0.0), 90, true);
  Report("rig +10 mm in x", o);
  CheckDetected(o);
  for (const DriftReading& r : o.readings) {
    if (r.board_seen) CHECK(std::abs(r.drift_mm - 10.0f) < 2.0f);  // it measures the offset
  }
}

TEST_CASE("drift check: the rig turned by 2 deg -> found within 2 checks; event and status bit on the bus") {
  const Outcome o = Run(TurnAboutBase(2.0, Eigen::Vector3d(0.3, 1.0, 0.2)), 90, true);
  Report("rig turned 2 deg", o);
  CheckDetected(o);
  for (const DriftReading& r : o.readings) {
    if (r.board_seen) {
      CHECK(std::abs(r.drift_deg - 2.0f) < 0.3f);
      CHECK(r.drift_mm < 5.0f);  // the rotation alone trips it
    }
  }
}

TEST_CASE("drift check: the right rig, 300 frames -> no event, no bit") {
  const Outcome o = Run(Eigen::Isometry3d::Identity(), kFrames, true);
  Report("right rig", o);
  CHECK(o.decode_errors == 0);
  CHECK(o.counters.processed == kFrames);  // a run: every frame through the pipeline
  CHECK(o.counters.drift_checks >= 9);     // 300 frames at 30 Hz, 1 Hz: 10 checks
  CHECK(o.counters.drift_checks - o.counters.drift_unseen >= 9);
  CHECK(o.drift_events.empty());
  CHECK(o.status_with_bit == 0);
  CHECK(o.counters.drift_events == 0);
  for (const DriftReading& r : o.readings) CHECK(!r.drifted);
}

TEST_CASE("drift check: the frame path allocates nothing with the check on (the checker does, beside it)") {
  // No waiting: the checker runs concurrently with the loop, as in graspwatch run.
  const Outcome o = Run(Shift(0.010, 0.0, 0.0), 150, false, 40);
  Report("frame path, check on", o);
  CHECK(o.ticks_counted > 100);
  CHECK(o.stats.taken >= 2);     // frames were handed over while counted
  CHECK(o.counters.drift_checks >= 1);
  CHECK(o.tick_allocations == 0);
  if (alloc::CountsMalloc()) MESSAGE(std::string("frame path: ") << o.ticks_counted << " ticks, " << o.tick_allocations << " allocations");
}

}  // namespace gw::host
