// RunLoop end to end on a simulated hand and sensor, with an in-test bus whose sends can be
// refused: events out decodable by FrameReceiver and equal to the pipeline's, stale joints ->
// status flag and no events, a full bus -> drop counts, the heartbeat rate, sensor stall,
// overload, CAN errors, the service seam, and no allocation per frame.
#include "runtime/run_loop.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <memory>
#include <vector>

#include "host/frame_sources.h"
#include "host/pipeline_host.h"
#include "host/sim_source.h"
#include "can/loopback_bus.h"
#include "core/alloc_counter.h"
#include "protocol/event_frame.h"
#include "protocol/joint_frames.h"
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "service/service_channel.h"
#include "testing/make_service_channel.h"
#include "config/config_store.h"
#include "protocol/isotp.h"

namespace gw::host {
namespace {

// The bus: a LoopbackPair; the loop owns end a, the test (the hand, a listener) end b.
struct Bus {
  explicit Bus(std::size_t capacity = 4096) : pair(capacity, false) {}
  can::LoopbackPair pair;
  can::LoopbackBus& loop() { return pair.a(); }
  can::LoopbackBus& peer() { return pair.b(); }
  // Everything the loop sent that the peer has not read yet.
  std::vector<can::BusFrame> Drain() {
    std::vector<can::BusFrame> v;
    can::BusFrame f;
    bool got = true;
    while (peer().Receive(f, got).ok() && got) v.push_back(f);
    return v;
  }
};

// Repeats one rendered frame at 30 Hz from t0 (no allocation); `stop` frames at most.
class RepeatSource final : public FrameSource {
 public:
  RepeatSource(std::span<const std::uint16_t> depth, std::int64_t t0, int stop) : depth_(depth), t0_(t0), stop_(stop) {}
  Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override {
    got = next_ < stop_ && Due(next_) <= now_us;
    if (!got) return Status::Ok();
    out.index = static_cast<std::uint32_t>(next_);
    out.t_us = Due(next_);
    out.depth = depth_;
    out.rgb = {};
    ++next_;
    return Status::Ok();
  }
  bool AtEnd() const override { return next_ >= stop_; }
  std::int64_t NextDueUs() const override { return AtEnd() ? kNeverUs : Due(next_); }
  std::int64_t Due(int i) const { return t0_ + static_cast<std::int64_t>(i) * 33'333; }
  void set_stop(int stop) { stop_ = stop; }

 private:
  std::span<const std::uint16_t> depth_;
  std::int64_t t0_;
  int stop_;
  int next_ = 0;
};

// The simulated world: sequence, matching pipeline, frame 0 rendered.
struct World {
  sim::SequenceGenerator gen;
  std::unique_ptr<PipelineHost> host;
  sim::SequenceFrame frame0;
  explicit World(int frames = 40, const char* object = "sponge", std::uint32_t seed = 3, const char* kind = "grasp") {
    Result<DeploymentConfig> base = LoadDeployment("");
    REQUIRE(base.ok());
    SimOptions opt;
    opt.object = object;
    opt.kind = kind;
    opt.frames = frames;
    opt.seed = seed;
    DeploymentConfig cfg;
    REQUIRE(MakeSimulation(opt, *base, gen, cfg).ok());
    Result<std::unique_ptr<PipelineHost>> h = PipelineHost::Create(cfg);
    REQUIRE(h.ok());
    host = std::move(*h);
    REQUIRE(gen.Render(0, frame0).ok());
  }
  const HandModel& model() const { return host->model(); }
};

struct DecodedOut {
  std::vector<can::EventMessage> events;
  std::vector<std::pair<std::int64_t, can::StatusMessage>> status;
  int measurements = 0;
  int errors = 0;
};

DecodedOut Decode(const std::vector<can::BusFrame>& frames) {
  can::FrameReceiver rx;
  REQUIRE(rx.Configure(can::CanIdPlan{}, 0).ok());
  DecodedOut d;
  for (const can::BusFrame& b : frames) {
    can::Received r;
    if (!rx.Receive(b.ToClassic(), r).ok()) {
      ++d.errors;
      continue;
    }
    if (r.kind == can::FrameKind::kEvent) d.events.push_back(r.event);
    if (r.kind == can::FrameKind::kStatus) d.status.emplace_back(b.t_us, r.status);
    if (r.kind == can::FrameKind::kMeasurement) ++d.measurements;
  }
  return d;
}

struct Recorder final : RunObserver {
  std::vector<GraspEvent> events;
  int processed = 0, skipped = 0;
  void OnFrame(const RunFrame& f) override {
    if (!f.processed) {
      ++skipped;
      return;
    }
    ++processed;
    for (const GraspEvent& e : f.out->events) events.push_back(e);
  }
};

// Receives from one loopback end (the hand's pair), sends into another (the listener's).
class SplitBus final : public can::CanBus {
 public:
  SplitBus(can::CanBus& rx, can::CanBus& tx) : rx_(rx), tx_(tx) {}
  Status Receive(can::BusFrame& out, bool& got) override { return rx_.Receive(out, got); }
  Status Send(const can::BusFrame& f) override { return tx_.Send(f); }
  const can::BusCounters& counters() const override { return tx_.counters(); }
  const char* name() const override { return "split"; }

