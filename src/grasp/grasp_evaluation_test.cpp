#include "grasp/grasp_evaluation.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

struct Fired {
  EventKind kind;
  std::uint32_t frame;
  float deformation_level;
  float intersection_level;
};

// A measured frame with I/O = ratio, object at `dist` m from the hand (along x).
FrameMeasurements Frame(std::uint32_t t, double ratio, float dist = 0.0f,
                        FsmState fsm = FsmState::kUndeformed, float level = 0.0f) {
  FrameMeasurements m;
  m.frame = t;
  m.object_found = true;
  m.object_volume = 2e-4;
  m.intersection_volume = ratio * 2e-4;
  m.hand_volume = 5e-4;
  m.hand_centroid = Eigen::Vector3f(0.1f, 0.0f, 0.6f);
  m.object_centroid = m.hand_centroid + Eigen::Vector3f(dist, 0.0f, 0.0f);
  m.fsm = fsm;
  m.deformation_level = level;
  return m;
}

FrameMeasurements Missing(std::uint32_t t) {
  FrameMeasurements m;
  m.frame = t;
  m.object_found = false;
  return m;
}

std::vector<Fired> Run(GraspEvaluation& g, const std::vector<FrameMeasurements>& frames) {
  std::vector<Fired> all;
  FixedVector<GraspEvent, 4> ev;
  for (const FrameMeasurements& m : frames) {
    g.Update(m, ev);
    for (const GraspEvent& e : ev) {
      all.push_back({e.kind, e.frame, e.deformation_level, e.intersection_level});
    }
  }
  return all;
}

GraspEvaluation Make(const GraspEvaluationConfig& c = {}) {
  GraspEvaluation g;
  REQUIRE(g.Configure(c).ok());
  return g;
}

// I/O rises from 0 to 0.3 over frames 0..19, holds, and drops to 0 at frame `drop`.
std::vector<FrameMeasurements> GraspProfile(int drop, int n = 60) {
  std::vector<FrameMeasurements> f;
  for (int t = 0; t < n; ++t) {
    const double r = t >= drop ? 0.0 : std::min(0.3, 0.015 * t);
    f.push_back(Frame(static_cast<std::uint32_t>(t), r));
  }
  return f;
}

TEST_CASE("contact lost on the 2nd frame of I = 0 (default lost_frames), on the 1st with lost_frames = 1, once") {
  GraspEvaluationConfig one;
  one.lost_frames = 1;
  GraspEvaluation first = Make(one);
  const auto at_once = Run(first, GraspProfile(40));
  REQUIRE(at_once.size() == 1);
  CHECK(at_once[0].frame == 40);
  GraspEvaluation g = Make();
  CHECK(g.config().lost_frames == 2);
  const auto ev = Run(g, GraspProfile(40));
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == EventKind::kContactLost);
  CHECK(ev[0].frame == 41);
  CHECK(ev[0].intersection_level == 0.0f);
  CHECK_FALSE(g.in_contact());
  CHECK(g.contact_lost());
  CHECK(g.fired(EventKind::kContactLost));
  CHECK(std::string(EventKindName(EventKind::kContactLost)) == "contact-lost");
}

TEST_CASE("contact starts after 3 frames above contact_on; hysteresis ignores dips above contact_off") {
  GraspEvaluation g = Make();
  FixedVector<GraspEvent, 4> ev;
  g.Update(Frame(0, 0.02), ev);  // not above 0.02
  CHECK_FALSE(g.in_contact());
  g.Update(Frame(1, 0.021), ev);
  g.Update(Frame(2, 0.021), ev);
  CHECK_FALSE(g.in_contact());  // two frames are no grasp yet
  g.Update(Frame(3, 0.021), ev);
  CHECK(g.in_contact());
  g.Update(Frame(4, 0.006), ev);  // below contact_on, above contact_off: still in contact
  CHECK(g.in_contact());
  CHECK(ev.empty());
  g.Update(Frame(5, 0.004), ev);
  CHECK(g.in_contact());  // one frame below contact_off
  CHECK(ev.empty());
  g.Update(Frame(6, 0.004), ev);
  CHECK_FALSE(g.in_contact());
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].frame == 6);
}

TEST_CASE("a one- or two-frame glitch of I before any grasp arms no contact loss") {
  // As in a simulated can grasp (Allegro, dev2 seed 3025): 38 mm before the fingers reach
  // the can, one frame's P^O took in part of the hand (O x1.9, I/O 0.08), the next was back
  // to I = 0: with contact entered on one frame, contact-lost and object-fell fired.
  for (int glitch : {1, 2}) {
    CAPTURE(glitch);
    GraspEvaluation g = Make();
    std::vector<FrameMeasurements> f;
    for (int t = 0; t < 40; ++t) f.push_back(Frame(t, 0.0, 0.06f));
    for (int t = 20; t < 20 + glitch; ++t) f[t] = Frame(t, 0.08, 0.06f);
    CHECK(Run(g, f).empty());
    CHECK_FALSE(g.contact_lost());
    // A missing object in between restarts the count as well.
    GraspEvaluation h = Make();
    std::vector<FrameMeasurements> k = {Frame(0, 0.1), Frame(1, 0.1), Missing(2), Frame(3, 0.1),
                                        Frame(4, 0.0, 0.06f)};
    CHECK(Run(h, k).empty());
  }
}

