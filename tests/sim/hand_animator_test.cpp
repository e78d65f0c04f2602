#include "sim/hand_animator.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace gw::sim {

TEST_CASE("closure profile: 0 before onset, smooth start, constant speed, 1 at the end") {
  ClosingProfile p;
  p.onset_frame = 30;
  p.closing_frames = 100;
  p.ease_fraction = 0.2f;
  CHECK(ClosureAt(p, 0) == 0.0f);
  CHECK(ClosureAt(p, 30) == 0.0f);
  CHECK(ClosureAt(p, 130) == 1.0f);
  CHECK(ClosureAt(p, 500) == 1.0f);
  float prev = 0.0f, prev_speed = 0.0f;
  for (int f = 31; f <= 130; ++f) {
    const float s = ClosureAt(p, static_cast<float>(f));
    const float speed = s - prev;
    CHECK(speed > 0.0f);
    if (f <= 50) CHECK(speed >= prev_speed - 1e-6f);  // accelerating
    if (f > 51) CHECK(speed == doctest::Approx(1.0f / (100.0f * 0.9f)).epsilon(1e-3));
    prev = s;
    prev_speed = speed;
  }
  // Smooth start: the first frame moves far less than the cruise speed.
  CHECK(ClosureAt(p, 31) < 0.1f / 90.0f);
}

TEST_CASE("Allegro animator: joints from the open to the closed pose, fingers own their joints") {
  HandAnimator a;
  REQUIRE(a.Init(DefaultHandSetup(HandKind::kAllegro)).ok());
  REQUIRE(a.num_joints() == 16);
  REQUIRE(a.num_tips() == 4);
  CHECK(a.thumb() == 0);
  // Tip order thumb, index, middle, ring; joint_i.0 = actuated index i.
  for (std::size_t i = 0; i < 16; ++i) {
    const int want = i < 4 ? 1 : i < 8 ? 2 : i < 12 ? 3 : 0;
    CHECK(a.tip_of_joint(i) == want);
  }
  std::vector<float> q(16);
  REQUIRE(a.Joints(0.0f, q).ok());
  for (std::size_t i = 0; i < 16; ++i) CHECK(q[i] == a.q_open()[i]);
  REQUIRE(a.Joints(1.0f, q).ok());
  for (std::size_t i = 0; i < 16; ++i) CHECK(q[i] == a.q_closed()[i]);
  CHECK(a.q_closed()[a.model().FindActuated("joint_2.0")] == doctest::Approx(1.2f));
  // Per-finger closure: only the index moves.
  const std::vector<float> s_tip = {0.0f, 0.5f, 0.0f, 0.0f};
  REQUIRE(a.Joints(s_tip, 0.0f, q).ok());
  for (std::size_t i = 0; i < 16; ++i) {
    const float want = i < 4 ? 0.5f * (a.q_open()[i] + a.q_closed()[i]) : a.q_open()[i];
    CHECK(q[i] == doctest::Approx(want));
  }
  CHECK(a.Joints(s_tip, 0.0f, std::span<float>(q.data(), 15)).code() == StatusCode::kInvalidArgument);
  // Closing brings the thumb and the finger pads together.
  HandPose open, closed;
  REQUIRE(a.Joints(0.0f, q).ok());
  REQUIRE(a.Pose(q, Eigen::Isometry3f::Identity(), open).ok());
  REQUIRE(a.Joints(0.8f, q).ok());
  REQUIRE(a.Pose(q, Eigen::Isometry3f::Identity(), closed).ok());
  CHECK((closed.fingertips[0] - closed.fingertips[2]).norm() <
        0.5f * (open.fingertips[0] - open.fingertips[2]).norm());
}

TEST_CASE("render capsules follow the FK segments, tips and palm") {
  HandAnimator a;
  REQUIRE(a.Init(DefaultHandSetup(HandKind::kAllegro)).ok());
  std::vector<float> q;
  HandPose pose;
  std::vector<Capsule> caps;
  ClosingProfile p;
  const Eigen::Isometry3f t(Eigen::Translation3f(0.1f, 0.2f, 0.7f));
  REQUIRE(a.Frame(p, 100.0f, t, q, pose, caps).ok());
  REQUIRE(q.size() == 16);
  REQUIRE(caps.size() == pose.segments.size() + pose.fingertips.size() + a.setup().palm_capsules.size());
  for (std::size_t i = 0; i < pose.segments.size(); ++i) {
    CHECK((caps[i].a - pose.segments[i].a).norm() < 1e-6f);
    CHECK((caps[i].b - pose.segments[i].b).norm() < 1e-6f);
    CHECK(caps[i].r == doctest::Approx(0.0095f));
  }
  const std::size_t k = pose.segments.size();
  for (std::size_t i = 0; i < pose.fingertips.size(); ++i) {
    CHECK((caps[k + i].a - pose.fingertips[i]).norm() < 1e-6f);
    CHECK(caps[k + i].r == doctest::Approx(0.012f));
  }
  // Palm capsules are placed with the palm link (the Allegro root): offset by t.
  const Capsule& palm0 = caps[k + pose.fingertips.size()];
  CHECK((palm0.a - t * a.setup().palm_capsules[0].a).norm() < 1e-6f);
}

TEST_CASE("Shadow hand setup loads; bad setups are errors") {
  HandAnimator s;
  REQUIRE(s.Init(DefaultHandSetup(HandKind::kShadow)).ok());
  CHECK(s.num_joints() == 24);
  CHECK(s.num_tips() == 5);
  CHECK(s.tip_of_joint(static_cast<std::size_t>(s.model().FindActuated("rh_WRJ1"))) == -1);  // moves all tips
  CHECK(s.tip_of_joint(static_cast<std::size_t>(s.model().FindActuated("rh_FFJ2"))) == 1);
  HandSetup bad = DefaultHandSetup(HandKind::kAllegro);
  bad.closed.push_back({"joint_99.0", 1.0f});
  HandAnimator a;
  CHECK(a.Init(bad).code() == StatusCode::kInvalidArgument);
  bad = DefaultHandSetup(HandKind::kAllegro);
  bad.urdf_path += ".missing";
  CHECK(a.Init(bad).code() == StatusCode::kUnavailable);
  bad = DefaultHandSetup(HandKind::kAllegro);
  bad.thumb = 9;
  CHECK(a.Init(bad).code() == StatusCode::kInvalidArgument);
  CHECK(ParseHandKind("shadow").value() == HandKind::kShadow);
  CHECK(ParseHandKind("barrett").status().code() == StatusCode::kInvalidArgument);
}

}  // namespace gw::sim