 private:
  can::CanBus& rx_;
  can::CanBus& tx_;
};

// One step of a simulated clock: to the next thing due (frame, status, hand sample), capped at
// `max_step`; the hand publishes what is due, then the loop ticks.
void Step(RunLoop& loop, ManualLoopClock& clock, ScheduledFrames* hand, can::CanBus& peer,
          std::int64_t max_step = 1'000'000) {
  std::int64_t t = loop.NextDueUs();
  if (hand != nullptr) t = std::min(t, hand->NextDueUs());
  t = std::min(t, clock.now() + max_step);
  if (t > clock.now()) clock.Set(t);
  if (hand != nullptr) hand->Publish(clock.now(), peer);
  REQUIRE(loop.Tick().ok());
}

// Frame i's joints at frame i's time, for frames [0, n).
ScheduledFrames SimHand(const World& w, std::span<const float> q_fixed, int n, std::int64_t t0,
                        JointInput input = JointInput::kGeneric) {
  ScheduledFrames hand;
  for (int i = 0; i < n; ++i) {
    const std::span<const float> q = q_fixed.empty() ? w.gen.joints(i) : q_fixed;
    REQUIRE(ScheduleJointSample(q, static_cast<std::uint8_t>(i), t0 + static_cast<std::int64_t>(i) * 33'333, input,
                                can::CanIdPlan{}, w.model(), hand)
                .ok());
  }
  hand.Finish();
  return hand;
}

// The grasp's joints, each frame's at that frame's time.
ScheduledFrames GraspHand(const World& w, const SimFrameSource& source) {
  ScheduledFrames hand;
  for (int i = 0; i < source.frames(); ++i) {
    REQUIRE(ScheduleJointSample(w.gen.joints(i), static_cast<std::uint8_t>(i), source.DueUs(i), JointInput::kGeneric,
                                can::CanIdPlan{}, w.model(), hand)
                .ok());
  }
  hand.Finish();
  return hand;
}

// What every case runs the loop in: the simulated world, the bus, a simulated clock set to t0,
// the TX queue's entries. A case binds the parts by name (auto& [w, bus, clock, t0, tx] = rig),
// picks its frame source and declares its loop after it (the loop's parts must outlive it).
struct Rig {
  World w;
  Bus bus;
  ManualLoopClock clock;
  const std::int64_t t0;
  std::vector<can::TxQueue::Entry> tx;
  explicit Rig(std::size_t tx_entries, std::int64_t t0_us = 1'000'000, int frames = 40,
               const char* object = "sponge", std::uint32_t seed = 3, const char* kind = "grasp")
      : w(frames, object, seed, kind), t0(t0_us), tx(tx_entries) {
    clock.Set(t0);
  }
  // Frame 0 repeated at 30 Hz from t0, `frames` times.
  RepeatSource Repeat(int frames) const { return RepeatSource(w.frame0.image.depth, t0, frames); }
  // n joint samples of frame 0's pose, with the frames' times from t0.
  ScheduledFrames Hand(int n) const { return SimHand(w, w.gen.joints(0), n, t0); }
  // `loop` on this rig's pipeline, bus (or `on`), clock and TX entries.
  [[nodiscard]] Status Init(RunLoop& loop, FrameSource& source, const RunLoopConfig& cfg = RunLoopConfig{},
                            can::CanBus* on = nullptr) {
    return loop.Init(cfg, w.host->pipeline(), w.model(), on != nullptr ? *on : bus.loop(), source, clock, tx);
  }
};

// The common case's loop: frame 0 repeated `frames` times with its joints, the loop on them with
// the default configuration (auto& [source, hand, loop] = run).
struct RepeatRun {
  RepeatSource source;
  ScheduledFrames hand;
  RunLoop loop;
  RepeatRun(Rig& rig, int frames) : source(rig.Repeat(frames)), hand(rig.Hand(frames)) {
    REQUIRE(rig.Init(loop, source).ok());
  }
};

// A service channel on `live` (the running configuration; the channel keeps a reference to it),
// attached to `loop`.
std::unique_ptr<ServiceChannel> AttachService(RunLoop& loop, PipelineConfig& live, const ServiceChannelOptions& opt = {}) {
  Result<std::unique_ptr<ServiceChannel>> ch = testing::MakeServiceChannel(live, opt);
  REQUIRE(ch.ok());
  loop.set_service(ch->get());
  return std::move(*ch);
}

}  // namespace

TEST_CASE("run_loop: simulated grasp -> GW_EVENT frames decodable and equal to the pipeline's events") {
  Rig rig(32, 5'000'000, 140, "sponge", 7);
  auto& [w, bus, clock, t0, tx] = rig;
  SimFrameSource source(w.gen, t0);
  ScheduledFrames hand = GraspHand(w, source);
  RunLoop loop;
  REQUIRE(rig.Init(loop, source).ok());
  Recorder rec;
  loop.set_observer(&rec);
  std::vector<can::BusFrame> out;
  while (!loop.done()) {
    Step(loop, clock, &hand, bus.peer());
    for (const can::BusFrame& f : bus.Drain()) out.push_back(f);
  }
  const DecodedOut d = Decode(out);
  CHECK(d.errors == 0);
  CHECK(loop.counters().processed == 140);
  CHECK(loop.counters().stale_frames == 0);
  CHECK(d.measurements == 140);
  REQUIRE(!rec.events.empty());
  bool deformed = false;
  REQUIRE(d.events.size() == rec.events.size());
  for (std::size_t i = 0; i < d.events.size(); ++i) {
    const GraspEvent a = FromWire(d.events[i].event);
    const GraspEvent& b = rec.events[i];
    CHECK(a.kind == b.kind);
    CHECK(a.frame == (b.frame & can::kEventFrameMask));
    CHECK(std::abs(a.deformation_level - std::clamp(b.deformation_level, 0.0f, 1.0f)) <= 0.5 * can::kLevelUnit + 1e-6);
    CHECK(std::abs(a.intersection_level - std::clamp(b.intersection_level, 0.0f, 1.0f)) <= 0.5 * can::kLevelUnit + 1e-6);
    CHECK(d.events[i].e2e.lost_before == 0);
    deformed |= a.kind == EventKind::kDeformed;
  }
  CHECK(deformed);
  // Heartbeat: one every 100 ms from the start, none lost; joints never stale once flowing.
  const std::int64_t duration = clock.now() - t0;
  CHECK(d.status.size() == static_cast<std::size_t>(duration / 100'000 + 1));
  for (std::size_t i = 1; i < d.status.size(); ++i) {
    CHECK(d.status[i].first - d.status[i - 1].first == 100'000);
    CHECK((d.status[i].second.errors & can::kErrorJointsStale) == 0);
    CHECK((d.status[i].second.errors & can::kErrorSensorStalled) == 0);
    CHECK(std::abs(d.status[i].second.fps - 30.0f) < 0.02f);
  }
  CHECK(loop.tx().dropped() == 0);
}

TEST_CASE("run_loop: joints beyond the hand's limits -> frames refused and counted, joints flagged, nothing out of them") {
  Rig rig(32);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatSource source = rig.Repeat(20);
  // Frame 0's pose with actuated joint 1 half a radian past its upper limit (encodable on the
  // wire, far beyond the 0.1 rad margin): the first 10 samples bad, the next 10 good.
  const std::span<const float> good = w.gen.joints(0);
  std::vector<float> bad(good.begin(), good.end());
  const Joint& j1 = w.model().joints()[static_cast<std::size_t>(w.model().actuated_joint(1))];
  bad[1] = j1.upper + 0.5f;
  ScheduledFrames hand;
  for (int i = 0; i < 20; ++i) {
    REQUIRE(ScheduleJointSample(i < 10 ? std::span<const float>(bad) : good, static_cast<std::uint8_t>(i),
                                t0 + static_cast<std::int64_t>(i) * 33'333, JointInput::kGeneric, can::CanIdPlan{},
                                w.model(), hand)
                .ok());
  }
  hand.Finish();
  RunLoop loop;
  REQUIRE(rig.Init(loop, source).ok());
  Recorder rec;
  loop.set_observer(&rec);
  std::vector<can::BusFrame> out;
  bool flagged_while_bad = false;
  while (!loop.done()) {
    Step(loop, clock, &hand, bus.peer());
    for (const can::BusFrame& f : bus.Drain()) out.push_back(f);
  }
  CHECK(loop.counters().refused_frames == 10);
  CHECK(loop.counters().processed == 10);
  CHECK(loop.counters().stale_frames == 0);
  CHECK(rec.skipped == 10);
  const DecodedOut d = Decode(out);
  CHECK(d.measurements == 10);  // only from the good samples
  for (const auto& [t, st] : d.status) {
    if (t > t0 && t <= t0 + 9 * 33'333) flagged_while_bad |= (st.errors & can::kErrorJointsStale) != 0;
  }
  CHECK(flagged_while_bad);
  CHECK((loop.errors_seen() & can::kErrorJointsStale) != 0);
}

TEST_CASE("run_loop: joints stop -> stale flag in the status, frames not processed, no frames out of them") {
  Rig rig(32);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatSource source = rig.Repeat(45);
  ScheduledFrames hand = rig.Hand(15);  // samples with frames 0..14
  RunLoop loop;
  RunLoopConfig cfg;
  REQUIRE(rig.Init(loop, source, cfg).ok());
  Recorder rec;
  loop.set_observer(&rec);
  std::vector<can::BusFrame> out;
  while (!loop.done()) {
    Step(loop, clock, &hand, bus.peer());
    for (const can::BusFrame& f : bus.Drain()) out.push_back(f);
  }
  // Frame 15 comes 33 ms after the last sample (fresh), frame 16 66 ms after (stale).
  CHECK(loop.counters().processed == 16);
  CHECK(loop.counters().stale_frames == 45 - 16);
  CHECK(rec.processed == 16);
  CHECK(rec.skipped == 45 - 16);
  const DecodedOut d = Decode(out);
  CHECK(d.measurements == 16);
  CHECK(d.events.empty());
  const std::int64_t last_sample = t0 + 14 * 33'333;
  for (const can::BusFrame& f : out) {
    if (f.id == can::CanIdPlan{}.measurement || f.id == can::CanIdPlan{}.event) CHECK(f.t_us <= t0 + 15 * 33'333);
  }
  int stale_status = 0;
  for (const auto& [t, st] : d.status) {
    const bool stale = (st.errors & can::kErrorJointsStale) != 0;
    if (t <= last_sample + cfg.stale_us) CHECK_FALSE(stale);
    else if (t > last_sample + cfg.stale_us) CHECK(stale);
    stale_status += stale;
  }
  CHECK(stale_status == 9);  // 0.6 .. 1.4 s
  CHECK((loop.ErrorBits(clock.now()) & can::kErrorJointsStale) != 0);
  // The hand comes back: fresh again from the next sample on.
  ScheduledFrames back = SimHand(w, w.gen.joints(0), 1, clock.now() + 1000);
  source.set_stop(60);
  for (int i = 0; i < 10; ++i) Step(loop, clock, &back, bus.peer());
  CHECK(loop.counters().processed > 16);
}

TEST_CASE("run_loop: a bus that takes nothing -> refusals, bounded queue, drops counted by class, status first") {
  Rig rig(6);
  auto& [w, hand_bus, clock, t0, tx] = rig;  // hand_bus: the hand's frames in
  Bus listen(4);  // the loop's frames out: the listener's queue holds 4; it stops reading a while
  SplitBus split(hand_bus.loop(), listen.loop());
  RepeatSource source = rig.Repeat(90);
  ScheduledFrames hand = rig.Hand(90);
  RunLoop loop;
  REQUIRE(rig.Init(loop, source, RunLoopConfig{}, &split).ok());
  std::vector<can::BusFrame> out;
  // 0.0 - 1.0 s: the listener reads; 1.0 - 2.0 s: it does not; then it reads again.
  while (!loop.done()) {
    Step(loop, clock, &hand, hand_bus.peer());
    const std::int64_t t = clock.now() - t0;
    if (t < 1'000'000 || t >= 2'000'000)
      for (const can::BusFrame& f : listen.Drain()) out.push_back(f);
  }
  for (int i = 0; i < 5; ++i) {
    Step(loop, clock, nullptr, hand_bus.peer());
    for (const can::BusFrame& f : listen.Drain()) out.push_back(f);
  }
  const RunCounters& c = loop.counters();
  CHECK(c.tx_refused > 0);
  CHECK(listen.loop().counters().tx_dropped == c.tx_refused);
  CHECK(c.encode_errors == 0);
  CHECK(c.tx_errors == 0);
  CHECK(loop.tx().high_water() == 6);
  const can::TxClassCounters& m = loop.tx().counters(can::TxClass::kMeasurement);
  const can::TxClassCounters& s = loop.tx().counters(can::TxClass::kStatus);
  CHECK(m.dropped() > 0);
  // Measurements give way to the heartbeat: statuses evict them, none of the statuses is lost
  // while measurements are queued.
  CHECK(m.evicted > 0);
  // Every frame accounted for: queued = sent + evicted (+ still queued, here none).
  CHECK(loop.tx().empty());
  CHECK(m.queued == m.sent + m.evicted);
  CHECK(s.queued == s.sent + s.evicted);
  CHECK(m.queued + m.rejected == c.processed);
  CHECK(s.queued + s.rejected == c.status_frames);
  CHECK(c.tx_sent == m.sent + s.sent);
  const DecodedOut d = Decode(out);
  CHECK(d.errors == 0);
  CHECK(static_cast<std::uint64_t>(d.measurements) == m.sent);
  CHECK(d.status.size() == s.sent);
  // A status sent after the blockage reports the CAN problem; one a window later does not.
  bool can_error = false;
  for (const auto& [t, st] : d.status) {
    if (t > t0 + 2'000'000 && t < t0 + 2'200'000) can_error |= (st.errors & can::kErrorCan) != 0;
    if (t > t0 + 2'400'000) CHECK((st.errors & can::kErrorCan) == 0);
  }
  CHECK(can_error);
}

TEST_CASE("run_loop: heartbeat >= 10 Hz at any tick rate; sensor stall after stall_us (200 ms); uptime") {
  Rig rig(16, 2'000'000);
  auto& [w, bus, clock, t0, tx] = rig;
  // 12 frames, then the sensor stops: the stall begins mid-period (at ~574 ms; the periodic
  // statuses are due at 500 and 600 ms), so only the onset status gets it out in time.
  RepeatSource source = rig.Repeat(12);
  ScheduledFrames hand = rig.Hand(200);
  RunLoop loop;
  const RunLoopConfig cfg;
  REQUIRE(cfg.stall_us == 200'000);  // sensor.stall_ms's default
  REQUIRE(rig.Init(loop, source, cfg).ok());
  std::vector<can::BusFrame> out;
  for (int i = 0; i < 3000 / 7; ++i) {
    clock.Advance(7'000);
    hand.Publish(clock.now(), bus.peer());
    REQUIRE(loop.Tick().ok());
    for (const can::BusFrame& f : bus.Drain()) out.push_back(f);
  }
  const DecodedOut d = Decode(out);
  const double seconds = static_cast<double>(clock.now() - t0) * 1e-6;
  CHECK(static_cast<double>(d.status.size()) / seconds >= 10.0);
  // Frame 11 is due at t0 + 11 x 33.333 ms and taken at the first 7 ms tick on or after it.
  const std::int64_t last_frame = t0 + (11 * 33'333 + 6'999) / 7'000 * 7'000;
  REQUIRE((last_frame + cfg.stall_us - t0) % cfg.status_period_us > 7'000);  // mid-period
  std::int64_t first_stalled = -1;
  for (std::size_t i = 0; i < d.status.size(); ++i) {
    const auto& [t, st] = d.status[i];
    if (i > 0) CHECK(t - d.status[i - 1].first <= 100'000 + 7'000);
    const bool stalled = (st.errors & can::kErrorSensorStalled) != 0;
    if (t < last_frame + cfg.stall_us) CHECK_FALSE(stalled);
    if (t >= last_frame + cfg.stall_us) {
      CHECK(stalled);
      CHECK(st.fps == 0.0f);
      if (first_stalled < 0) first_stalled = t;
    }
    CHECK(st.uptime_s == static_cast<std::uint32_t>((t - t0) / 1'000'000));
  }
  // At the onset, not at the next period: within stall_us + one tick (7 ms) of the last frame.
  REQUIRE(first_stalled > 0);
  CHECK(first_stalled - last_frame <= cfg.stall_us + 7'000);
  CHECK(loop.counters().stalls == 1);
  CHECK(loop.watchdog() == nullptr);
}

namespace {
// A scripted drift check: each Offer counts; the test queues the readings Poll hands out.
class ScriptedDrift final : public DriftMonitor {
 public:
  void Offer(const SensorFrame& f, std::int64_t) override {
    ++offered;
    last_frame = f.index;
  }
  bool Poll(DriftReading& out) override {
    if (pending.empty()) return false;
    out = pending.front();
    pending.erase(pending.begin());
    return true;
  }
  void Push(bool seen, bool drifted) {
    DriftReading r;
    r.frame = last_frame;
    r.board_seen = seen;
    r.drifted = drifted;
    pending.push_back(r);
  }
  int offered = 0;
  std::uint32_t last_frame = 0;
  std::vector<DriftReading> pending;
};
}  // namespace

TEST_CASE("run_loop: drift seam -> one calibration-drift event per episode, the bit until back within the limits") {
  Rig rig(16);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatRun run(rig, 1000);
  auto& [source, hand, loop] = run;
  ScriptedDrift drift;
  loop.set_drift(&drift);
  std::vector<can::BusFrame> out;
  auto steps = [&](int n) {
    for (int i = 0; i < n; ++i) {
      Step(loop, clock, &hand, bus.peer());
      for (const can::BusFrame& f : bus.Drain()) out.push_back(f);
    }
  };
  auto drift_events = [&] {
    int n = 0;
    for (const can::EventMessage& e : Decode(out).events) n += e.event.kind == can::WireEventKind::kCalibrationDrift;
    return n;
  };
  auto last_status_bit = [&] {
    const DecodedOut d = Decode(out);
    REQUIRE(!d.status.empty());
    return (d.status.back().second.errors & can::kErrorCalibrationDrift) != 0;
  };
  steps(10);
  CHECK(drift.offered > 0);  // every frame taken is offered
  CHECK(drift_events() == 0);
  CHECK(!last_status_bit());
  drift.Push(true, true);  // drifted: the event, and a status with the bit at once
  const std::size_t before = out.size();
  steps(1);
  CHECK(drift_events() == 1);
  CHECK(loop.drifted());
  {
    std::vector<can::BusFrame> onset(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());
    const DecodedOut d = Decode(onset);
    REQUIRE(!d.status.empty());
    CHECK((d.status.back().second.errors & can::kErrorCalibrationDrift) != 0);
  }
  drift.Push(true, true);  // still drifted: no second event
  drift.Push(false, false);  // the board not seen: changes nothing
  steps(10);
  CHECK(drift_events() == 1);
  CHECK(last_status_bit());
  CHECK(loop.counters().drift_unseen == 1);
  drift.Push(true, false);  // back within the limits: re-armed, the bit clears
  steps(10);
  CHECK(!loop.drifted());
  CHECK(!last_status_bit());
  drift.Push(true, true);  // a new episode: a second event
  steps(4);
  CHECK(drift_events() == 2);
  CHECK(loop.counters().drift_events == 2);
  CHECK(loop.counters().drift_checks == 5);
  CHECK(Decode(out).errors == 0);
}

TEST_CASE("run_loop: processing slower than the frame period -> overload") {
  Rig rig(16);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatRun run(rig, 1000);
  auto& [source, hand, loop] = run;
  for (int i = 0; i < 20; ++i) Step(loop, clock, &hand, bus.peer());
  CHECK(loop.counters().overload_frames == 0);
  CHECK((loop.ErrorBits(clock.now()) & can::kErrorOverload) == 0);
  clock.set_advance_per_read(40'000);  // every clock read moves 40 ms: Process "takes" 40 ms
  const std::uint64_t before = loop.counters().processed;
  for (int i = 0; i < 10; ++i) Step(loop, clock, &hand, bus.peer());
  CHECK(loop.counters().processed > before);
  CHECK(loop.counters().overload_frames == loop.counters().processed - before);
  CHECK((loop.errors_seen() & can::kErrorOverload) != 0);
}

namespace {
// Delegates to a loopback end, with error counters the test can raise.
class ErrorBus final : public can::CanBus {
 public:
  explicit ErrorBus(can::CanBus& inner) : inner_(inner) {}
  Status Receive(can::BusFrame& out, bool& got) override { return inner_.Receive(out, got); }
  Status Send(const can::BusFrame& f) override { return inner_.Send(f); }
  const can::BusCounters& counters() const override {
    c_ = inner_.counters();
    c_.error_frames += extra_errors;
    c_.bus_off += extra_bus_off;
    return c_;
  }
  const char* name() const override { return "error-bus"; }
  std::uint64_t extra_errors = 0, extra_bus_off = 0;

 private:
  can::CanBus& inner_;
  mutable can::BusCounters c_;
};

class EchoPort final : public ServicePort {
 public:
  Status OnFrame(const can::CanFrame& f, std::int64_t) override {
    if (f.len == 0) return InvalidArgument("empty request");
    pending_ = f;
    pending_.id = 0x7A8;
    has_ = true;
    ++frames;
    return Status::Ok();
  }
  void Tick(std::int64_t) override { ++ticks; }
  bool PopTx(can::CanFrame& out, std::int64_t) override {
    if (!has_) return false;
    out = pending_;
    has_ = false;
    return true;
  }
  void SetState(can::ModuleState s) override { state = s; }
  int frames = 0, ticks = 0;
  can::ModuleState state = can::ModuleState::kFault;

 private:
  can::CanFrame pending_;
  bool has_ = false;
};
}  // namespace

TEST_CASE("run_loop: bus error counters -> kErrorCan for one status window") {
  Rig rig(8);
  auto& [w, bus, clock, t0, tx] = rig;
  ErrorBus ebus(bus.loop());
  RepeatSource source = rig.Repeat(0);
  RunLoop loop;
  REQUIRE(rig.Init(loop, source, RunLoopConfig{}, &ebus).ok());
  for (int i = 0; i < 3; ++i) Step(loop, clock, nullptr, bus.peer());
  CHECK((loop.ErrorBits(clock.now()) & can::kErrorCan) == 0);
  ebus.extra_errors = 3;
  CHECK((loop.ErrorBits(clock.now()) & can::kErrorCan) != 0);
  Step(loop, clock, nullptr, bus.peer());  // this status carries it
  std::vector<can::BusFrame> out = bus.Drain();
  DecodedOut d = Decode(out);
  REQUIRE(!d.status.empty());
  CHECK((d.status.back().second.errors & can::kErrorCan) != 0);
  Step(loop, clock, nullptr, bus.peer());  // the next does not
  d = Decode(bus.Drain());
  REQUIRE(!d.status.empty());
  CHECK((d.status.back().second.errors & can::kErrorCan) == 0);
  ebus.extra_bus_off = 1;
  CHECK((loop.ErrorBits(clock.now()) & can::kErrorCan) != 0);
}

TEST_CASE("run_loop: service requests reach the port, its responses go out through the TX queue") {
  Rig rig(8);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatSource source = rig.Repeat(0);
  RunLoop loop;
  REQUIRE(rig.Init(loop, source).ok());
  can::CanFrame req;
  req.id = 0x7A0;
  req.len = 3;
  req.data[0] = 0x22;
  req.data[1] = 0xF1;
  req.data[2] = 0x90;
  // No port attached: counted, not routed.
  REQUIRE(bus.peer().Send(can::BusFrame::FromClassic(req, 0)).ok());
  Step(loop, clock, nullptr, bus.peer());
  CHECK(loop.counters().service_unrouted == 1);
  (void)bus.Drain();
  EchoPort port;
  loop.set_service(&port);
  REQUIRE(bus.peer().Send(can::BusFrame::FromClassic(req, 0)).ok());
  can::CanFrame empty = req;
  empty.len = 0;
  REQUIRE(bus.peer().Send(can::BusFrame::FromClassic(empty, 0)).ok());
  Step(loop, clock, nullptr, bus.peer());
  CHECK(port.frames == 1);
  CHECK(loop.counters().service_frames == 2);
  CHECK(loop.counters().service_errors == 1);
  CHECK(port.state == can::ModuleState::kStarting);
  CHECK(port.ticks >= 1);
  bool echoed = false;
  for (const can::BusFrame& f : bus.Drain()) {
    if (f.id == 0x7A8) {
      echoed = true;
      CHECK(f.len == 3);
      CHECK(f.data[1] == 0xF1);
    }
  }
  CHECK(echoed);
  CHECK(loop.tx().counters(can::TxClass::kOther).sent == 1);
}

TEST_CASE("run_loop: steady state allocates nothing per frame") {
  Rig rig(16);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatRun run(rig, 1000);
  auto& [source, hand, loop] = run;
  auto drain = [&bus] {
    can::BusFrame f;
    bool got = true;
    int n = 0;
    while (bus.peer().Receive(f, got).ok() && got) ++n;
    return n;
  };
  for (int i = 0; i < 40; ++i) {
    Step(loop, clock, &hand, bus.peer());
    drain();
  }
  const std::uint64_t before = loop.counters().processed;
  int out = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    gw::alloc::Scope scope;
    for (int i = 0; i < 120; ++i) {
      std::int64_t t = std::min(loop.NextDueUs(), hand.NextDueUs());
      clock.Set(t);
      hand.Publish(t, bus.peer());
      const Status s = loop.Tick();
      if (!s.ok()) break;
      out += drain();
    }
    CHECK(scope.allocations() == 0);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const std::uint64_t frames = loop.counters().processed - before;
  MESSAGE("steady state: " << frames << " frames processed, " << out << " frames sent, 0 allocations");
  CHECK(frames >= 40);
  CHECK(out >= static_cast<int>(frames));
}

TEST_CASE("joint_track: GW_JOINTS and Allegro FINGER_POSE onto the URDF's joints, with the sample's age") {
  World w;
  const HandModel& model = w.model();
  REQUIRE(model.num_actuated() == 16);
  std::vector<float> q(16);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = 0.05f * static_cast<float>(i) - 0.3f;

  for (JointInput input : {JointInput::kGeneric, JointInput::kAllegro}) {
    JointTrack track;
    REQUIRE(track.Configure(can::CanIdPlan{}, input, model).ok());
    CHECK_FALSE(track.has_sample());
    CHECK(track.Age(123) == JointTrack::kNever);
    ScheduledFrames s;
    REQUIRE(ScheduleJointSample(q, 7, 0, input, can::CanIdPlan{}, model, s).ok());
    s.Finish();
    // Replay the scheduled frames by hand: the last one completes the sample.
    Bus bus;
    s.Publish(0, bus.peer());
    can::BusFrame f;
    bool got = true;
    std::int64_t t = 1000;
    while (bus.loop().Receive(f, got).ok() && got) {
      can::Received r;
      REQUIRE(track.Receive(f.ToClassic(), t, r).ok());
      t += 100;
    }
    REQUIRE(track.has_sample());
    CHECK(track.sample_us() == t - 100);
    CHECK(track.Age(t + 50'000) == 50'100);
    const double tol = input == JointInput::kGeneric ? 0.5e-4 : 0.5 * can::kAllegroDegPerCount * std::numbers::pi / 180.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      // Allegro: joint_k.0 is the model's actuated joint named so, wherever it is.
      CHECK(std::abs(track.joints()[i] - q[i]) <= tol + 1e-6);
    }
    CHECK(track.counters().samples == 1);
    // The other input's frames are counted, not used.
    ScheduledFrames other;
    const JointInput o = input == JointInput::kGeneric ? JointInput::kAllegro : JointInput::kGeneric;
    REQUIRE(ScheduleJointSample(q, 8, 0, o, can::CanIdPlan{}, model, other).ok());
    other.Finish();
    other.Publish(0, bus.peer());
    while (bus.loop().Receive(f, got).ok() && got) {
      can::Received r;
      (void)track.Receive(f.ToClassic(), 99'999, r);
    }
    CHECK(track.counters().other_input >= 1);
    CHECK(track.sample_us() == t - 100);
  }
  // A model without the Allegro joints cannot take the Allegro input.
  HandModel shadow;
  Result<std::string> urdf = ReadFile(std::string(GW_SOURCE_DIR) + "/board/hands/shadow_hand_e_right.urdf");
  REQUIRE(urdf.ok());
  REQUIRE(HandModel::Parse(*urdf, shadow).ok());
  JointTrack track;
  const Status s = track.Configure(can::CanIdPlan{}, JointInput::kAllegro, shadow);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()).find("joint_0.0") != std::string::npos);
  CHECK(track.Configure(can::CanIdPlan{}, JointInput::kGeneric, shadow).ok());
}

TEST_CASE("run_loop: Init errors") {
  Rig rig(4, 0);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatSource source = rig.Repeat(0);
  RunLoop loop;
  CHECK(loop.Tick().code() == StatusCode::kFailedPrecondition);
  RunLoopConfig cfg;
  cfg.stale_us = 0;
  CHECK(rig.Init(loop, source, cfg).code() == StatusCode::kInvalidArgument);
  CHECK(loop.Init(RunLoopConfig{}, w.host->pipeline(), w.model(), bus.loop(), source, clock, {}).code() ==
        StatusCode::kInvalidArgument);  // no TX entries
  cfg = RunLoopConfig{};
  cfg.plan.status = cfg.plan.event;
  CHECK(rig.Init(loop, source, cfg).code() == StatusCode::kInvalidArgument);
}

// A tester on the other end of the bus (ISO-TP on 0x7A0, responses on 0x7A8), through the loop:
// requests reach the real ServiceEndpoint, responses leave through the TX queue.
static bool ServiceExchange(RunLoop& loop, ManualLoopClock& clock, Bus& bus, const service::ServiceRequest& req,
                            service::ServiceResponse& resp) {
  namespace isotp = can::isotp;
  isotp::Sender tester_tx;
  isotp::Receiver tester_rx;
  std::vector<std::uint8_t> buffer(isotp::kMaxPayload), bytes(service::kMaxRequestBytes);
  isotp::SenderConfig sc;
  sc.tx_id = 0x7A0;
  isotp::ReceiverConfig rc;
  rc.tx_id = 0x7A0;
  if (!tester_tx.Init(sc).ok() || !tester_rx.Init(buffer, rc).ok()) return false;
  const Result<std::size_t> n = service::EncodeRequest(req, bytes);
  if (!n.ok() || !tester_tx.Start(std::span<const std::uint8_t>(bytes.data(), *n), clock.now()).ok()) return false;
  for (int guard = 0; guard < 5000; ++guard) {
    can::CanFrame f;
    while (tester_tx.NextFrame(clock.now(), f)) (void)bus.peer().Send(can::BusFrame::FromClassic(f, clock.now()));
    if (!loop.Tick().ok()) return false;
    for (const can::BusFrame& b : bus.Drain()) {
      if (b.id != 0x7A8) continue;
      const can::CanFrame g = b.ToClassic();
      if (isotp::PciType(g) == 3) {
        if (!tester_tx.OnFlowControl(g, clock.now()).ok()) return false;
        continue;
      }
      isotp::Receiver::Output out;
      if (!tester_rx.OnFrame(g, clock.now(), out).ok()) return false;
      if (out.send_flow_control) (void)bus.peer().Send(can::BusFrame::FromClassic(out.flow_control, clock.now()));
      if (out.message_ready) return service::DecodeResponse(out.message, resp).ok();
    }
    clock.Advance(200);
  }
  return false;
}

TEST_CASE("run_loop + ServiceChannel: GetConfig answered over the bus, writes refused outside maintenance") {
  Rig rig(32);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatSource source = rig.Repeat(0);
  RunLoop loop;
  REQUIRE(rig.Init(loop, source).ok());
  PipelineConfig live = w.host->pipeline().config();
  std::unique_ptr<ServiceChannel> ch = AttachService(loop, live);
  static service::ServiceResponse resp;
  service::ServiceRequest req;
  req.sequence = 5;
  req.kind = service::RequestKind::kGetConfig;
  REQUIRE(ServiceExchange(loop, clock, bus, req, resp));
  CHECK(resp.sequence == 5);
  CHECK(resp.reason == service::Reason::kOk);
  CHECK(resp.value_count == service::ConfigFields().size());
  CHECK(resp.state == can::ModuleState::kStarting);  // the loop's state, via the handler
  req.sequence = 6;
  req.kind = service::RequestKind::kSetConfig;
  req.value_count = 1;
  req.values[0] = resp.values[0];
  REQUIRE(ServiceExchange(loop, clock, bus, req, resp));
  CHECK(resp.sequence == 6);
  CHECK(resp.reason == service::Reason::kNotInMaintenance);
  CHECK(ch->endpoint().counters().requests == 2);
  CHECK(loop.tx().counters(can::TxClass::kOther).sent > 2);  // multi-frame responses
  CHECK(loop.tx().counters(can::TxClass::kOther).dropped() == 0);
}

namespace {
service::ServiceRequest MaintenanceRequest(std::uint32_t seq, bool enable) {
  service::ServiceRequest r;
  r.sequence = seq;
  r.kind = service::RequestKind::kSetMaintenance;
  r.maintenance = enable;
  return r;
}
service::ServiceRequest SetOne(std::uint32_t seq, service::FieldValue v) {
  service::ServiceRequest r;
  r.sequence = seq;
  r.kind = service::RequestKind::kSetConfig;
  r.value_count = 1;
  r.values[0] = v;
  return r;
}
}  // namespace

TEST_CASE("run_loop + ServiceChannel: maintenance is refused while a grasp is supervised") {
  Rig rig(32, 5'000'000, 140, "sponge", 7);
  auto& [w, bus, clock, t0, tx] = rig;
  SimFrameSource source(w.gen, t0);
  ScheduledFrames hand = GraspHand(w, source);
  RunLoop loop;
  REQUIRE(rig.Init(loop, source).ok());
  PipelineConfig live = w.host->pipeline().config();
  std::unique_ptr<ServiceChannel> ch = AttachService(loop, live);
  while (!loop.done() && loop.state() != can::ModuleState::kSupervising) {
    Step(loop, clock, &hand, bus.peer());
    (void)bus.Drain();
  }
  REQUIRE(loop.state() == can::ModuleState::kSupervising);
  const std::uint64_t processed = loop.counters().processed;
  static service::ServiceResponse resp;
  REQUIRE(ServiceExchange(loop, clock, bus, MaintenanceRequest(21, true), resp));
  CHECK(resp.sequence == 21);
  CHECK(resp.reason == service::Reason::kNotIdle);
  CHECK(resp.state == can::ModuleState::kSupervising);
  CHECK(std::string(resp.message).find("supervised") != std::string::npos);
  CHECK_FALSE(ch->maintenance());
  // Still supervising: frames keep being processed, writes stay refused.
  hand.Publish(clock.now(), bus.peer());
  for (int i = 0; i < 5; ++i) Step(loop, clock, &hand, bus.peer());
  CHECK(loop.counters().processed > processed);
  CHECK(loop.counters().maintenance_frames == 0);
  REQUIRE(ServiceExchange(loop, clock, bus, SetOne(22, {91, service::ValueKind::kReal, 7.0f, 0, false}), resp));
  CHECK(resp.reason == service::Reason::kNotInMaintenance);
}

namespace {
// The simulated sequence, then its first frame (the open hand, before the onset) `repeats`
// times at the same 30 Hz.
class ThenFirstFrame final : public FrameSource {
 public:
  ThenFirstFrame(SimFrameSource& seq, std::span<const std::uint16_t> first, int repeats)
      : seq_(seq), first_(first), repeats_(repeats) {}
  Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override {
    if (!seq_.AtEnd()) return seq_.Next(now_us, out, got);
    got = k_ < repeats_ && Due() <= now_us;
    if (!got) return Status::Ok();
    out.index = static_cast<std::uint32_t>(seq_.frames() + k_);
    out.t_us = Due();
    out.depth = first_;
    out.rgb = {};
    ++k_;
    return Status::Ok();
  }
  bool AtEnd() const override { return seq_.AtEnd() && k_ >= repeats_; }
  std::int64_t NextDueUs() const override { return !seq_.AtEnd() ? seq_.NextDueUs() : AtEnd() ? kNeverUs : Due(); }
  std::int64_t Due() const { return seq_.DueUs(seq_.frames() + k_); }

 private:
  SimFrameSource& seq_;
  std::span<const std::uint16_t> first_;
  int repeats_;
  int k_ = 0;
};
}  // namespace

TEST_CASE("run_loop + ServiceChannel: the brick slips out, the hand opens -> the grasp ends, IDLE, maintenance accepted") {
  Rig rig(32, 5'000'000, 250, "brick", 3, "slip");
  auto& [w, bus, clock, t0, tx] = rig;
  SimFrameSource seq(w.gen, t0);
  constexpr int kOpenFrames = 60;
  ThenFirstFrame source(seq, w.frame0.image.depth, kOpenFrames);
  ScheduledFrames hand;  // the sequence's joints, then the open hand's (frame 0's)
  for (int i = 0; i < seq.frames() + kOpenFrames; ++i) {
    const std::span<const float> q = w.gen.joints(i < seq.frames() ? i : 0);
    REQUIRE(ScheduleJointSample(q, static_cast<std::uint8_t>(i), seq.DueUs(i), JointInput::kGeneric, can::CanIdPlan{},
                                w.model(), hand)
                .ok());
  }
  hand.Finish();
  RunLoop loop;
  REQUIRE(rig.Init(loop, source).ok());
  PipelineConfig live = w.host->pipeline().config();
  std::unique_ptr<ServiceChannel> ch = AttachService(loop, live);
  Recorder rec;
  loop.set_observer(&rec);
  bool supervised = false;
  std::uint64_t processed_at_end = 0;
  while (!loop.done() && loop.counters().grasps_ended == 0) {
    Step(loop, clock, &hand, bus.peer());
    (void)bus.Drain();
    supervised |= loop.state() == can::ModuleState::kSupervising;
    if (seq.AtEnd() && processed_at_end == 0) processed_at_end = loop.counters().processed;
  }
  REQUIRE(supervised);
  REQUIRE(loop.counters().grasps_ended == 1);
  // Not while the fingers closed on air after the slip: only once the hand had opened.
  CHECK(processed_at_end >= 250);
  CHECK(loop.counters().processed == processed_at_end + static_cast<std::uint64_t>(live.evaluation.rearm_frames));
  bool lost = false;
  for (const GraspEvent& e : rec.events) lost |= e.kind == EventKind::kContactLost;
  CHECK(lost);
  // The next frame starts idle: no grasp latched, so maintenance may be entered.
  const std::uint64_t processed = loop.counters().processed;
  while (!loop.done() && loop.counters().processed == processed) Step(loop, clock, &hand, bus.peer());
  REQUIRE(loop.counters().processed == processed + 1);
  CHECK(loop.state() == can::ModuleState::kIdle);
  static service::ServiceResponse resp;
  REQUIRE(ServiceExchange(loop, clock, bus, MaintenanceRequest(31, true), resp));
  CHECK(resp.reason == service::Reason::kOk);
  CHECK(ch->maintenance());
}

TEST_CASE("run_loop + ServiceChannel: maintenance from IDLE, a write persisted and in force on leaving; diagnostics") {
  Rig rig(32);
  auto& [w, bus, clock, t0, tx] = rig;
  RepeatRun run(rig, 100000);
  auto& [source, hand, loop] = run;
  Pipeline& pipeline = w.host->pipeline();

  // The configuration file the writes go to (a temp folder), holding the running configuration.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gw_run_loop_maint_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ConfigStore store;
  store.path = (dir / "graspwatch.yaml").string();
  store.deployment = w.host->config();
  REQUIRE(SaveConfigYaml(store.deployment, store.path).ok());

  PipelineConfig live = pipeline.config();
  ServiceChannelOptions opt;
  opt.persist = &PersistToConfigStore;
  opt.persist_ctx = &store;
  opt.model = &w.model();
  opt.arena_bytes = pipeline.arena_region().size();
  REQUIRE(opt.arena_bytes == w.host->arena_bytes());
  std::unique_ptr<ServiceChannel> ch = AttachService(loop, live, opt);
  for (int i = 0; i < 12; ++i) {
    Step(loop, clock, &hand, bus.peer());
    (void)bus.Drain();
  }
  REQUIRE(loop.counters().processed >= 5);
  REQUIRE(loop.state() == can::ModuleState::kIdle);
  auto keep_fresh = [&] { hand.Publish(clock.now(), bus.peer()); };

  // Diagnostics: the stages by name, timings of the latest frame, the signature, the counters.
  static service::ServiceResponse resp;
  service::ServiceRequest diag;
  diag.sequence = 30;
  diag.kind = service::RequestKind::kGetDiagnostics;
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, diag, resp));
  REQUIRE(resp.reason == service::Reason::kOk);
  REQUIRE(resp.has_diagnostics);
  const service::DiagnosticsData& d = resp.diagnostics;
  REQUIRE(d.stage_count == 10);
  const char* names[] = {"kinematics", "crop", "voxel", "table", "hand_filter", "segment", "tracker", "hulls", "curvature", "monitor"};
  for (std::size_t i = 0; i < 10; ++i) {
    CHECK(std::string(d.stages[i].name) == names[i]);
    if (std::string(names[i]) != "tracker") CHECK_MESSAGE(d.stages[i].ns > 0, names[i]);  // off by default
  }
  REQUIRE(pipeline.signature().bins() > 0);
  CHECK(d.signature_count == pipeline.signature().bins());
  CHECK(d.signature[0] == pipeline.signature().values()[0]);
  std::map<std::string, std::uint64_t> counters;
  for (std::size_t i = 0; i < d.counter_count; ++i) counters[d.counters[i].name] = d.counters[i].value;
  CHECK(counters.size() == 24);
  for (const char* name : {"sensor_stalls", "sensor_stream_stops", "sensor_resets", "sensor_stream_starts",
                           "sensor_stream_failures", "sensor_reset_failures", "sensor_recoveries", "sensor_backoff_ms"}) {
    CHECK_MESSAGE(counters.count(name) == 1, name);
    CHECK_MESSAGE(counters[name] == 0, name);  // no watchdog attached, the sensor never stalled
  }
  CHECK(counters["processed"] > 0);
  CHECK(counters["processed"] <= loop.counters().processed);
  CHECK(counters.count("skipped_maintenance") == 1);
  CHECK(counters.count("skipped_stale") == 1);
  CHECK(counters.count("tx_dropped") == 1);
  CHECK(counters.count("bus_errors") == 1);

  // A write before maintenance: refused. Enter: MAINTENANCE in the reply and in the heartbeat.
  const float sigma0 = pipeline.config().detector.sigma_k;
  const float sigma1 = sigma0 + 1.5f;
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, SetOne(31, {91, service::ValueKind::kReal, sigma1, 0, false}), resp));
  CHECK(resp.reason == service::Reason::kNotInMaintenance);
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, MaintenanceRequest(32, true), resp));
  CHECK(resp.reason == service::Reason::kOk);
  CHECK(resp.state == can::ModuleState::kMaintenance);
  CHECK(loop.state() == can::ModuleState::kMaintenance);
  const std::uint64_t processed = loop.counters().processed;
  const std::uint64_t skipped = loop.counters().maintenance_frames;
  std::vector<can::BusFrame> out;
  for (int i = 0; i < 12; ++i) {
    Step(loop, clock, &hand, bus.peer());
    for (const can::BusFrame& f : bus.Drain()) out.push_back(f);
  }
  DecodedOut heard = Decode(out);
  REQUIRE(!heard.status.empty());
  for (const auto& st : heard.status) CHECK(st.second.state == can::ModuleState::kMaintenance);
  CHECK(heard.measurements == 0);
  CHECK(heard.events.empty());
  CHECK(loop.counters().processed == processed);
  CHECK(loop.counters().maintenance_frames > skipped);

  // The write: accepted, persisted (the file reloads with it), live in GetConfig, not yet run.
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, SetOne(33, {91, service::ValueKind::kReal, sigma1, 0, false}), resp));
  REQUIRE_MESSAGE(resp.reason == service::Reason::kOk, resp.message);
  CHECK(resp.state == can::ModuleState::kMaintenance);
  Result<DeploymentConfig> reloaded = LoadDeployment(store.path);
  REQUIRE(reloaded.ok());
  CHECK(reloaded->pipeline.detector.sigma_k == sigma1);
  CHECK(reloaded->pipeline.curvature.radius == pipeline.config().curvature.radius);
  CHECK(live.detector.sigma_k == sigma1);
  CHECK(pipeline.config().detector.sigma_k == sigma0);
  // A capacity beyond the start-up memory: OUT_OF_RANGE, nothing changed, file untouched.
  const std::size_t crop = live.capacity.max_crop_points;
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus,
                          SetOne(34, {130, service::ValueKind::kInteger, 0.0f, static_cast<std::int64_t>(crop + 1000), false}),
                          resp));
  CHECK(resp.reason == service::Reason::kOutOfRange);
  CHECK(resp.field == 130);
  CHECK(std::string(resp.message).find("restart to grow") != std::string::npos);
  CHECK(live.capacity.max_crop_points == crop);
  CHECK(LoadDeployment(store.path)->pipeline.capacity.max_crop_points == crop);
  // The camera size is the sensor's.
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, SetOne(35, {1, service::ValueKind::kInteger, 0.0f, 320, false}), resp));
  CHECK(resp.reason == service::Reason::kOutOfRange);
  CHECK(live.intrinsics.width == pipeline.config().intrinsics.width);
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, diag, resp));
  CHECK(resp.state == can::ModuleState::kMaintenance);

  // Leaving: IDLE, the pipeline rebuilt in place with the written value, frames processed again.
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, MaintenanceRequest(36, false), resp));
  CHECK(resp.reason == service::Reason::kOk);
  CHECK(resp.state == can::ModuleState::kIdle);
  CHECK(loop.counters().rebuilds == 1);
  CHECK(loop.counters().rebuild_failures == 0);
  CHECK(pipeline.config().detector.sigma_k == sigma1);
  CHECK(pipeline.arena_region().size() == opt.arena_bytes);
  service::ServiceRequest get;
  get.sequence = 37;
  get.kind = service::RequestKind::kGetConfig;
  keep_fresh();
  REQUIRE(ServiceExchange(loop, clock, bus, get, resp));
  bool seen = false;
  for (std::size_t i = 0; i < resp.value_count; ++i) {
    if (resp.values[i].field == 91) seen = resp.values[i].real == sigma1;
  }
  CHECK(seen);
  for (int i = 0; i < 20; ++i) {
    Step(loop, clock, &hand, bus.peer());
    (void)bus.Drain();
  }
  CHECK(loop.counters().processed > processed);
  CHECK(loop.state() == can::ModuleState::kIdle);

  // Steady state with the channel attached (diagnostics refreshed every Tick): no allocation.
  const std::uint64_t before = loop.counters().processed;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    gw::alloc::Scope scope;
    for (int i = 0; i < 60; ++i) {
      const std::int64_t t = std::min(loop.NextDueUs(), hand.NextDueUs());
      clock.Set(t);
      hand.Publish(t, bus.peer());
      if (!loop.Tick().ok()) break;
      can::BusFrame f;
      bool got = true;
      while (bus.peer().Receive(f, got).ok() && got) {
      }
    }
    CHECK(scope.allocations() == 0);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(loop.counters().processed - before >= 20);
  std::filesystem::remove_all(dir);
}

