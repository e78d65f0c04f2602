#include "app/session_score.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

// A session of n frames: truth deformed from `truth_on`, predicted from `pred_on` (-1: never),
// in hand from `hand_on` to `hand_off` (exclusive), I > 0 on [i_on, i_off).
std::vector<ScoredFrame> Session(int n, int truth_on, int pred_on, int hand_on = -1, int hand_off = -1,
                                 int i_on = -1, int i_off = -1) {
  std::vector<ScoredFrame> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    ScoredFrame& f = v[static_cast<std::size_t>(i)];
    f.has_truth = true;
    f.truth_deformed = truth_on >= 0 && i >= truth_on;
    f.predicted_deformed = pred_on >= 0 && i >= pred_on;
    f.event_deformed = pred_on >= 0 && i == pred_on;
    f.truth_in_hand = hand_on >= 0 && i >= hand_on && i < hand_off;
    f.truth_contact = truth_on >= 0 && i >= truth_on - 10;  // contact 10 frames before 3 mm
    f.intersection = (i_on >= 0 && i >= i_on && i < i_off) ? 1e-5 : 0.0;
  }
  return v;
}

TEST_CASE("Eq. 16-18 against a step: late detection gives false negatives, early false positives") {
  // 100 frames, truth from 40: detection at 50 -> TP 50, FN 10, TN 40, FP 0.
  Result<SessionScore> late = ScoreSession(Session(100, 40, 50), ScoreRule::kTruth, 30);
  REQUIRE(late.ok());
  CHECK(late->confusion.tp == 50);
  CHECK(late->confusion.fn == 10);
  CHECK(late->confusion.tn == 40);
  CHECK(late->confusion.fp == 0);
  CHECK(late->confusion.sensitivity() == doctest::Approx(50.0 / 60.0));
  CHECK(late->confusion.specificity() == doctest::Approx(1.0));
  CHECK(late->confusion.accuracy() == doctest::Approx(0.9));
  CHECK(late->onset_latency_frames == 10);
  CHECK(late->false_deformation_events == 0);
  // Detection at 25: FP 15, one false deformation event, latency -15.
  Result<SessionScore> early = ScoreSession(Session(100, 40, 25), ScoreRule::kTruth, 30);
  REQUIRE(early.ok());
  CHECK(early->confusion.fp == 15);
  CHECK(early->confusion.tn == 25);
  CHECK(early->confusion.specificity() == doctest::Approx(25.0 / 40.0));
  CHECK(early->onset_latency_frames == -15);
  // Contact from 30: the event at 25 came before any contact — a false alarm.
  CHECK(early->first_contact_frame == 30);
  CHECK(early->false_deformation_events == 1);
  CHECK(early->early_deformation_events == 0);
  // Detection at 35: in contact, 5 frames before the truth — early, not false.
  Result<SessionScore> pressed = ScoreSession(Session(100, 40, 35), ScoreRule::kTruth, 30);
  REQUIRE(pressed.ok());
  CHECK(pressed->confusion.fp == 5);
  CHECK(pressed->false_deformation_events == 0);
  CHECK(pressed->early_deformation_events == 1);
}

TEST_CASE("rule 'paper' steps at the onset of hand motion") {
  // Truth from 40, motion from 30, detection at 50: positives are frames 30..99 (70), TP 50.
  Result<SessionScore> s = ScoreSession(Session(100, 40, 50), ScoreRule::kPaper, 30);
  REQUIRE(s.ok());
  CHECK(s->reference_onset == 30);
  CHECK(s->confusion.tp == 50);
  CHECK(s->confusion.fn == 20);
  CHECK(s->confusion.tn == 30);
  CHECK(s->onset_latency_frames == 20);
  // A session never deformed has no positives under either rule: sensitivity undefined.
  Result<SessionScore> none = ScoreSession(Session(100, -1, -1), ScoreRule::kPaper, 30);
  REQUIRE(none.ok());
  CHECK(none->confusion.tn == 100);
  CHECK(std::isnan(none->confusion.sensitivity()));
  CHECK(none->confusion.specificity() == doctest::Approx(1.0));
  CHECK_FALSE(none->has_onset_latency);
  CHECK(ScoreSession(Session(10, -1, -1), ScoreRule::kPaper, kNoFrame).status().code() ==
        StatusCode::kInvalidArgument);
}

