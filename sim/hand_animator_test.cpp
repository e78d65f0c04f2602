#include "sim/hand_animator.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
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

// The body the simulator drew before it was read from the URDFs (hard-coded here as the
// reference): a capsule of link_r per FK segment, a sphere of tip_r per fingertip and fixed
// palm capsules (palm link frame).
struct OldBody {
  float link_r, tip_r;
  std::vector<Capsule> palm;
};

OldBody OldAllegroBody() {
  OldBody b{0.0095f, 0.012f, {}};
  for (float y : {-0.04f, 0.0f, 0.04f}) {
    b.palm.push_back({Eigen::Vector3f(-0.012f, y, -0.085f), Eigen::Vector3f(-0.012f, y, -0.008f), 0.017f, {}});
  }
  b.palm.push_back({Eigen::Vector3f(-0.012f, 0, -0.1f), Eigen::Vector3f(-0.012f, 0, -0.17f), 0.028f, {}});
  return b;
}

OldBody OldShadowBody() {
  OldBody b{0.009f, 0.01f, {}};
  for (float x : {-0.024f, 0.0f, 0.024f}) {
    b.palm.push_back({Eigen::Vector3f(x, 0, 0.015f), Eigen::Vector3f(x, 0, 0.085f), 0.015f, {}});
  }
  b.palm.push_back({Eigen::Vector3f(0, 0, -0.03f), Eigen::Vector3f(0, 0, -0.2f), 0.035f, {}});
  return b;
}

// Every new capsule matches exactly one old one (same radius, same axis in either direction)
// and vice versa.
void CheckSameBody(const std::vector<Capsule>& got, const std::vector<Capsule>& want) {
  REQUIRE(got.size() == want.size());
  std::vector<bool> used(want.size(), false);
  for (const Capsule& g : got) {
    bool found = false;
    for (std::size_t i = 0; i < want.size() && !found; ++i) {
      const Capsule& w = want[i];
      const bool same_axis = ((g.a - w.a).norm() < 1e-5f && (g.b - w.b).norm() < 1e-5f) ||
                             ((g.a - w.b).norm() < 1e-5f && (g.b - w.a).norm() < 1e-5f);
      if (!used[i] && same_axis && std::fabs(g.r - w.r) < 1e-7f) used[i] = found = true;
    }
    CHECK_MESSAGE(found, "unexpected capsule (", g.a.transpose(), ") - (", g.b.transpose(), ") r ", g.r);
  }
}

TEST_CASE("render capsules are the model's posed shapes: the body drawn before, now from the URDF") {
  for (HandKind kind : {HandKind::kAllegro, HandKind::kShadow}) {
    HandAnimator a;
    REQUIRE(a.Init(DefaultHandSetup(kind)).ok());
    const OldBody old = kind == HandKind::kAllegro ? OldAllegroBody() : OldShadowBody();
    CHECK(a.tip_radius() == doctest::Approx(old.tip_r));
    std::vector<float> q;
    HandPose pose;
    std::vector<Capsule> caps;
    ClosingProfile p;
    Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
    t.linear() = Eigen::AngleAxisf(0.8f, Eigen::Vector3f(0.2f, 1.0f, -0.4f).normalized()).toRotationMatrix();
    t.translation() = Eigen::Vector3f(0.1f, 0.2f, 0.7f);
    for (float frame : {0.0f, 100.0f, 250.0f}) {
      REQUIRE(a.Frame(p, frame, t, q, pose, caps).ok());
      REQUIRE(q.size() == a.num_joints());
      // One capsule per posed shape, in order, with its radius and colour.
      REQUIRE(caps.size() == pose.shapes.size());
      for (std::size_t i = 0; i < caps.size(); ++i) {
        CHECK((caps[i].a - pose.shapes[i].a).norm() == 0.0f);
        CHECK((caps[i].b - pose.shapes[i].b).norm() == 0.0f);
        CHECK(caps[i].r == pose.shapes[i].radius);
        CHECK(caps[i].colour.r == a.setup().colour.r);
      }
      std::vector<Capsule> want;
      for (const LinkSegment& s : pose.segments) want.push_back({s.a, s.b, old.link_r, {}});
      for (const Eigen::Vector3f& tip : pose.fingertips) want.push_back({tip, tip, old.tip_r, {}});
      const Eigen::Isometry3f& palm = pose.link_poses[static_cast<std::size_t>(a.model().palm_link())];
      for (const Capsule& c : old.palm) want.push_back({palm * c.a, palm * c.b, c.r, {}});
      CheckSameBody(caps, want);
    }
  }
}