TEST_CASE("ServiceChannel without a persist hook: writes applied in memory, the reply says not persisted") {
  PipelineConfig live;
  Result<std::unique_ptr<ServiceChannel>> ch = testing::MakeServiceChannel(live);
  REQUIRE(ch.ok());
  service::ServiceHandler& h = const_cast<service::ServiceHandler&>((*ch)->handler());
  static service::ServiceResponse resp;
  (*ch)->SetState(can::ModuleState::kIdle);
  h.Handle(MaintenanceRequest(1, true), resp);
  REQUIRE(resp.reason == service::Reason::kOk);
  CHECK((*ch)->maintenance());
  h.Handle(SetOne(2, {91, service::ValueKind::kReal, 6.25f, 0, false}), resp);
  CHECK(resp.reason == service::Reason::kOk);
  CHECK(std::string(resp.message).find("not persisted") != std::string::npos);
  CHECK(live.detector.sigma_k == 6.25f);
  CHECK((*ch)->config_generation() == 1);
}

namespace {
// 30 Hz frames from t0 while `alive`; while not, the frames that come due are lost (a stalled
// sensor delivers nothing). Only the newest due frame is delivered.
class GatedSource final : public FrameSource {
 public:
  GatedSource(std::span<const std::uint16_t> depth, std::int64_t t0) : depth_(depth), t0_(t0) {}
  Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override {
    got = false;
    if (Due(next_) > now_us) return Status::Ok();
    while (Due(next_ + 1) <= now_us) ++next_;
    const int i = next_++;
    if (!alive) return Status::Ok();
    got = true;
    out.index = static_cast<std::uint32_t>(i);
    out.t_us = Due(i);
    out.depth = depth_;
    out.rgb = {};
    last_taken_us = now_us;
    ++delivered;
    return Status::Ok();
  }
  bool AtEnd() const override { return false; }
  std::int64_t NextDueUs() const override { return Due(next_); }
  std::int64_t Due(int i) const { return t0_ + static_cast<std::int64_t>(i) * 33'333; }
  bool alive = true;
  std::int64_t last_taken_us = -1;  ///< loop time the latest frame was taken
  int delivered = 0;

 private:
  std::span<const std::uint16_t> depth_;
  std::int64_t t0_;
  int next_ = 0;
};

// The watchdog's actions, logged with the loop time; the `revive_at`-th reset brings the
// source back (as a USB reset would revive a sensor). No allocation once `log` is reserved.
struct LoggedActions final : SensorActions {
  struct Step {
    char what;  // 'S'top, 'R'eset, 's'tart
    std::int64_t t_us;
  };
  LoggedActions(ManualLoopClock& c, GatedSource& s, int revive) : clock(c), source(s), revive_at(revive) {
    log.reserve(64);
  }
  Status StopStreams() override { return Log('S'); }
  Status ResetDevice() override {
    if (++resets == revive_at) source.alive = true;
    return Log('R');
  }
  Status StartStreams() override { return Log('s'); }
  Status Log(char c) {
    if (log.size() < log.capacity()) log.push_back({c, clock.now()});
    return Status::Ok();
  }
  ManualLoopClock& clock;
  GatedSource& source;
  int revive_at;
  int resets = 0;
  std::vector<Step> log;
};
}  // namespace

TEST_CASE("run_loop + frame watchdog: stalled bit within stall_us + one Tick, stop -> reset -> start with doubling "
          "back-off, frames back -> bit clears; counted, 0 allocations") {
  Rig rig(32);
  auto& [w, bus, clock, t0, tx] = rig;
  const std::int64_t tick = 1'000;  // the loop's Tick period in this test
  GatedSource source(w.frame0.image.depth, t0);
  ScheduledFrames hand = rig.Hand(200);
  RunLoop loop;
  RunLoopConfig cfg;  // stall 200 ms, back-off 250 ms doubling up to 8 s
  REQUIRE(rig.Init(loop, source, cfg).ok());
  LoggedActions actions(clock, source, /*revive_at=*/3);
  REQUIRE(loop.AttachRecovery(&actions).ok());
  REQUIRE(loop.watchdog() != nullptr);
  PipelineConfig live = w.host->pipeline().config();
  std::unique_ptr<ServiceChannel> ch = AttachService(loop, live);
  auto run_until = [&](std::int64_t t_end) {
    while (clock.now() < t_end) {
      clock.Advance(tick);
      hand.Publish(clock.now(), bus.peer());
      if (!loop.Tick().ok()) return false;
    }
    return true;
  };
  // Warm-up: frames flow and are processed (the pipeline's first frames may allocate).
  REQUIRE(run_until(t0 + 300'000));
  REQUIRE(loop.counters().processed > 5);
  const std::vector<can::BusFrame> warm = bus.Drain();
  // Everything from here to the end runs under the allocation counter: stall, three recovery
  // attempts, frames again (the loopback queue holds the 3 s of output).
  std::int64_t last_frame = 0, resumed = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    gw::alloc::Scope scope;
    // The sensor stalls after the frame of ~1.033 s: the stall begins mid-period (~1.234 s).
    REQUIRE(run_until(t0 + 1'050'000));
    source.alive = false;
    last_frame = source.last_taken_us;
    const int before = source.delivered;
    while (source.delivered == before && clock.now() < t0 + 5'000'000) REQUIRE(run_until(clock.now() + tick));
    resumed = source.last_taken_us;
    REQUIRE(run_until(resumed + 500'000));
    CHECK(scope.allocations() == 0);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  REQUIRE(source.delivered > 0);
  const DecodedOut d = Decode(bus.Drain());
  CHECK(d.errors == 0);

  // The heartbeat: clean up to the stall, flagged from stall_us (+ one tick) after the last
  // frame until frames resume, clean again after.
  std::int64_t first_flag = -1;
  int flagged = 0;
  for (const auto& [t, st] : d.status) {
    const bool stalled = (st.errors & can::kErrorSensorStalled) != 0;
    if (t < last_frame + cfg.stall_us) CHECK_FALSE(stalled);
    if (t >= last_frame + cfg.stall_us && t < resumed) CHECK(stalled);
    if (t >= resumed) CHECK_FALSE(stalled);
    if (stalled && first_flag < 0) first_flag = t;
    flagged += stalled;
  }
  REQUIRE(first_flag > 0);
  MESSAGE("last frame -> first heartbeat with sensor-stalled: " << (first_flag - last_frame) << " us (stall_us "
                                                                 << cfg.stall_us << ", tick " << tick << ")");
  CHECK(first_flag - last_frame <= cfg.stall_us + tick);
  CHECK(flagged >= (resumed - first_flag) / cfg.status_period_us);  // every heartbeat of the stall
  // The watchdog: stop, reset, start, three times, the first at the stall, then 250 ms later,
  // then 500 ms later (doubling); the third reset revives the sensor.
  REQUIRE(actions.log.size() == 9);
  for (std::size_t i = 0; i < 9; ++i) CHECK(actions.log[i].what == "SRs"[i % 3]);
  for (std::size_t i = 0; i < 9; ++i) CHECK(actions.log[i].t_us == actions.log[i / 3 * 3].t_us);  // one Tick each
  const std::int64_t a1 = actions.log[0].t_us, a2 = actions.log[3].t_us, a3 = actions.log[6].t_us;
  CHECK(a1 == last_frame + cfg.stall_us);
  CHECK(a1 >= first_flag);  // the flagged heartbeat leaves before the first attempt runs
  CHECK(a2 - a1 == cfg.recovery_backoff_us);
  CHECK(a3 - a2 == 2 * cfg.recovery_backoff_us);
  CHECK(resumed > a3);
  CHECK(resumed - a3 <= 33'334 + tick);  // the next frame after the reviving reset
  const WatchdogCounters& k = loop.watchdog()->counters();
  CHECK(k.stalls == 1);
  CHECK(k.recovery_attempts == 3);
  CHECK(k.stream_stops == 3);
  CHECK(k.resets == 3);
  CHECK(k.stream_starts == 3);
  CHECK(k.stream_stop_failures + k.reset_failures + k.stream_start_failures == 0);
  CHECK(k.recoveries == 1);
  CHECK(k.last_backoff_us == 4 * cfg.recovery_backoff_us);
  CHECK_FALSE(loop.watchdog()->stalled());
  CHECK(loop.counters().stalls == 1);
  CHECK((loop.ErrorBits(clock.now()) & can::kErrorSensorStalled) == 0);
  CHECK(loop.counters().processed > 30);

  // The same counts in the service channel's diagnostics.
  static service::ServiceResponse resp;
  service::ServiceRequest diag;
  diag.kind = service::RequestKind::kGetDiagnostics;
  REQUIRE(ServiceExchange(loop, clock, bus, diag, resp));
  REQUIRE(resp.has_diagnostics);
  std::map<std::string, std::uint64_t> c;
  for (std::size_t i = 0; i < resp.diagnostics.counter_count; ++i) c[resp.diagnostics.counters[i].name] = resp.diagnostics.counters[i].value;
  CHECK(c.size() == 24);
  CHECK(c["sensor_stalls"] == 1);
  CHECK(c["sensor_stream_stops"] == 3);
  CHECK(c["sensor_resets"] == 3);
  CHECK(c["sensor_stream_starts"] == 3);
  CHECK(c["sensor_stream_failures"] == 0);
  CHECK(c["sensor_reset_failures"] == 0);
  CHECK(c["sensor_recoveries"] == 1);
  CHECK(c["sensor_backoff_ms"] == 1000);
  CHECK(c["frames"] == loop.counters().frames);
}

namespace {
// A reset that fails (counted), and a source that never comes back.
struct FailingActions final : SensorActions {
  int calls = 0;
  Status StopStreams() override { return ++calls, Status::Ok(); }
  Status ResetDevice() override { return ++calls, Unavailable("no USB device"); }
  Status StartStreams() override { return ++calls, FailedPrecondition("stream does not start"); }
};
}  // namespace

TEST_CASE("run_loop + frame watchdog: failures counted, back-off bounded, nothing before the first stall, detach") {
  Rig rig(16);
  auto& [w, bus, clock, t0, tx] = rig;
  GatedSource source(w.frame0.image.depth, t0);
  source.alive = false;  // no frame ever: the stall counts from AttachRecovery
  RunLoop loop;
  RunLoopConfig cfg;
  cfg.stall_us = 100'000;
  cfg.recovery_backoff_us = 100'000;
  cfg.recovery_backoff_max_us = 400'000;
  FailingActions actions;
  CHECK(loop.AttachRecovery(&actions).code() == StatusCode::kFailedPrecondition);  // before Init
  REQUIRE(rig.Init(loop, source, cfg).ok());
  RunLoopConfig bad = cfg;
  bad.recovery_backoff_max_us = 1;
  RunLoop other;
  REQUIRE(rig.Init(other, source, bad).ok());
  CHECK(other.AttachRecovery(&actions).code() == StatusCode::kInvalidArgument);
  CHECK(other.watchdog() == nullptr);
  REQUIRE(loop.AttachRecovery(&actions).ok());
  std::vector<std::int64_t> attempts;
  std::uint64_t seen = 0;
  for (int i = 0; i < 3000; ++i) {
    clock.Advance(1'000);
    REQUIRE(loop.Tick().ok());
    if (loop.watchdog()->counters().recovery_attempts != seen) {
      seen = loop.watchdog()->counters().recovery_attempts;
      attempts.push_back(clock.now());
    }
  }
  // Reference: at 100 ms after start, then +100, +200, +400, +400 ... ms.
  std::vector<std::int64_t> want;
  for (std::int64_t t = 1'100'000, gap = 100'000; t <= clock.now(); t += gap, gap = std::min<std::int64_t>(2 * gap, 400'000))
    want.push_back(t);
  CHECK(attempts == want);
  const WatchdogCounters& k = loop.watchdog()->counters();
  CHECK(k.reset_failures == want.size());
  CHECK(k.stream_start_failures == want.size());
  CHECK(k.stream_stop_failures == 0);
  CHECK(actions.calls == static_cast<int>(3 * want.size()));
  CHECK(loop.counters().stalls == 1);
  CHECK((loop.errors_seen() & can::kErrorSensorStalled) != 0);
  // Detached: no more attempts.
  REQUIRE(loop.AttachRecovery(nullptr).ok());
  CHECK(loop.watchdog() == nullptr);
  const int calls = actions.calls;
  for (int i = 0; i < 1000; ++i) {
    clock.Advance(1'000);
    REQUIRE(loop.Tick().ok());
  }
  CHECK(actions.calls == calls);
}

TEST_CASE("run_loop + ServiceChannel: sensor.stall_ms written in maintenance is in force on leaving (heartbeat, watchdog)") {
  Rig rig(32);
  auto& [w, bus, clock, t0, tx] = rig;
  GatedSource source(w.frame0.image.depth, t0);
  ScheduledFrames hand = rig.Hand(1000);
  RunLoop loop;
  REQUIRE(rig.Init(loop, source).ok());
  LoggedActions actions(clock, source, /*revive_at=*/1);
  REQUIRE(loop.AttachRecovery(&actions).ok());
  PipelineConfig live = w.host->pipeline().config();
  ServiceChannelOptions opt;
  opt.settings.sensor.stall_ms = 200;
  std::unique_ptr<ServiceChannel> ch = AttachService(loop, live, opt);
  for (int i = 0; i < 12; ++i) {
    Step(loop, clock, &hand, bus.peer());
    (void)bus.Drain();
  }
  REQUIRE(loop.state() == can::ModuleState::kIdle);
  static service::ServiceResponse resp;
  service::ServiceRequest get;
  get.kind = service::RequestKind::kGetConfig;
  REQUIRE(ServiceExchange(loop, clock, bus, get, resp));
  bool listed = false;
  for (std::size_t i = 0; i < resp.value_count; ++i) listed |= resp.values[i].field == 140 && resp.values[i].integer == 200;
  CHECK(listed);
  hand.Publish(clock.now(), bus.peer());
  REQUIRE(ServiceExchange(loop, clock, bus, MaintenanceRequest(1, true), resp));
  REQUIRE(resp.reason == service::Reason::kOk);
  REQUIRE(ServiceExchange(loop, clock, bus, SetOne(2, {140, service::ValueKind::kInteger, 0.0f, 10, false}), resp));
  CHECK(resp.reason == service::Reason::kOutOfRange);
  CHECK(resp.field == 140);
  REQUIRE(ServiceExchange(loop, clock, bus, SetOne(3, {140, service::ValueKind::kInteger, 0.0f, 600, false}), resp));
  REQUIRE_MESSAGE(resp.reason == service::Reason::kOk, resp.message);
  CHECK(loop.stall_us() == 200'000);  // not before leaving maintenance
  REQUIRE(ServiceExchange(loop, clock, bus, MaintenanceRequest(4, false), resp));
  REQUIRE(resp.reason == service::Reason::kOk);
  CHECK(loop.stall_us() == 600'000);
  CHECK(loop.counters().settings_applied == 1);
  // The sensor stalls: no flag and no attempt at 200 ms, both at 600 ms.
  (void)bus.Drain();
  source.alive = false;
  const std::int64_t last = source.last_taken_us;
  while (clock.now() < last + 900'000) {
    clock.Advance(1'000);
    hand.Publish(clock.now(), bus.peer());
    REQUIRE(loop.Tick().ok());
  }
  const DecodedOut d = Decode(bus.Drain());
  std::int64_t first_flag = -1;
  for (const auto& [t, st] : d.status) {
    const bool stalled = (st.errors & can::kErrorSensorStalled) != 0;
    if (t < last + 600'000) CHECK_FALSE(stalled);
    if (stalled && first_flag < 0) first_flag = t;
  }
  CHECK(first_flag >= last + 600'000);
  CHECK(first_flag <= last + 600'000 + 1'000);
  REQUIRE(actions.log.size() >= 3);
  CHECK(actions.log[0].t_us >= last + 600'000);
  CHECK(actions.log[0].t_us < last + 600'000 + 1'000);  // the first 1 ms tick at or after it
}

}  // namespace gw::host
