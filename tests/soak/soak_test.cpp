// The soak (issue #18): the real RunLoop and the real pipeline on a simulated clock (no
// sleeping) for GW_SOAK_FRAMES depth frames (default 30 000; scripts/soak.sh 2600000 is 24 h at
// 30 Hz), cycling three pre-rendered simulated sessions held in memory:
//   sponge grasp (deforms), brick slip (deforms, contact lost, object falls), rigid block grasp.
// Before every session a 40-slot gap (1.33 s) injects, at fixed points:
//   slots  0..11  sensor stall (no frame for 400 ms > stall_us 200 ms); the hand is silent too;
//                 at slot 0 the grasp is re-armed (Pipeline::Reset, the next object's rig pose),
//                 at slot 5 three CAN error frames arrive;
//   slots 12..29  frames (the next session's first) with no joint sample: stale, not processed;
//   slots 30..39  the hand sends samples beyond the URDF's limits: refused, not processed;
//   slots 12..36  the listener stops reading: the bus refuses the loop's sends (full bus).
// The hand's joints arrive over the loop's bus (GW_JOINTS, encoded per slot); what the loop
// sends is decoded by protocol/'s FrameReceiver on the listener's side.
// Truth, independent of the loop: each session's events from a direct Pipeline pass over the
// same frames and the same wire-quantised joints (decoded by a JointTrack of its own), checked
// against what the session is (the sponge deforms, the slip is released and falls, the rigid
// block never deforms); the counters against the numbers injected by the schedule; frame
// indices and timestamps against the slot times the clock was set to.
// The run starts at 2^32 us - 4.2 min (the loop's times cross 2^32 us, where a 32-bit
// microsecond counter would wrap) and at frame index 2^31 - 20 000 (the index passes 2^31 and
// the events' 24-bit wire index wraps, by design, inside the 30 000-frame run).
// Checks: RSS after the first cycle vs at the end within 1 %; 0 allocations after the first
// cycle; every expected event of every cycle, in order, at its frame; counters equal to the
// injected faults. Speed is printed, never asserted.
// The re-arm between grasps is the test's (Pipeline::Reset at gap slot 0): the run loop has
// none. Every event kind fires once per grasp (grasp/grasp_evaluation.h) and RunLoop never
// resets the pipeline (only a rebuild on leaving maintenance does, and maintenance is refused
// once a grasp has latched SUPERVISING), so without it only the first cycle's events come out
// (checked by hand: 3 of 16 events in 4 cycles).
#include "runtime/run_loop.h"

#include <doctest/doctest.h>
#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "can/loopback_bus.h"
#include "core/alloc_counter.h"
#include "host/pipeline_host.h"
#include "host/sim_source.h"
#include "protocol/frame_receiver.h"
#include "protocol/joint_frames.h"
#include "runtime/bus_output.h"

