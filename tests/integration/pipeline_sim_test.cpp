// The whole pipeline on simulated sequences with ground truth (sim/): the events it must
// and must not raise. Scores (sensitivity etc.) are the evaluate command's business; here only
// facts that hold for any sound detector.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "app/pipeline.h"
#include "core/alloc_counter.h"
#include "sim/sequence.h"

namespace gw {
namespace {

struct Run {
  std::vector<GraspEvent> events;
  int first_contact = -1, contact_end = -1, deformed = -1;
  int first_bending = -1;  // first frame with FrameOutput::bending
  float largest_bend_before_truth = 0.0f;  // m: plate_bend before the truth's deformed onset
  float largest_displacement_before_truth = 0.0f;  // m: the displacement channel, the same
  std::uint64_t allocations = 0;
  std::vector<float> ratio;        // I/O per frame (0 while the object is not measured)
  std::vector<bool> in_hand;       // the simulator's truth per frame
};

// A pipeline for `gen`'s rig and camera (cfg's other settings kept) on `memory`, sized for it.
std::unique_ptr<Pipeline> MakePipeline(const sim::SequenceGenerator& gen, PipelineConfig cfg,
                                       std::vector<std::byte>& memory) {
  cfg.intrinsics = gen.intrinsics();
  cfg.depth_scale = gen.spec().depth_scale;
  cfg.camera_T_base = gen.camera_T_base();
  auto pipeline = std::make_unique<Pipeline>();
  Arena sizing;
  REQUIRE(pipeline->Init(cfg, gen.hand().model(), sizing).ok());
  memory.assign(sizing.used() + Arena::kSlack, std::byte{0});
  Arena arena(memory);
  REQUIRE(pipeline->Init(cfg, gen.hand().model(), arena).ok());
  return pipeline;
}

Run Simulate(sim::ObjectKind object, sim::SequenceKind kind, int grasp = 0,
             sim::HandKind hand = sim::HandKind::kAllegro) {
  Run run;
  sim::SequenceSpec spec;
  spec.object = object;
  spec.kind = kind;
  spec.grasp = grasp;
  spec.hand = hand;
  sim::SequenceGenerator gen;
  REQUIRE(gen.Init(spec).ok());
  std::vector<std::byte> memory;
  auto pipeline = MakePipeline(gen, PipelineConfig{}, memory);
  sim::SequenceFrame fr;
  auto out = std::make_unique<FrameOutput>();
  bool was_contact = false;
  for (int i = 0; i < gen.frames(); ++i) {
    REQUIRE(gen.Render(i, fr).ok());
    alloc::Scope scope;
    REQUIRE(pipeline->Process(FrameInput{static_cast<std::uint32_t>(i), fr.image.depth, fr.image.rgb, fr.joints}, *out).ok());
    run.allocations += scope.allocations();
    for (const GraspEvent& e : out->events) run.events.push_back(e);
    const FrameMeasurements& m = out->measurements;
    run.ratio.push_back(m.object_found && m.object_volume > 0.0
                            ? static_cast<float>(m.intersection_volume / m.object_volume)
                            : 0.0f);
    const sim::GroundTruth& t = gen.truth(i);
    run.in_hand.push_back(t.in_hand);
    if (t.in_contact && run.first_contact < 0) run.first_contact = i;
    if (was_contact && !t.in_contact && run.contact_end < 0) run.contact_end = i;
    if (t.deformed && run.deformed < 0) run.deformed = i;
    if (out->bending && run.first_bending < 0) run.first_bending = i;
    if (run.deformed < 0) run.largest_bend_before_truth = std::max(run.largest_bend_before_truth, out->plate_bend);
    if (run.deformed < 0 && out->touched) {
      run.largest_displacement_before_truth = std::max(run.largest_displacement_before_truth, out->displacement);
    }
    was_contact = t.in_contact;
  }
  for (const GraspEvent& e : run.events) {
    MESSAGE(std::string(EventKindName(e.kind)) << " at frame " << e.frame << " (truth: contact " << run.first_contact
                                  << ", deformed " << run.deformed << ", contact end " << run.contact_end << ")");
  }
  return run;
}

// The truth's release: the first frame the object is no longer in the hand (thumb and one more
// fingertip on it) after it was; -1 if none.
int ReleaseFrame(const Run& r) {
  for (std::size_t i = 1; i < r.in_hand.size(); ++i) {
    if (r.in_hand[i - 1] && !r.in_hand[i]) return static_cast<int>(i);
  }
  return -1;
}

int Count(const Run& r, EventKind k) {
  int n = 0;
  for (const GraspEvent& e : r.events) n += e.kind == k;
  return n;
}

TEST_CASE("a hand closing in the air raises no event") {
  const Run r = Simulate(sim::ObjectKind::kSponge, sim::SequenceKind::kNoContact);
  CHECK(r.events.empty());
  CHECK(r.allocations == 0);
}

TEST_CASE("squeezing the sponge: one deformation event, after contact, no contact loss") {
  const Run r = Simulate(sim::ObjectKind::kSponge, sim::SequenceKind::kGrasp);
  REQUIRE(Count(r, EventKind::kDeformed) == 1);
  CHECK(Count(r, EventKind::kContactLost) == 0);
  const GraspEvent& e = r.events.front();
  CHECK(e.kind == EventKind::kDeformed);
  CHECK(static_cast<int>(e.frame) >= r.first_contact);
  CHECK(e.intersection_level > 0.0f);
  CHECK(r.allocations == 0);
}

// The 10 cm glass reaches into the hand's hull H long before a finger touches it (I/O ~0.3 or more),
// and the fingers entering the crop change its visible surface: deformation must wait for a
// fingertip to touch it (FingertipContact) and be measured against the signature at contact.
TEST_CASE("squeezing the glass: deformed only after the first fingertip contact") {
  const Run r = Simulate(sim::ObjectKind::kGlass, sim::SequenceKind::kGrasp);
  REQUIRE(r.first_contact > 0);
  CHECK(Count(r, EventKind::kDeformed) == 1);
  CHECK(Count(r, EventKind::kContactLost) == 0);
  for (const GraspEvent& e : r.events) {
    if (e.kind == EventKind::kDeformed) CHECK(static_cast<int>(e.frame) >= r.first_contact);
  }
  CHECK(r.allocations == 0);
}

// I(t) is the overlap with the hull of the grasping hand, so it reaches 0 as the object leaves
// that hull, which can be a few frames before or after the last fingertip stops touching it (the
// simulator's in_contact truth); the fingers the sponge held back moving on (finger_stall.h)
// can tell it first. The event must come within 5 frames of that truth, and no more than 2
// before the object leaves the hand (in_hand falls: the suites' release).
TEST_CASE("the sponge slipping out: contact lost when the fingers let go") {
  const Run r = Simulate(sim::ObjectKind::kSponge, sim::SequenceKind::kSlip);
  REQUIRE(r.contact_end > 0);
  const int release = ReleaseFrame(r);
  REQUIRE(release > 0);
  REQUIRE(Count(r, EventKind::kContactLost) == 1);
  for (const GraspEvent& e : r.events) {
    if (e.kind != EventKind::kContactLost) continue;
    MESSAGE("contact lost at " << e.frame << ", released at " << release << ", I/O " << e.intersection_level);
    CHECK(static_cast<int>(e.frame) >= r.contact_end - 5);
    CHECK(static_cast<int>(e.frame) <= r.contact_end + 5);
    CHECK(static_cast<int>(e.frame) >= release - 2);
  }
}

// Sliding out of the hand changes the brick's view (fingers leave, the carton tilts): after the
// grasp has lost contact that change must not read as a deformation (fsm.ends_at_contact_loss).
// The insole: a plate pinched near one end bends as a whole, most at its far end. Grasp variant
// 0's first pinch bends it 3.15 mm there (deformed: >= 3 mm), variant 2's 2.84 mm (not deformed
// until the other fingers close, frame ~176). The deciding channels must never call it deformed
// before the truth does; the displacement channel reads the seen bend below 3 mm until then
// (variant 2's 2.84 mm pinch as 2-3.5 mm: it is measured, not missed). It reads a bend's
// end as the mean of a 15 mm patch (about 0.8 of the end's value) and the far end lies at the
// crop's edge, so variant 0's 3.15 mm is found only when the bend grows (~35 frames later): a
// known latency, bounded here. PlateBend (reported, not deciding) extrapolates its quadratic to
// the ends and still follows the truth within 3 frames.
TEST_CASE("the insole: never deformed before its bend reaches 3 mm") {
  for (const int grasp : {0, 2}) {
    CAPTURE(grasp);
    const Run r = Simulate(sim::ObjectKind::kInsole, sim::SequenceKind::kGrasp, grasp);
    REQUIRE(r.deformed > 0);
    REQUIRE(Count(r, EventKind::kDeformed) == 1);
    const GraspEvent& e = r.events.front();
    CHECK(e.kind == EventKind::kDeformed);
    CHECK(static_cast<int>(e.frame) >= r.deformed);
    CHECK(static_cast<int>(e.frame) <= r.deformed + 40);
    CHECK(r.first_bending >= r.deformed);
    CHECK(r.first_bending <= r.deformed + 3);
    MESSAGE("largest bend before the truth's onset " << 1000.0f * r.largest_bend_before_truth << " mm, displacement "
                                                    << 1000.0f * r.largest_displacement_before_truth << " mm");
    CHECK(r.largest_bend_before_truth < 0.003f);
    // One frame's noise lifts a patch by a few tenths of a millimetre (the 2.84 mm pinch read
    // 3.15 mm once): the FSM's two-frame hold keeps that from an event (checked above).
    CHECK(r.largest_displacement_before_truth < 0.0035f);
    if (grasp == 2) CHECK(r.largest_displacement_before_truth > 0.002f);  // the 2.84 mm pinch is measured
    CHECK(r.allocations == 0);
  }
}

TEST_CASE("the brick slipping out: no deformation event after contact is lost") {
  const Run r = Simulate(sim::ObjectKind::kBrick, sim::SequenceKind::kSlip);
  int lost = -1;
  for (const GraspEvent& e : r.events) {
    if (e.kind == EventKind::kContactLost && lost < 0) lost = static_cast<int>(e.frame);
  }
  REQUIRE(lost >= 0);
  for (const GraspEvent& e : r.events) {
    if (e.kind == EventKind::kDeformed) CHECK(static_cast<int>(e.frame) < lost);
  }
  CHECK(r.allocations == 0);
}

// The three-finger gripper (board/hands/robotiq_3f_gripper.urdf): H is the hull of its fingers'
// solids, not only of three fingertips and the palm, so I/O stays well above contact_off while
// the object is held (the insole's was ~0.026 with the tetrahedron of tips and palm, next to
// contact_on = 0.02; with the finger links ~0.1), and a release still brings it to 0.
TEST_CASE("three-finger gripper: held objects stay in contact, a slipping one is let go") {
  for (sim::ObjectKind object : {sim::ObjectKind::kSponge, sim::ObjectKind::kBrick, sim::ObjectKind::kGlass,
                                 sim::ObjectKind::kInsole}) {
    const std::string name = sim::ObjectKindName(object);
    CAPTURE(name);
    const Run r = Simulate(object, sim::SequenceKind::kGrasp, 0, sim::HandKind::kThreeFinger);
    REQUIRE(r.first_contact > 0);
    CHECK(Count(r, EventKind::kContactLost) == 0);
    CHECK(Count(r, EventKind::kObjectFell) == 0);
    float lowest = 1.0f;
    for (std::size_t i = 0; i < r.ratio.size(); ++i) {
      if (r.in_hand[i]) lowest = std::min(lowest, r.ratio[i]);
    }
    MESSAGE("lowest I/O while in hand " << lowest);
    CHECK(lowest > 0.05f);
    CHECK(r.allocations == 0);
  }
  const Run slip = Simulate(sim::ObjectKind::kSponge, sim::SequenceKind::kSlip, 0, sim::HandKind::kThreeFinger);
  REQUIRE(slip.contact_end > 0);
  REQUIRE(Count(slip, EventKind::kContactLost) == 1);
  for (const GraspEvent& e : slip.events) {
    if (e.kind != EventKind::kContactLost) continue;
    CHECK(static_cast<int>(e.frame) >= slip.contact_end - 5);
    CHECK(static_cast<int>(e.frame) <= slip.contact_end + 5);
    CHECK(e.intersection_level < 0.01f);
  }
}

// A rigid can slipping out of the Allegro hand: the fingers it stopped move on as it leaves
// them (grasp/finger_stall.h), so the release is reported within 2 frames of the truth's
// (in_hand falling), while the can's hull is still inside H (I/O alone reported it 11 frames
// late on the suites' can slips).
TEST_CASE("a rigid can slipping out: contact lost within 2 frames of the release, from the fingers") {
  const Run r = Simulate(sim::ObjectKind::kCan, sim::SequenceKind::kSlip);
  const int release = ReleaseFrame(r);
  REQUIRE(release > 0);
  REQUIRE(Count(r, EventKind::kContactLost) == 1);
  CHECK(Count(r, EventKind::kDeformed) == 0);
  for (const GraspEvent& e : r.events) {
    if (e.kind != EventKind::kContactLost) continue;
    MESSAGE("contact lost at " << e.frame << ", released at " << release << ", I/O " << e.intersection_level);
    CHECK(static_cast<int>(e.frame) >= release - 2);
    CHECK(static_cast<int>(e.frame) <= release + 2);
  }
  CHECK(r.allocations == 0);
}

// One pipeline, grasp after grasp (grasp/grasp_cycle.h): a grasp ends once the hand has opened
// beyond where it first touched and is off the object for evaluation.rearm_frames frames, and
// the next grasp is supervised as if the pipeline were new — the same events, at the same
// frames, as a fresh pipeline's (every event kind fires once per grasp, so without the re-arm the
// second grasp reports nothing). An object that slips out of a closing hand does not end the
// grasp: the fingers close on air, they have not let go.
struct Sequence {
  sim::SequenceGenerator gen;
  std::vector<sim::SequenceFrame> frames;
  Sequence(sim::ObjectKind object, sim::SequenceKind kind) {
    sim::SequenceSpec spec;
    spec.object = object;
    spec.kind = kind;
    REQUIRE(gen.Init(spec).ok());
    frames.resize(static_cast<std::size_t>(gen.frames()));
    for (int i = 0; i < gen.frames(); ++i) REQUIRE(gen.Render(i, frames[static_cast<std::size_t>(i)]).ok());
  }
};

struct Pass {
  std::vector<GraspEvent> events;
  std::vector<int> ended;  // frames with grasp_ended
};

bool Feed(Pipeline& p, const sim::SequenceFrame& fr, std::uint32_t index, Pass& pass) {
  static FrameOutput out;
  REQUIRE(p.Process(FrameInput{index, fr.image.depth, fr.image.rgb, fr.joints}, out).ok());
  for (const GraspEvent& e : out.events) pass.events.push_back(e);
  if (out.grasp_ended) pass.ended.push_back(static_cast<int>(index));
  return out.grasp_ended;
}

Pass Play(Pipeline& p, const Sequence& s) {
  Pass pass;
  for (std::size_t i = 0; i < s.frames.size(); ++i) (void)Feed(p, s.frames[i], static_cast<std::uint32_t>(i), pass);
  return pass;
}

TEST_CASE("grasp after grasp: the hand opens after a slip, the grasp ends, the next is as a new pipeline's") {
  // Both sequences are rendered from the same rig (SequenceGenerator's default camera).
  const Sequence slip(sim::ObjectKind::kBrick, sim::SequenceKind::kSlip);
  const Sequence grasp(sim::ObjectKind::kSponge, sim::SequenceKind::kGrasp);
  PipelineConfig cfg;
  cfg.intrinsics = slip.gen.intrinsics();
  cfg.depth_scale = sim::SequenceSpec{}.depth_scale;
  cfg.camera_T_base = slip.gen.camera_T_base();
  const HandModel& model = slip.gen.hand().model();
  auto make = [&](std::vector<std::byte>& memory) {
    auto p = std::make_unique<Pipeline>();
    Arena sizing;
    REQUIRE(p->Init(cfg, model, sizing).ok());
    memory.resize(sizing.used() + Arena::kSlack);
    Arena arena(memory);
    REQUIRE(p->Init(cfg, model, arena).ok());
    return p;
  };
  std::vector<std::byte> m1, m2;
  auto both = make(m1);
  auto fresh = make(m2);
  const Pass first = Play(*both, slip);
  bool lost = false;
  for (const GraspEvent& e : first.events) lost |= e.kind == EventKind::kContactLost;
  REQUIRE(lost);
  CHECK(first.ended.empty());  // the brick slipped out, the fingers closed on air
  // The hand opens (the grasp sequence's first frame: the open hand before its onset) and stays
  // open: the grasp ends on the rearm_frames-th frame.
  Pass open;
  int n = 0;
  while (n < 3 * cfg.evaluation.rearm_frames && !Feed(*both, grasp.frames[0], 1000 + static_cast<std::uint32_t>(n), open)) ++n;
  CHECK(n + 1 == cfg.evaluation.rearm_frames);
  REQUIRE(open.ended.size() == 1);
  CHECK(open.events.empty());
  const Pass second = Play(*both, grasp);
  const Pass alone = Play(*fresh, grasp);
  REQUIRE(!alone.events.empty());
  REQUIRE(second.events.size() == alone.events.size());
  for (std::size_t i = 0; i < alone.events.size(); ++i) {
    CHECK(second.events[i].kind == alone.events[i].kind);
    CHECK(second.events[i].frame == alone.events[i].frame);
  }
  // A held sponge is never let go: no re-arm inside the grasp.
  CHECK(alone.ended.empty());
  CHECK(second.ended.empty());
}

}  // namespace
}  // namespace gw