TEST_CASE("lost_frames = 2 fires on the second frame below, a recovery resets the run") {
  GraspEvaluationConfig c;
  c.lost_frames = 2;
  GraspEvaluation g = Make(c);
  auto f = GraspProfile(40);
  f[30] = Frame(30, 0.0);  // one isolated dropout: no event
  const auto ev = Run(g, f);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == EventKind::kContactLost);
  CHECK(ev[0].frame == 41);
}

TEST_CASE("no contact ever -> no events") {
  GraspEvaluation g = Make();
  std::vector<FrameMeasurements> f;
  for (int t = 0; t < 50; ++t) f.push_back(Frame(t, 0.01 * (t % 2), 0.2f));
  for (int t = 50; t < 60; ++t) f.push_back(Missing(t));
  CHECK(Run(g, f).empty());
  CHECK_FALSE(g.contact_lost());
}

TEST_CASE("deformation -> exactly one kDeformed event at the FSM's transition frame") {
  GraspEvaluation g = Make();
  std::vector<FrameMeasurements> f;
  for (int t = 0; t < 50; ++t) {
    const FsmState s = t < 25 ? FsmState::kUndeformed
                       : t < 27 ? FsmState::kOnHold
                                : FsmState::kDeformed;
    f.push_back(Frame(t, 0.2, 0.0f, s, t >= 25 ? 0.4f : 0.01f));
  }
  const auto ev = Run(g, f);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == EventKind::kDeformed);
  CHECK(ev[0].frame == 27);
  CHECK(ev[0].deformation_level == 0.4f);
  CHECK(ev[0].intersection_level == doctest::Approx(0.2));
  // A released and re-entered FSM does not fire a second time within the grasp.
  FixedVector<GraspEvent, 4> e2;
  g.Update(Frame(50, 0.2, 0.0f, FsmState::kUndeformed), e2);
  g.Update(Frame(51, 0.2, 0.0f, FsmState::kDeformed), e2);
  CHECK(e2.empty());
  REQUIRE(g.Reset().ok());
  g.Update(Frame(52, 0.2, 0.0f, FsmState::kDeformed), e2);
  REQUIRE(e2.size() == 1);
  CHECK(e2[0].frame == 52);
}

TEST_CASE("object fell: far from the hand after contact loss, or disappears") {
  {  // drops at 40 (lost at 41), moves away 2 cm per frame: 5.9 cm (> 5 cm) at frame 42
    GraspEvaluation g = Make();
    auto f = GraspProfile(40);
    for (int t = 40; t < 60; ++t) f[t] = Frame(t, 0.0, 0.02f * (t - 39) - 0.001f);
    const auto ev = Run(g, f);
    REQUIRE(ev.size() == 2);
    CHECK(ev[0].kind == EventKind::kContactLost);
    CHECK(ev[0].frame == 41);
    CHECK(ev[1].kind == EventKind::kObjectFell);
    CHECK(ev[1].frame == 42);  // 0.059 m > 0.05
  }
  {  // drops at 40, gone from 44 on
    GraspEvaluation g = Make();
    auto f = GraspProfile(40);
    for (int t = 44; t < 60; ++t) f[t] = Missing(t);
    const auto ev = Run(g, f);
    REQUIRE(ev.size() == 2);
    CHECK(ev[1].kind == EventKind::kObjectFell);
    CHECK(ev[1].frame == 44);
  }
  {  // contact lost but the object stays near the hand (released on the table): no fall
    GraspEvaluation g = Make();
    const auto ev = Run(g, GraspProfile(40));
    CHECK(ev.size() == 1);
    CHECK_FALSE(g.fired(EventKind::kObjectFell));
  }
  {  // far away but never in contact: no fall
    GraspEvaluation g = Make();
    std::vector<FrameMeasurements> f;
    for (int t = 0; t < 10; ++t) f.push_back(Frame(t, 0.0, 0.3f));
    CHECK(Run(g, f).empty());
  }
}

TEST_CASE("tracking lost after tracking_lost_frames missing frames in contact, once") {
  GraspEvaluation g = Make();
  auto f = GraspProfile(100, 40);  // in contact from frame 4 (above contact_on from 2)
  for (int t = 30; t < 40; ++t) f[t] = Missing(t);
  f[20] = Missing(20);  // short gaps do not count
  f[21] = Missing(21);
  const auto ev = Run(g, f);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == EventKind::kTrackingLost);
  CHECK(ev[0].frame == 32);
  CHECK(ev[0].intersection_level == doctest::Approx(0.3));  // last measured
  CHECK(g.in_contact());
}

TEST_CASE("unmeasured frames (degenerate hull) neither count nor reset the loss run") {
  GraspEvaluationConfig c;
  c.lost_frames = 2;
  GraspEvaluation g = Make(c);
  auto f = GraspProfile(40, 45);
  f[41].object_volume = 0.0;  // 40: below, 41: unmeasured, 42: below -> event at 42
  const auto ev = Run(g, f);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].frame == 42);
}