namespace gw::host {
namespace {

constexpr std::int64_t kT0 = 4'294'967'296 - 250'000'000;  // 2^32 us - 250 s
// 2^31 - 20 000: the index crosses 2^31 (a signed 32-bit index would turn negative) where its
// low 24 bits, the events' wire index, wrap (2^31 is a multiple of 2^24).
constexpr std::uint32_t kIndexBase = (1u << 31) - 20'000;
constexpr int kStallSlots = 12, kStaleSlots = 18, kRefusedSlots = 10;
constexpr int kGapSlots = kStallSlots + kStaleSlots + kRefusedSlots;  // 40
constexpr int kErrorFrameSlot = 5, kErrorFramesPerGap = 3;
// The listener reads nothing for 25 slots (833 ms: 8 or 9 statuses, more than its queue holds,
// so every gap has refused sends); it reads again 3 slots before the session's first frame, so
// the backlog is out before the next measurement.
constexpr int kBlockBegin = 12, kBlockEnd = 37;
constexpr std::size_t kListenerQueue = 5;  // the listener's receive queue (frames)

std::int64_t Due(std::uint64_t slot) { return kT0 + static_cast<std::int64_t>(slot) * 1'000'000 / 30; }
// The slot whose due time is t, or -1 when t is no slot's time.
std::int64_t SlotAt(std::int64_t t) {
  if (t < kT0) return -1;
  const std::int64_t k = (t - kT0) * 30 / 1'000'000;
  for (std::int64_t j = k; j <= k + 1; ++j)
    if (Due(static_cast<std::uint64_t>(j)) == t) return j;
  return -1;
}

// Resident bytes from /proc/self/statm, read with open/read (fopen would allocate its FILE and
// buffer: the progress lines are inside the measured part).
std::uint64_t RssBytes() {
  const int fd = open("/proc/self/statm", O_RDONLY);
  REQUIRE(fd >= 0);
  char buf[128] = {};
  const ssize_t n = read(fd, buf, sizeof buf - 1);
  close(fd);
  REQUIRE(n > 0);
  unsigned long long size = 0, resident = 0;
  REQUIRE(std::sscanf(buf, "%llu %llu", &size, &resident) == 2);
  return static_cast<std::uint64_t>(resident) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

// Allocation-free progress output (write(2) of a stack buffer).
void Say(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void Say(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n > 0) (void)!write(1, buf, static_cast<std::size_t>(std::min(n, static_cast<int>(sizeof buf) - 1)));
}

struct ExpectedEvent {
  int frame = 0;  // in the session
  EventKind kind = EventKind::kDeformed;
};

struct Session {
  std::string name;
  std::vector<std::vector<std::uint16_t>> depth;
  std::vector<std::vector<std::uint8_t>> rgb;
  std::vector<std::vector<float>> joints;
  Eigen::Isometry3f camera_T_base = Eigen::Isometry3f::Identity();
  std::vector<ExpectedEvent> events;
  int frames() const { return static_cast<int>(depth.size()); }
};

enum class Hand : std::uint8_t { kSilent, kGood, kBad };
struct Slot {
  bool frame = false;  // a depth frame is due
  int session = 0;
  int local = 0;       // the session's frame shown (0 in the gap)
  bool in_session = false;
  Hand hand = Hand::kSilent;
  bool rearm = false;
  int error_frames = 0;
  bool block = false;
};

// One cycle: for each session, the gap, then the session.
struct Schedule {
  std::vector<Slot> slots;
  std::vector<std::pair<int, EventKind>> events;  // (slot in the cycle, kind), in order
  std::uint64_t frames = 0, processed = 0, stale = 0, refused = 0, stalls = 0, error_frames = 0, samples = 0;
  Schedule(const std::vector<Session>& sessions) {
    for (int s = 0; s < static_cast<int>(sessions.size()); ++s) {
      for (int r = 0; r < kGapSlots; ++r) {
        Slot x;
        x.session = s;
        x.frame = r >= kStallSlots;
        x.hand = r >= kStallSlots + kStaleSlots ? Hand::kBad : Hand::kSilent;
        x.rearm = r == 0;
        x.error_frames = r == kErrorFrameSlot ? kErrorFramesPerGap : 0;
        x.block = r >= kBlockBegin && r < kBlockEnd;
        slots.push_back(x);
      }
      const int start = static_cast<int>(slots.size());
      for (int i = 0; i < sessions[static_cast<std::size_t>(s)].frames(); ++i) {
        Slot x;
        x.session = s;
        x.local = i;
        x.frame = true;
        x.in_session = true;
        x.hand = Hand::kGood;
        slots.push_back(x);
      }
      for (const ExpectedEvent& e : sessions[static_cast<std::size_t>(s)].events) events.emplace_back(start + e.frame, e.kind);
      frames += static_cast<std::uint64_t>(kStaleSlots + kRefusedSlots + sessions[static_cast<std::size_t>(s)].frames());
      processed += static_cast<std::uint64_t>(sessions[static_cast<std::size_t>(s)].frames());
      stale += kStaleSlots;
      refused += kRefusedSlots;
      stalls += 1;
      error_frames += kErrorFramesPerGap;
      samples += static_cast<std::uint64_t>(kRefusedSlots + sessions[static_cast<std::size_t>(s)].frames());
    }
  }
  const Slot& At(std::uint64_t slot) const { return slots[slot % slots.size()]; }
};

class SoakSource final : public FrameSource {
 public:
  SoakSource(const Schedule& sch, const std::vector<Session>& sessions, std::uint64_t total_slots)
      : sch_(sch), sessions_(sessions), total_(total_slots) {
    Advance();
  }
  Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override {
    got = false;
    if (AtEnd() || Due(next_) > now_us) return Status::Ok();
    std::uint64_t k = next_;
    next_ = k + 1;
    Advance();
    while (!AtEnd() && Due(next_) <= now_us) {  // a newer one is due: pass over k
      ++skipped_;
      k = next_;
      ++next_;
      Advance();
    }
    const Slot& x = sch_.At(k);
    const Session& s = sessions_[static_cast<std::size_t>(x.session)];
    out.index = kIndexBase + static_cast<std::uint32_t>(k);
    out.t_us = Due(k);
    out.depth = s.depth[static_cast<std::size_t>(x.local)];
    out.rgb = s.rgb[static_cast<std::size_t>(x.local)];
    got = true;
    ++delivered_;
    return Status::Ok();
  }
  bool AtEnd() const override { return next_ >= total_; }
  std::int64_t NextDueUs() const override { return AtEnd() ? kNeverUs : Due(next_); }
  std::uint64_t skipped() const override { return skipped_; }
  std::uint64_t delivered() const { return delivered_; }

 private:
  void Advance() {
    while (next_ < total_ && !sch_.At(next_).frame) ++next_;
  }
  const Schedule& sch_;
  const std::vector<Session>& sessions_;
  std::uint64_t total_;
  std::uint64_t next_ = 0;
  std::uint64_t skipped_ = 0;
  std::uint64_t delivered_ = 0;
};

// Receives from the hand's loopback pair, sends into the listener's.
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

// Status frames as the loop queued them: on a period boundary or not (allocation-free).
struct QueueWatch final : RunObserver {
  std::uint32_t status_id = can::CanIdPlan{}.status;
  std::int64_t start = 0, period = 100'000;
  std::uint64_t periodic = 0, off_period = 0, periodic_repeats = 0;
  std::int64_t last_periodic = -1;
  void OnFrame(const RunFrame&) override {}
  void OnQueued(const can::CanFrame& f, std::int64_t now_us) override {
    if (f.id != status_id || f.extended) return;
    if ((now_us - start) % period == 0) {
      ++periodic;
      if (now_us == last_periodic) ++periodic_repeats;
      last_periodic = now_us;
    } else {
      ++off_period;
    }
  }
};

// The service seam with no service behind it: what the loop shows as its diagnostics each Tick
// (LoopDiagnostics, copied without allocating).
struct DiagnosticsWatch final : ServicePort {
  std::uint64_t observed = 0, tx_dropped = 0, bus_errors = 0, source_skipped = 0;
  const RunCounters* counters = nullptr;
  Status OnFrame(const can::CanFrame&, std::int64_t) override { return Status::Ok(); }
  void Tick(std::int64_t) override {}
  bool PopTx(can::CanFrame&, std::int64_t) override { return false; }
  void SetState(can::ModuleState) override {}
  void Observe(const LoopDiagnostics& d) override {
    ++observed;
    tx_dropped = d.tx_dropped;
    bus_errors = d.bus_errors;
    source_skipped = d.source_skipped;
    counters = d.counters;
  }
};

constexpr int kKinds = 5;
const char* KindName(int k) { return k >= 1 && k <= 4 ? EventKindName(static_cast<EventKind>(k)) : "?"; }

std::uint64_t SoakFrames() {
  const char* e = std::getenv("GW_SOAK_FRAMES");
  if (e == nullptr || *e == '\0') return 30'000;
  const unsigned long long v = std::strtoull(e, nullptr, 10);
  return v > 0 ? v : 30'000;
}

// Renders one session into memory and the matching rig pose.
Session Render(const char* name, const char* object, const char* kind, int frames, std::uint32_t seed,
               const DeploymentConfig& base, DeploymentConfig& cfg_out) {
  SimOptions opt;
  opt.object = object;
  opt.kind = kind;
  opt.frames = frames;
  opt.seed = seed;
  sim::SequenceGenerator gen;
  REQUIRE(MakeSimulation(opt, base, gen, cfg_out).ok());
  Session s;
  s.name = name;
  s.camera_T_base = cfg_out.pipeline.camera_T_base;
  sim::SequenceFrame f;
  for (int i = 0; i < frames; ++i) {
    REQUIRE(gen.Render(i, f).ok());
    s.depth.push_back(f.image.depth);
    s.rgb.push_back(f.image.rgb);
    s.joints.push_back(f.joints);
  }
  return s;
}

// The session's events from the pipeline alone, on the joints as the wire carries them.
void ReferencePass(Pipeline& pipeline, const HandModel& model, Session& s) {
  JointTrack track;
  REQUIRE(track.Configure(can::CanIdPlan{}, JointInput::kGeneric, model).ok());
  REQUIRE(pipeline.Reset().ok());
  pipeline.set_camera_T_base(s.camera_T_base);
  FrameOutput out;
  for (int i = 0; i < s.frames(); ++i) {
    can::CanFrame frames[can::kMaxJointFrames];
    Result<std::size_t> n =
        can::EncodeJointSample(s.joints[static_cast<std::size_t>(i)], static_cast<std::uint8_t>(i), can::CanIdPlan{}.joints, frames);
    REQUIRE(n.ok());
    for (std::size_t j = 0; j < *n; ++j) {
      can::Received r;
      REQUIRE(track.Receive(frames[j], i, r).ok());
    }
    REQUIRE(pipeline.CheckJoints(track.joints()).ok());
    REQUIRE(pipeline
                .Process(FrameInput{static_cast<std::uint32_t>(i), s.depth[static_cast<std::size_t>(i)],
                                    s.rgb[static_cast<std::size_t>(i)], track.joints()},
                         out)
                .ok());
    for (const GraspEvent& e : out.events) s.events.push_back({i, e.kind});
  }
}

bool Has(const Session& s, EventKind k) {
  for (const ExpectedEvent& e : s.events)
    if (e.kind == k) return true;
  return false;
}

}  // namespace

TEST_CASE("soak: the run loop for GW_SOAK_FRAMES frames on a simulated clock, faults injected, nothing drifts or leaks") {
  const std::uint64_t want_frames = SoakFrames();
  const auto wall0 = std::chrono::steady_clock::now();

  // --- Sessions, rendered once; the truth of their events -----------------------------------
  Result<DeploymentConfig> base = LoadDeployment("");
  REQUIRE(base.ok());
  std::vector<Session> sessions;
  DeploymentConfig cfg0, cfg;
  sessions.push_back(Render("sponge grasp", "sponge", "grasp", 140, 7, *base, cfg0));
  sessions.push_back(Render("brick slip", "brick", "slip", 230, 11, *base, cfg));
  sessions.push_back(Render("block grasp (rigid)", "block", "grasp", 120, 5, *base, cfg));
  Result<std::unique_ptr<PipelineHost>> hosted = PipelineHost::Create(cfg0);
  REQUIRE(hosted.ok());
  PipelineHost& host = **hosted;
  Pipeline& pipeline = host.pipeline();
  for (Session& s : sessions) ReferencePass(pipeline, host.model(), s);
  for (const Session& s : sessions) {
    std::string list;
    for (const ExpectedEvent& e : s.events) list += std::string(" ") + EventKindName(e.kind) + "@" + std::to_string(e.frame);
    MESSAGE(s.name << ": " << s.frames() << " frames, events:" << list);
  }
  // What each session is, independent of the pipeline's details.
  REQUIRE(Has(sessions[0], EventKind::kDeformed));
  REQUIRE(Has(sessions[1], EventKind::kContactLost));
  REQUIRE(Has(sessions[1], EventKind::kObjectFell));
  REQUIRE_FALSE(Has(sessions[2], EventKind::kDeformed));

  const Schedule sch(sessions);
  const std::uint64_t cycle_slots = sch.slots.size();
  const std::uint64_t cycles = (want_frames + sch.frames - 1) / sch.frames;  // whole cycles
  const std::uint64_t total_slots = cycles * cycle_slots;
  REQUIRE(cycles >= 2);  // the first one is the warm-up

  // --- The loop on its buses ------------------------------------------------------------------
  can::LoopbackPair hand_pair(64, false);                // the hand -> the loop
  can::LoopbackPair listen_pair(kListenerQueue, false);  // the loop -> the listener
  SplitBus bus(hand_pair.a(), listen_pair.a());
  can::LoopbackBus& hand = hand_pair.b();
  can::LoopbackBus& listener = listen_pair.b();
  SoakSource source(sch, sessions, total_slots);
  ManualLoopClock clock;
  clock.Set(kT0);
  std::vector<can::TxQueue::Entry> tx(32);
  RunLoopConfig lcfg;
  RunLoop loop;
  REQUIRE(loop.Init(lcfg, pipeline, host.model(), bus, source, clock, tx).ok());
  QueueWatch watch;
  watch.start = kT0;
  watch.period = lcfg.status_period_us;
  loop.set_observer(&watch);
  DiagnosticsWatch diagnostics;
  loop.set_service(&diagnostics);

  can::FrameReceiver rx;
  REQUIRE(rx.Configure(can::CanIdPlan{}, 0).ok());
  const can::CanIdPlan plan;
  std::vector<float> bad(sessions[0].joints[0]);
  const Joint& j1 = host.model().joints()[static_cast<std::size_t>(host.model().actuated_joint(1))];

  // Everything the listener learns (plain counters: nothing allocates in the measured part).
  std::uint64_t seen[kKinds] = {}, expected[kKinds] = {};
  std::uint64_t event_out_of_place = 0, event_missing = 0, event_frame_wrong = 0, event_lost_before = 0;
  std::uint64_t decode_errors = 0, measurements = 0, measurement_time_wrong = 0, statuses = 0;
  std::uint64_t status_uptime_wrong = 0, status_dirty_in_session = 0, wraps_seen = 0;
  std::uint64_t gaps_stall_bit = 0, gaps_stale_bit = 0, gaps_can_bit = 0, hand_samples = 0, hand_refused = 0;
  std::uint64_t rearm_failures = 0, tick_errors = 0, bus_time_backwards = 0;
  std::int64_t last_bus_t = 0;
  std::uint64_t cycle_seen = 0;    // the cycle whose events are being matched
  std::size_t next_expected = 0;   // in sch.events
  std::uint64_t gap_id = ~0ull;    // the gap the latest status fell into
  std::uint8_t gap_bits = 0;
  std::uint32_t last_wire_frame = 0;
  auto close_gap = [&] {
    if (gap_id == ~0ull) return;
    gaps_stall_bit += (gap_bits & can::kErrorSensorStalled) != 0;
    gaps_stale_bit += (gap_bits & can::kErrorJointsStale) != 0;
    gaps_can_bit += (gap_bits & can::kErrorCan) != 0;
  };
  auto finish_cycle = [&](std::uint64_t c) {
    while (cycle_seen < c) {
      event_missing += sch.events.size() - next_expected;
      next_expected = 0;
      ++cycle_seen;
    }
  };
  for (const auto& e : sch.events) expected[static_cast<int>(e.second)] += cycles;

  auto on_listener_frame = [&](const can::BusFrame& b) {
    if (b.t_us < last_bus_t) ++bus_time_backwards;
    last_bus_t = b.t_us;
    can::Received r;
    if (!rx.Receive(b.ToClassic(), r).ok()) {
      ++decode_errors;
      return;
    }
    const std::int64_t k = SlotAt(b.t_us);
    if (r.kind == can::FrameKind::kMeasurement) {
      ++measurements;
      // Sent in the Tick that processed the frame: at the frame's slot time, a session frame.
      if (k < 0 || !sch.At(static_cast<std::uint64_t>(k)).in_session) ++measurement_time_wrong;
    } else if (r.kind == can::FrameKind::kEvent) {
      const int kind = static_cast<int>(FromWire(r.event.event).kind);
      ++seen[kind >= 0 && kind < kKinds ? kind : 0];
      event_lost_before += r.event.e2e.lost_before;
      if (k < 0) {
        ++event_out_of_place;
        return;
      }
      const std::uint64_t slot = static_cast<std::uint64_t>(k);
      // The frame index on the wire is the one the clock says: base + slot, mod 2^24.
      if (r.event.event.frame != ((kIndexBase + static_cast<std::uint32_t>(slot)) & can::kEventFrameMask)) ++event_frame_wrong;
      if (r.event.event.frame < last_wire_frame) ++wraps_seen;
      last_wire_frame = r.event.event.frame;
      finish_cycle(slot / cycle_slots);
      const int in_cycle = static_cast<int>(slot % cycle_slots);
      if (next_expected < sch.events.size() && sch.events[next_expected].first == in_cycle &&
          static_cast<int>(sch.events[next_expected].second) == kind) {
        ++next_expected;
      } else {
        ++event_out_of_place;
      }
    } else if (r.kind == can::FrameKind::kStatus) {
      ++statuses;
      // Queued at most a blocked second before it was sent.
      const std::int64_t up = (b.t_us - kT0) / 1'000'000;
      if (static_cast<std::int64_t>(r.status.uptime_s) > up || static_cast<std::int64_t>(r.status.uptime_s) < up - 2) ++status_uptime_wrong;
      const std::uint64_t slot = static_cast<std::uint64_t>((b.t_us - kT0) * 30 / 1'000'000);
      const std::uint64_t c = slot / cycle_slots;
      const std::uint64_t in_cycle = slot % cycle_slots;
      const Slot& x = sch.slots[in_cycle];
      // Which gap (cycle, session) this status belongs to: the gap itself and its session's
      // first 4 frames (the window that saw the faults).
      const std::uint64_t gid = c * sessions.size() + static_cast<std::uint64_t>(x.session);
      if (gid != gap_id) {
        close_gap();
        gap_id = gid;
        gap_bits = 0;
      }
      if (!x.in_session || x.local < 4) {
        gap_bits = static_cast<std::uint8_t>(gap_bits | r.status.errors);
      } else if (r.status.errors != 0) {
        ++status_dirty_in_session;
      }
    }
  };

  // --- Run ------------------------------------------------------------------------------------
  std::uint64_t slot = 0;
  bool blocked = false;
  std::uint64_t rss_warm = 0, alloc_warm = 0;
  auto wall_run0 = std::chrono::steady_clock::now();
  auto last_progress = wall_run0;
  const char* pe = std::getenv("GW_SOAK_PROGRESS");  // frames between progress lines
  const std::uint64_t progress_every = pe != nullptr && std::strtoull(pe, nullptr, 10) > 0 ? std::strtoull(pe, nullptr, 10) : 50'000;
  std::uint64_t next_progress = progress_every;
  Say("soak: %" PRIu64 " cycles of %" PRIu64 " slots (%" PRIu64 " frames each), %" PRIu64 " frames, %.2f simulated h\n", cycles,
      cycle_slots, sch.frames, cycles * sch.frames, static_cast<double>(Due(total_slots) - kT0) / 3.6e9);
  // Until every slot is played, the loop has sent everything and the listener read it.
  while (slot < total_slots || !loop.done() || listener.pending() > 0) {
    std::int64_t t = loop.NextDueUs();
    if (slot < total_slots) t = std::min(t, Due(slot));
    if (t > clock.now()) clock.Set(t);
    if (slot < total_slots && Due(slot) <= clock.now()) {
      const Slot& x = sch.At(slot);
      const Session& s = sessions[static_cast<std::size_t>(x.session)];
      if (x.rearm) {
        // A new grasp (the next object): the pipeline's grasp state re-armed (by the test: the
        // loop cannot, see the file comment) and the rig's pose for the next object.
        if (!pipeline.Reset().ok()) ++rearm_failures;
        pipeline.set_camera_T_base(s.camera_T_base);
      }
      for (int i = 0; i < x.error_frames; ++i) {
        can::BusFrame ef;
        ef.error = true;
        ef.id = 0x004;  // CAN_ERR_CRTL: controller problems
        ef.len = 8;
        ef.t_us = clock.now();
        if (!hand.Send(ef).ok()) ++hand_refused;
      }
      if (x.hand != Hand::kSilent) {
        std::span<const float> q = s.joints[static_cast<std::size_t>(x.local)];
        if (x.hand == Hand::kBad) {
          std::copy(q.begin(), q.end(), bad.begin());
          bad[1] = j1.upper + 0.5f;
          q = bad;
        }
        can::CanFrame frames[can::kMaxJointFrames];
        Result<std::size_t> n = can::EncodeJointSample(q, static_cast<std::uint8_t>(hand_samples), plan.joints, frames);
        if (n.ok()) {
          for (std::size_t i = 0; i < *n; ++i)
            if (!hand.Send(can::BusFrame::FromClassic(frames[i], clock.now())).ok()) ++hand_refused;
        } else {
          ++hand_refused;
        }
        ++hand_samples;
      }
      blocked = x.block;
      ++slot;
      if (slot == cycle_slots) {  // warm-up over: one whole cycle, every path taken once
        rss_warm = RssBytes();
        alloc_warm = alloc::Count();
        Eigen::internal::set_is_malloc_allowed(false);
        wall_run0 = std::chrono::steady_clock::now();
      }
    }
    if (!loop.Tick().ok()) {
      ++tick_errors;
      break;
    }
    if (!blocked) {
      can::BusFrame b;
      bool got = true;
      while (listener.Receive(b, got).ok() && got) on_listener_frame(b);
    }
    const std::uint64_t taken = loop.counters().frames;
    if (taken >= next_progress) {
      next_progress += progress_every;
      const auto now = std::chrono::steady_clock::now();
      const double wall = std::chrono::duration<double>(now - wall0).count();
      const double since = std::chrono::duration<double>(now - last_progress).count();
      last_progress = now;
      const RunCounters& pc = loop.counters();
      Say("soak: %" PRIu64 " frames, %.2f simulated h, wall %.0f s, %.0f frames/s (last %" PRIu64 "), RSS %.1f MiB, allocations %" PRIu64
          "; events seen %" PRIu64 "/%" PRIu64 "/%" PRIu64 " (deformed/contact-lost/object-fell), out of place %" PRIu64
          ", missing %" PRIu64 "; stalls %" PRIu64 ", stale %" PRIu64 ", refused %" PRIu64 ", CAN error frames %" PRIu64
          ", sends refused %" PRIu64 ", TX dropped %" PRIu64 "\n",
          taken, static_cast<double>(clock.now() - kT0) / 3.6e9, wall, static_cast<double>(progress_every) / since,
          progress_every, static_cast<double>(RssBytes()) / 1048576.0, rss_warm != 0 ? alloc::Count() - alloc_warm : 0,
          seen[1], seen[2], seen[3], event_out_of_place, event_missing, pc.stalls, pc.stale_frames, pc.refused_frames,
          pc.rx_error_frames, pc.tx_refused, loop.tx().dropped());
    }
  }
  const std::uint64_t allocations = alloc::Count() - alloc_warm;
  Eigen::internal::set_is_malloc_allowed(true);
  const std::uint64_t rss_end = RssBytes();
  close_gap();
  finish_cycle(cycles);
  const auto wall1 = std::chrono::steady_clock::now();
  const double wall_total = std::chrono::duration<double>(wall1 - wall0).count();
  const double wall_loop = std::chrono::duration<double>(wall1 - wall_run0).count();

  // --- Report ---------------------------------------------------------------------------------
  const RunCounters& c = loop.counters();
  const std::uint64_t gaps = cycles * sessions.size();
  const double rss_change = (static_cast<double>(rss_end) - static_cast<double>(rss_warm)) / static_cast<double>(rss_warm);
  Say("soak: done: %" PRIu64 " frames (%" PRIu64 " processed) in %" PRIu64 " cycles, %.3f simulated h, wall %.1f s (%.1f s after warm-up, %.3f ms/frame)\n",
      c.frames, c.processed, cycles, static_cast<double>(clock.now() - kT0) / 3.6e9, wall_total, wall_loop,
      1e3 * wall_loop / static_cast<double>(c.frames - sch.frames));
  Say("soak: RSS after warm-up %.2f MiB, at the end %.2f MiB (%+.3f %%); allocations after warm-up %" PRIu64 " (%.6f per frame)\n",
      static_cast<double>(rss_warm) / 1048576.0, static_cast<double>(rss_end) / 1048576.0, 100.0 * rss_change, allocations,
      static_cast<double>(allocations) / static_cast<double>(c.frames - sch.frames));
  for (int k = 1; k < kKinds; ++k)
    Say("soak: events %-13s expected %" PRIu64 ", seen %" PRIu64 "\n", KindName(k), expected[k], seen[k]);
  Say("soak: events out of place %" PRIu64 ", missing %" PRIu64 ", wrong frame index %" PRIu64 ", 24-bit index wraps seen %" PRIu64 "\n",
      event_out_of_place, event_missing, event_frame_wrong, wraps_seen);
  Say("soak: faults injected / counted: stalls %" PRIu64 "/%" PRIu64 ", stale frames %" PRIu64 "/%" PRIu64
      ", refused frames %" PRIu64 "/%" PRIu64 ", CAN error frames %" PRIu64 "/%" PRIu64 ", sends refused (full bus) %" PRIu64 "/%" PRIu64 "\n",
      gaps, c.stalls, gaps * kStaleSlots, c.stale_frames, gaps * kRefusedSlots, c.refused_frames, gaps * kErrorFramesPerGap,
      c.rx_error_frames, listen_pair.a().counters().tx_dropped, c.tx_refused);
  Say("soak: status frames %" PRIu64 " (periodic %" PRIu64 ", stall onsets %" PRIu64 "), gaps with stalled/stale/CAN bit %" PRIu64 "/%" PRIu64 "/%" PRIu64
      " of %" PRIu64 "; measurements %" PRIu64 "; TX dropped %" PRIu64 "\n",
      statuses, watch.periodic, watch.off_period, gaps_stall_bit, gaps_stale_bit, gaps_can_bit, gaps, measurements, loop.tx().dropped());

  // --- Checks ---------------------------------------------------------------------------------
  CHECK(tick_errors == 0);
  CHECK(rearm_failures == 0);
  CHECK(hand_refused == 0);
  CHECK(source.skipped() == 0);
  // Memory: flat, and nothing allocated per frame after the first cycle.
  CHECK(std::abs(rss_change) <= 0.01);
  CHECK(allocations == 0);
  // Frames: every one delivered, processed or counted for its fault.
  CHECK(c.frames == cycles * sch.frames);
  CHECK(source.delivered() == c.frames);
  CHECK(c.processed == cycles * sch.processed);
  CHECK(c.stale_frames == cycles * sch.stale);
  CHECK(c.refused_frames == cycles * sch.refused);
  CHECK(c.frames == c.processed + c.stale_frames + c.refused_frames);
  CHECK(c.maintenance_frames == 0);
  CHECK(c.overload_frames == 0);
  CHECK(c.stalls == cycles * sch.stalls);
  CHECK(c.rx_error_frames == cycles * sch.error_frames);
  CHECK(c.rx_failures == 0);
  CHECK(c.rx_frames == hand.counters().tx_frames);
  CHECK(loop.joints().counters().samples == cycles * sch.samples);
  CHECK(hand_samples == cycles * sch.samples);
  CHECK(loop.joints().counters().decode_errors == 0);
  // Events: the expected ones, each cycle, in order, at their frame.
  for (int k = 1; k < kKinds; ++k) {
    CAPTURE(k);
    CHECK(seen[k] == expected[k]);
  }
  CHECK(event_out_of_place == 0);
  CHECK(event_missing == 0);
  CHECK(event_frame_wrong == 0);
  CHECK(event_lost_before == 0);
  std::uint64_t expected_events = 0;
  for (int k = 1; k < kKinds; ++k) expected_events += expected[k];
  CHECK(c.events == expected_events);
  // The 24-bit wire index wraps where the frame index crosses 2^24 (designed: event_frame.h).
  const std::uint64_t last_index = kIndexBase + total_slots;
  if (last_index >= (std::uint64_t{1} << 31)) CHECK(wraps_seen >= 1);
  // Measurements: one per processed frame, each at its frame's slot time.
  CHECK(c.measurements == c.processed);
  CHECK(measurements == c.processed);
  CHECK(measurement_time_wrong == 0);
  // Status: one per period (none missed, none twice), an extra one only at a stall onset; the
  // faults of every gap reported; clean while supervising.
  const std::int64_t elapsed = clock.now() - kT0;
  CHECK(c.status_slots_missed == 0);
  CHECK(watch.periodic == static_cast<std::uint64_t>(elapsed / lcfg.status_period_us) + 1);
  CHECK(watch.periodic_repeats == 0);
  CHECK(watch.off_period <= c.stalls);
  CHECK(c.status_frames == watch.periodic + watch.off_period);
  CHECK(statuses == c.status_frames);
  CHECK(status_uptime_wrong == 0);
  CHECK(status_dirty_in_session == 0);
  CHECK(gaps_stall_bit == gaps);
  CHECK(gaps_stale_bit == gaps);
  CHECK(gaps_can_bit == gaps);
  // The bus: every queued frame sent (the full bus delays, never drops), refusals counted on
  // both sides, nothing lost or repeated on the wire, time never backwards.
  CHECK(c.tx_refused >= gaps);  // at least one refusal per gap (kBlockEnd's comment)
  CHECK(c.tx_refused == listen_pair.a().counters().tx_dropped);
  CHECK(c.tx_errors == 0);
  CHECK(c.encode_errors == 0);
  CHECK(loop.tx().dropped() == 0);
  CHECK(loop.tx().empty());
  CHECK(c.tx_sent == c.measurements + c.events + c.status_frames);
  CHECK(decode_errors == 0);
  CHECK(rx.counters().crc_errors == 0);
  CHECK(rx.counters().sequence_errors == 0);
  CHECK(rx.event_e2e().lost_frames == 0);
  CHECK(rx.status_e2e().lost_frames == 0);
  CHECK(rx.measurement_e2e().lost_frames == 0);
  CHECK(bus_time_backwards == 0);
  // A run past 2^32 us (30 000 frames are) kept going across it: frames still sent after it.
  if (Due(total_slots) > (std::int64_t{1} << 32)) CHECK(last_bus_t > (std::int64_t{1} << 32));
  CHECK(c.frames >= want_frames);
  // Nothing else happened: no service traffic, no maintenance, no foreign frames.
  CHECK(c.service_frames + c.service_errors + c.service_unrouted == 0);
  CHECK(c.maintenance_entered + c.rebuilds + c.rebuild_failures + c.settings_applied == 0);
  CHECK(c.rx_not_classic == 0);
  // The diagnostics the service side is shown: the same counters, the bus's refusals as its
  // errors, nothing dropped or skipped; shown every Tick.
  CHECK(diagnostics.observed == c.ticks);
  CHECK(diagnostics.counters == &c);
  CHECK(diagnostics.bus_errors == listen_pair.a().counters().tx_dropped);
  CHECK(diagnostics.tx_dropped == 0);
  CHECK(diagnostics.source_skipped == 0);
}

}  // namespace gw::host