TEST_CASE("contact loss: latency from the release and from I -> 0; false alarms without a release") {
  std::vector<ScoredFrame> v = Session(100, -1, -1, /*hand*/ 30, 70, /*I*/ 28, 68);
  v[71].event_contact_lost = true;
  Result<SessionScore> s = ScoreSession(v, ScoreRule::kTruth, 10);
  REQUIRE(s.ok());
  CHECK(s->release_frame == 70);
  CHECK(s->i_zero_frame == 68);
  CHECK(s->contact_lost_frame == 71);
  CHECK(s->contact_loss_latency_frames == 1);
  CHECK(s->contact_loss_after_i_zero_frames == 3);
  CHECK(s->false_contact_loss_events == 0);
  CHECK_FALSE(s->missed_contact_loss);
  // No event at all: missed.
  Result<SessionScore> missed = ScoreSession(Session(100, -1, -1, 30, 70, 28, 68), ScoreRule::kTruth, 10);
  REQUIRE(missed.ok());
  CHECK(missed->missed_contact_loss);
  // The object stays in hand to the end: any contact-lost event is false.
  std::vector<ScoredFrame> held = Session(100, -1, -1, 30, 1000, 28, 1000);
  held[80].event_contact_lost = true;
  Result<SessionScore> h = ScoreSession(held, ScoreRule::kTruth, 10);
  REQUIRE(h.ok());
  CHECK(h->release_frame == kNoFrame);
  CHECK(h->false_contact_loss_events == 1);
  // With a release at 70: an event 2 frames before it is the release's, 3 frames before it the
  // object was still held.
  for (int at : {68, 67}) {
    std::vector<ScoredFrame> early = Session(100, -1, -1, 30, 70, 28, 68);
    early[static_cast<std::size_t>(at)].event_contact_lost = true;
    Result<SessionScore> e = ScoreSession(early, ScoreRule::kTruth, 10);
    REQUIRE(e.ok());
    CHECK(e->contact_loss_latency_frames == at - 70);
    CHECK(e->false_contact_loss_events == (at == 67 ? 1 : 0));
    CHECK_FALSE(e->missed_contact_loss);
  }
}

TEST_CASE("frames without truth are not scored; empty sessions are an error") {
  std::vector<ScoredFrame> v = Session(10, 5, 5);
  v[0].has_truth = false;
  v[9].has_truth = false;
  Result<SessionScore> s = ScoreSession(v, ScoreRule::kTruth, 1);
  REQUIRE(s.ok());
  CHECK(s->scored == 8);
  CHECK(s->confusion.tp + s->confusion.tn + s->confusion.fp + s->confusion.fn == 8);
  CHECK(ScoreSession({}, ScoreRule::kTruth, 0).status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("pooled confusion and motion onset") {
  Confusion a{10, 20, 0, 5}, b{5, 0, 5, 0};
  a.Add(b);
  CHECK(a.tp == 15);
  CHECK(a.accuracy() == doctest::Approx(35.0 / 45.0));
  std::vector<float> q(5 * 3, 0.25f);
  CHECK(*MotionOnset(q, 3) == kNoFrame);
  q[3 * 3 + 2] = 0.26f;  // row 3 moves by 0.01 rad
  CHECK(*MotionOnset(q, 3) == 3);
  CHECK(MotionOnset(std::span<const float>(q.data(), 7), 3).status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("scoring allocates nothing") {
  std::vector<ScoredFrame> v = Session(200, 40, 50, 30, 120, 28, 118);
  alloc::Scope scope;
  Result<SessionScore> s = ScoreSession(v, ScoreRule::kPaper, 30);
  CHECK(scope.allocations() == 0);
  CHECK(s.ok());
}

}  // namespace
TEST_CASE("first deformed event against the truth's first deformed frame, under both rules") {
  // Truth from 40, event at 47: +7 whatever the reference step is.
  for (ScoreRule rule : {ScoreRule::kTruth, ScoreRule::kPaper}) {
    Result<SessionScore> s = ScoreSession(Session(100, 40, 47), rule, 30);
    REQUIRE(s.ok());
    CHECK(s->truth_deformed_frame == 40);
    CHECK(s->first_deformation_event_frame == 47);
    REQUIRE(s->has_deformation_event_latency);
    CHECK(s->deformation_event_latency_frames == 7);
  }
  Result<SessionScore> early = ScoreSession(Session(100, 40, 35), ScoreRule::kTruth, 30);
  REQUIRE(early.ok());
  CHECK(early->deformation_event_latency_frames == -5);
  // Never deformed (a rigid object): no latency even with an event.
  Result<SessionScore> rigid = ScoreSession(Session(100, -1, 60), ScoreRule::kTruth, 30);
  REQUIRE(rigid.ok());
  CHECK(rigid->truth_deformed_frame == kNoFrame);
  CHECK(rigid->first_deformation_event_frame == 60);
  CHECK_FALSE(rigid->has_deformation_event_latency);
  // No event: no latency.
  Result<SessionScore> missed = ScoreSession(Session(100, 40, -1), ScoreRule::kTruth, 30);
  REQUIRE(missed.ok());
  CHECK_FALSE(missed->has_deformation_event_latency);
}

}  // namespace gw