TEST_CASE("config validation") {
  GraspEvaluation g;
  GraspEvaluationConfig c;
  CHECK(ValidateGraspEvaluationConfig(c).ok());
  c.contact_off = 0.03f;  // >= contact_on
  CHECK(g.Configure(c).code() == StatusCode::kInvalidArgument);
  c = {};
  c.lost_frames = 0;
  CHECK(g.Configure(c).code() == StatusCode::kInvalidArgument);
  c = {};
  c.fall_distance = 0.0f;
  CHECK(g.Configure(c).code() == StatusCode::kInvalidArgument);
  c = {};
  c.tracking_lost_frames = 0;
  CHECK(g.Configure(c).code() == StatusCode::kInvalidArgument);
  c = {};
  c.fall_missing_frames = 0;
  CHECK(g.Configure(c).code() == StatusCode::kInvalidArgument);
  c = {};
  c.contact_on = 1.5f;
  CHECK(g.Configure(c).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("Update allocates nothing") {
  GraspEvaluation g = Make();
  auto f = GraspProfile(40);
  f[20].fsm = FsmState::kDeformed;
  for (int t = 21; t < 60; ++t) f[t].fsm = FsmState::kDeformed;
  for (int t = 50; t < 60; ++t) f[t] = Missing(t);
  FixedVector<GraspEvent, 4> ev;
  int events = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  for (const FrameMeasurements& m : f) {
    g.Update(m, ev);
    events += static_cast<int>(ev.size());
  }
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(events == 3);  // deformed, contact lost, fell
  CHECK(allocations == 0);
}

}  // namespace
}  // namespace gw

namespace gw {
namespace {

TEST_CASE("contact loss needs the object seen: fingers covering it are no evidence it left") {
  GraspEvaluation g;
  REQUIRE(g.Configure(GraspEvaluationConfig{}).ok());
  std::vector<FrameMeasurements> frames;
  for (std::uint32_t t = 0; t < 5; ++t) frames.push_back(Frame(t, 0.5));  // held, O = 2e-4 m³
  // The fingers close over it: 10 %, then 25 % of the object seen, its I collapsing with it.
  for (std::uint32_t t = 5; t < 10; ++t) {
    FrameMeasurements m = Frame(t, 0.0);
    m.object_volume = (t < 8 ? 0.10 : 0.25) * 2e-4;
    m.intersection_volume = 0.0;
    frames.push_back(m);
  }
  CHECK(Run(g, frames).empty());
  CHECK(g.in_contact());
  // Seen again (35 %: at least kMinSeenFraction of the largest O since contact) and outside H: it
  // left the hand (lost on the second such frame, lost_frames 2).
  FrameMeasurements out = Frame(10, 0.0);
  out.object_volume = 0.35 * 2e-4;
  out.intersection_volume = 0.0;
  FrameMeasurements out2 = out;
  out2.frame = 11;
  const std::vector<Fired> fired = Run(g, {out, out2});
  REQUIRE(fired.size() == 1);
  CHECK(fired[0].kind == EventKind::kContactLost);
  CHECK(fired[0].frame == 11);
}

// A tall object in a hand of few fingers: H can miss its visible part (I = 0) while the tips
// press it. Two tips on the object hold it; one does not (a single contact is no grip).
TEST_CASE("contact loss needs the tips off the object: two tips on it hold it whatever I says") {
  GraspEvaluation g = Make();
  std::vector<FrameMeasurements> frames;
  for (std::uint32_t t = 0; t < 5; ++t) {
    frames.push_back(Frame(t, 0.4));
    frames.back().tips_on_object = 3;
  }
  for (std::uint32_t t = 5; t < 85; ++t) {  // 80 frames of I = 0, held by two or three tips
    frames.push_back(Frame(t, 0.0));
    frames.back().tips_on_object = t % 2 == 0 ? 2 : 3;
  }
  CHECK(Run(g, frames).empty());
  CHECK(g.in_contact());
  // Released: one tip still brushes it (I = 0), then none: lost on the second frame (lost_frames
  // 2; the brushing tip counted), then it falls.
  FrameMeasurements rel = Frame(85, 0.0);
  rel.tips_on_object = 1;
  FrameMeasurements fell = Frame(87, 0.0, 0.08f);
  const std::vector<Fired> fired = Run(g, {rel, Frame(86, 0.0), fell});
  REQUIRE(fired.size() == 2);
  CHECK(fired[0].kind == EventKind::kContactLost);
  CHECK(fired[0].frame == 86);
  CHECK(fired[1].kind == EventKind::kObjectFell);
  CHECK(fired[1].frame == 87);
  // The tips count only in contact: I/O alone still enters it, and two tips without I do not.
  GraspEvaluation h = Make();
  std::vector<FrameMeasurements> touch_only;
  for (std::uint32_t t = 0; t < 10; ++t) {
    touch_only.push_back(Frame(t, 0.0));
    touch_only.back().tips_on_object = 2;
  }
  CHECK(Run(h, touch_only).empty());
  CHECK_FALSE(h.in_contact());
}

}  // namespace
}  // namespace gw