namespace gw {
namespace {

// The paper's configuration (supervoxels, the tracker) on a rigid block slipping out of the hand
// (the simulator moves it 15 cm and turns it 30 deg over 25 frames, peak 9 mm per frame, then it
// rests on the table). The tracked pose's motion from the frame before the slip to each frame
// after it, against the simulator's: the filter follows the object, not the fingers it left.
TEST_CASE("the paper's tracker follows a block slipping out of the hand") {
  sim::SequenceSpec spec;
  spec.object = sim::ObjectKind::kBlock;
  spec.kind = sim::SequenceKind::kSlip;
  spec.seed = 7;
  sim::SequenceGenerator gen;
  REQUIRE(gen.Init(spec).ok());
  PipelineConfig paper;
  paper.segmenter_kind = SegmenterKind::kSupervoxel;
  paper.tracking.enabled = true;
  std::vector<std::byte> memory;
  auto pipeline = MakePipeline(gen, paper, memory);
  const Eigen::Isometry3d camera_T_world = gen.scene().camera().world_T_camera.inverse().cast<double>();
  sim::SequenceFrame fr;
  auto out = std::make_unique<FrameOutput>();
  std::vector<Eigen::Isometry3d> truth, tracked;
  std::vector<bool> on;
  std::uint64_t allocations = 0;
  for (int i = 0; i < gen.frames(); ++i) {
    REQUIRE(gen.Render(i, fr).ok());
    alloc::Scope scope;
    REQUIRE(pipeline->Process(FrameInput{static_cast<std::uint32_t>(i), fr.image.depth, fr.image.rgb, fr.joints}, *out).ok());
    allocations += scope.allocations();
    truth.push_back(camera_T_world * fr.world_T_object.cast<double>());
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = out->tracker.pose.q.normalized().toRotationMatrix();
    t.translation() = out->tracker.pose.t;
    tracked.push_back(t);
    on.push_back(out->tracker_on);
  }
  CHECK(allocations == 0);
  // The slip: the frames where the object moves.
  int start = -1, end = -1;
  for (int i = 1; i < gen.frames(); ++i) {
    const bool moved = !truth[i].isApprox(truth[i - 1], 1e-9);
    if (moved && start < 0) start = i;
    if (moved) end = i;
  }
  REQUIRE(start > 0);
  REQUIRE(end > start);
  const int from = start - 1;
  // Ten frames after the object has come to rest: the tracked motion within 15 mm of the truth at
  // the object (PCL 1.13's tracker, tutorial settings, on the same kind of sequence: 5-10 mm),
  // and the filter on throughout (not lost and restarted).
  const Eigen::Vector3d centre = tracked[static_cast<std::size_t>(from)].translation();
  double worst = 0.0;
  bool on_throughout = true;
  for (int i = from; i <= end + 10 && i < gen.frames(); ++i) {
    on_throughout = on_throughout && on[static_cast<std::size_t>(i)];
    if (i < end) continue;
    const Eigen::Isometry3d m_truth = truth[static_cast<std::size_t>(i)] * truth[static_cast<std::size_t>(from)].inverse();
    const Eigen::Isometry3d m_est = tracked[static_cast<std::size_t>(i)] * tracked[static_cast<std::size_t>(from)].inverse();
    worst = std::max(worst, (m_truth * centre - m_est * centre).norm());
  }
  const double moved = (truth[static_cast<std::size_t>(end)] * truth[static_cast<std::size_t>(from)].inverse() * centre - centre).norm();
  MESSAGE("slip frames " << start << ".." << end << ", the object moved " << moved * 1e3
                         << " mm; tracked motion off by at most " << worst * 1e3 << " mm in the 10 frames after");
  CHECK(moved > 0.1);
  CHECK(on_throughout);
  CHECK(worst < 0.015);
}

}  // namespace
}  // namespace gw