TEST_CASE("the hand's body must be drawable: no boxes, a sphere on every tip") {
  const HandSetup setup = DefaultHandSetup(HandKind::kAllegro);
  Result<std::string> xml = ReadTextFile(setup.urdf_path);
  REQUIRE(xml.ok());
  const std::string sphere = "<geometry><sphere radius=\"0.012\"/></geometry>";
  const std::size_t at = xml->find(sphere);
  REQUIRE(at != std::string::npos);
  HandAnimator a;
  REQUIRE(a.Init(setup, *xml).ok());
  std::string boxed = *xml;
  boxed.replace(at, sphere.size(), "<geometry><box size=\"0.01 0.01 0.01\"/></geometry>");
  Status s = a.Init(setup, boxed);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK_MESSAGE(std::string(s.message()).find("box") != std::string::npos, s.message());
  std::string moved = *xml;  // the sphere off the tip origin
  moved.replace(at, sphere.size(), "<origin xyz=\"0 0 0.01\"/>" + sphere);
  s = a.Init(setup, moved);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK_MESSAGE(std::string(s.message()).find("sphere at its origin") != std::string::npos, s.message());
}

TEST_CASE("three-finger gripper: two fingers against a thumb, each finger owns its joints") {
  HandAnimator a;
  REQUIRE(a.Init(DefaultHandSetup(HandKind::kThreeFinger)).ok());
  REQUIRE(a.num_joints() == 11);
  REQUIRE(a.num_tips() == 3);
  CHECK(a.thumb() == 0);
  CHECK(a.tip_radius() == doctest::Approx(0.012f));
  // Actuated order: palm_finger_1_joint, finger_1_joint_1..3, palm_finger_2_joint,
  // finger_2_joint_1..3, finger_middle_joint_1..3; tips thumb (finger_middle), finger_1, finger_2.
  for (std::size_t i = 0; i < 11; ++i) {
    const int want = i < 4 ? 1 : i < 8 ? 2 : 0;
    CHECK(a.tip_of_joint(i) == want);
  }
  const HandModel& m = a.model();
  CHECK(a.q_open()[m.FindActuated("finger_1_joint_1")] == doctest::Approx(0.2f));
  CHECK(a.q_closed()[m.FindActuated("finger_middle_joint_1")] == doctest::Approx(0.9f));
  CHECK(a.q_closed()[m.FindActuated("palm_finger_2_joint")] == doctest::Approx(0.14f));

  // Geometry against the URDF's numbers (its comment): finger_middle's knuckle at x = 0.02225,
  // joint_1 0.02225 further out and 0.0215138 up, then 0.05715 + 0.0381 straight at 35 deg - q
  // from the palm axis and 0.030 bent a further 25 deg inwards.
  std::vector<float> q(11);
  HandPose pose;
  auto tip_x = [](float q1) {
    const float deg = 3.14159265f / 180.0f, phi = 35.0f * deg - q1;
    return 0.0222504f + 0.02225f + (0.05715f + 0.0381f) * std::sin(phi) + 0.030f * std::sin(phi - 25.0f * deg);
  };
  auto tip_z = [](float q1) {
    const float deg = 3.14159265f / 180.0f, phi = 35.0f * deg - q1;
    return 0.06111875f + 0.0215138f + (0.05715f + 0.0381f) * std::cos(phi) + 0.030f * std::cos(phi - 25.0f * deg);
  };
  for (float s : {0.0f, 0.5f, 1.0f}) {
    REQUIRE(a.Joints(s, q).ok());
    REQUIRE(a.Pose(q, Eigen::Isometry3f::Identity(), pose).ok());
    const float q1 = 0.2f + s * 0.7f;
    CHECK(pose.fingertips[0].x() == doctest::Approx(tip_x(q1)).epsilon(1e-4));
    CHECK(pose.fingertips[0].y() == doctest::Approx(0.0f));
    CHECK(pose.fingertips[0].z() == doctest::Approx(tip_z(q1)).epsilon(1e-4));
    // finger_1 / finger_2: mirror images about the palm's x = 0 and y = 0 planes.
    CHECK(pose.fingertips[1].y() == doctest::Approx(-pose.fingertips[2].y()));
    CHECK(pose.fingertips[1].x() == doctest::Approx(pose.fingertips[2].x()));
    CHECK(pose.fingertips[1].y() > 0.0f);
  }
  CHECK(pose.palm.z() == doctest::Approx(0.092075f));
  // Open: fingertips ~16 cm apart; closed: the thumb's tip meets the two fingers' midpoint.
  auto aperture = [&](float s) {
    REQUIRE(a.Joints(s, q).ok());
    REQUIRE(a.Pose(q, Eigen::Isometry3f::Identity(), pose).ok());
    return (pose.fingertips[0] - 0.5f * (pose.fingertips[1] + pose.fingertips[2])).norm();
  };
  CHECK(aperture(0.0f) > 0.15f);
  CHECK(aperture(0.0f) < 0.17f);
  CHECK(aperture(1.0f) < 0.01f);
  float prev = aperture(0.0f);
  for (int i = 1; i <= 20; ++i) {
    const float ap = aperture(static_cast<float>(i) / 20.0f);
    if (ap > 0.02f) CHECK(ap < prev);  // closes monotonically down to the insole's width
    prev = ap;
  }
  CHECK(ParseHandKind("three_finger").value() == HandKind::kThreeFinger);
  CHECK(std::string(HandKindName(HandKind::kThreeFinger)) == "three_finger");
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
