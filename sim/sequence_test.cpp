#include "sim/sequence.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace gw::sim {
namespace {

SequenceSpec Spec(ObjectKind object, SequenceKind kind, int grasp = 0) {
  SequenceSpec s;
  s.object = object;
  s.kind = kind;
  s.grasp = grasp;
  s.width = 160;
  s.height = 120;
  return s;
}

// Largest fingertip penetration into the undeformed object at rest over all frames (m;
// negative = no tip ever touches).
float MaxPenetration(const SequenceGenerator& gen) {
  HandPose pose;
  float worst = -1.0f;
  for (int f = 0; f < gen.frames(); ++f) {
    REQUIRE(gen.hand().Pose(gen.joints(f), gen.camera_T_base(), pose).ok());
    for (const Eigen::Vector3f& tip : pose.fingertips) {
      worst = std::max(worst, gen.hand().tip_radius() - gen.scene().object().SignedDistance(tip, nullptr, nullptr));
    }
  }
  return worst;
}

float FinalDisplacement(const SequenceGenerator& gen) { return gen.truth(gen.frames() - 1).max_displacement; }

}  // namespace

TEST_CASE("grasp sequences: contact after onset, deformation grows after contact, 3 mm onset") {
  float sponge_final = 0.0f;
  for (ObjectKind object : {ObjectKind::kSponge, ObjectKind::kBrick, ObjectKind::kGlass, ObjectKind::kInsole}) {
    for (int grasp = 0; grasp < 3; ++grasp) {
      INFO(ObjectKindName(object), " grasp ", grasp);
      SequenceGenerator gen;
      REQUIRE(gen.Init(Spec(object, SequenceKind::kGrasp, grasp)).ok());
      const int onset = gen.spec().onset_frame;
      const int contact = gen.first_contact_frame();
      const int deformed = gen.deformed_frame();
      CHECK(contact > onset + 30);
      REQUIRE(deformed >= contact);
      CHECK(gen.truth(deformed).max_displacement >= 0.003f);
      CHECK(gen.truth(deformed - 1).max_displacement < 0.003f);
      for (int f = 0; f < gen.frames(); ++f) {
        const GroundTruth& g = gen.truth(f);
        CHECK(g.hand_moving == (f >= onset));
        CHECK(g.deformed == (f >= deformed));
        CHECK(g.in_contact == (g.num_contacts > 0));
        if (f < contact) CHECK(g.max_displacement == 0.0f);
      }
      // Deformation grows after contact and is held at the end, with the object in the hand.
      const GroundTruth& last = gen.truth(gen.frames() - 1);
      CHECK(last.in_contact);
      CHECK(last.in_hand);
      CHECK(last.max_displacement >= gen.truth(deformed).max_displacement);
      if (object == ObjectKind::kSponge) {
        CHECK(last.max_displacement > 0.010f);
        CHECK(last.max_displacement < 0.025f);
        if (grasp == 0) sponge_final = last.max_displacement;
      } else if (object != ObjectKind::kInsole) {
        CHECK(last.max_displacement < 0.012f);
      }
    }
  }
  CHECK(sponge_final > 0.015f);
}

TEST_CASE("the three-finger gripper is placed and closes on every object") {
  for (ObjectKind object : {ObjectKind::kSponge, ObjectKind::kBrick, ObjectKind::kGlass, ObjectKind::kInsole}) {
    for (int grasp = 0; grasp < 3; ++grasp) {
      INFO(ObjectKindName(object), " grasp ", grasp);
      SequenceSpec spec = Spec(object, SequenceKind::kGrasp, grasp);
      spec.hand = HandKind::kThreeFinger;
      SequenceGenerator gen;
      const Status s = gen.Init(spec);
      REQUIRE_MESSAGE(s.ok(), s.message());
      REQUIRE(gen.hand().num_tips() == 3);
      const int contact = gen.first_contact_frame();
      CHECK(contact > gen.spec().onset_frame + 30);
      REQUIRE(gen.deformed_frame() >= contact);
      // Every fingertip reaches the object and the object ends up between thumb and fingers.
      const GroundTruth& last = gen.truth(gen.frames() - 1);
      CHECK(last.num_contacts == 3);
      CHECK(last.in_hand);
    }
  }
}

TEST_CASE("slip: contact is lost after the object slides out; no_contact never touches") {
  SequenceGenerator slip;
  REQUIRE(slip.Init(Spec(ObjectKind::kSponge, SequenceKind::kSlip)).ok());
  const int contact = slip.first_contact_frame();
  REQUIRE(contact > 0);
  int lost = -1;
  for (int f = contact; f < slip.frames(); ++f) {
    if (!slip.truth(f).in_contact) {
      lost = f;
      break;
    }
  }
  REQUIRE(lost > contact + slip.spec().slip_delay);
  for (int f = lost; f < slip.frames(); ++f) {
    CHECK_FALSE(slip.truth(f).in_contact);
    CHECK_FALSE(slip.truth(f).in_hand);
    CHECK(slip.truth(f).deformed);  // latched
    CHECK(slip.truth(f).max_displacement == 0.0f);
  }
  SequenceFrame fr;
  REQUIRE(slip.Render(slip.frames() - 1, fr).ok());
  CHECK(fr.world_T_object.translation().x() == doctest::Approx(0.15f));

  for (ObjectKind object : {ObjectKind::kSponge, ObjectKind::kGlass}) {
    SequenceGenerator none;
    REQUIRE(none.Init(Spec(object, SequenceKind::kNoContact)).ok());
    CHECK(none.first_contact_frame() == -1);
    CHECK(none.deformed_frame() == -1);
    CHECK(none.truth(none.frames() - 1).closure == 1.0f);
  }
}

TEST_CASE("rendered frames: joints, truth, geometry changes where the fingers press, determinism") {
  SequenceGenerator a, b, c;
  SequenceSpec spec = Spec(ObjectKind::kSponge, SequenceKind::kGrasp);
  REQUIRE(a.Init(spec).ok());
  REQUIRE(b.Init(spec).ok());
  spec.seed = 99;
  REQUIRE(c.Init(spec).ok());
  SequenceFrame f1, f2, f3;
  const int last = a.frames() - 1;
  REQUIRE(a.Render(last, f1).ok());
  REQUIRE(b.Render(last, f2).ok());
  REQUIRE(c.Render(last, f3).ok());
  CHECK(f1.image.depth == f2.image.depth);
  CHECK(f1.image.rgb == f2.image.rgb);
  CHECK(f1.joints == f2.joints);
  CHECK(f1.image.depth != f3.image.depth);
  REQUIRE(f1.joints.size() == a.hand().num_joints());
  for (std::size_t i = 0; i < f1.joints.size(); ++i) {
    const Joint& j = a.hand().model().joints()[static_cast<std::size_t>(a.hand().model().actuated_joint(i))];
    CHECK(f1.joints[i] >= j.lower);
    CHECK(f1.joints[i] <= j.upper);
    CHECK(f1.joints[i] == a.joints(last)[i]);
  }
  CHECK(f1.truth.deformed);
  CHECK(f1.index == last);
  // Out-of-order rendering gives the same bytes.
  SequenceFrame early, again;
  REQUIRE(a.Render(10, early).ok());
  REQUIRE(a.Render(last, again).ok());
  CHECK(again.image.depth == f1.image.depth);
  // Where the sponge is visible both before contact and at the end, some of it moved back.
  SequenceFrame before;
  REQUIRE(a.Render(a.first_contact_frame() - 1, before).ok());
  int deeper = 0, shared = 0;
  const auto obj = static_cast<std::uint8_t>(PixelLabel::kObject);
  for (std::size_t i = 0; i < before.image.label.size(); ++i) {
    if (before.image.label[i] != obj || f1.image.label[i] != obj) continue;
    ++shared;
    deeper += f1.image.ideal_depth[i] - before.image.ideal_depth[i] > 0.004f;
  }
  CHECK(shared > 50);
  CHECK(deeper > 3);
  CHECK(a.Render(a.frames(), f1).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("rigid controls: the fingertips stop at the surface; contact and in-hand, never deformed") {
  for (ObjectKind object : {ObjectKind::kBlock, ObjectKind::kCan}) {
    for (HandKind hand : {HandKind::kAllegro, HandKind::kShadow}) {
      INFO(ObjectKindName(object), " ", HandKindName(hand));
      SequenceSpec spec = Spec(object, SequenceKind::kGrasp);
      spec.hand = hand;
      spec.stiffness = 1.5f;  // 1.5 x 0 is still 0
      SequenceGenerator gen;
      REQUIRE(gen.Init(spec).ok());
      CHECK(gen.indentation() == 0.0f);
      const int contact = gen.first_contact_frame();
      CHECK(contact > gen.spec().onset_frame);
      CHECK(gen.deformed_frame() == -1);
      for (int f = 0; f < gen.frames(); ++f) {
        CHECK(gen.truth(f).max_displacement == 0.0f);
        CHECK_FALSE(gen.truth(f).deformed);
      }
      CHECK(gen.truth(gen.frames() - 1).in_hand);
      // Touching (within the clearance) but never pressing in.
      const float pen = MaxPenetration(gen);
      CHECK(pen <= 1e-5f);
      CHECK(pen >= -kTouchClearance);
    }
  }
  // A rigid object that slips out of the hand: contact lost, still never deformed.
  SequenceGenerator slip;
  REQUIRE(slip.Init(Spec(ObjectKind::kCan, SequenceKind::kSlip)).ok());
  REQUIRE(slip.first_contact_frame() > 0);
  CHECK_FALSE(slip.truth(slip.frames() - 1).in_contact);
  CHECK(slip.deformed_frame() == -1);
  // A deformable object with the limit forced to 0 behaves like a rigid one.
  SequenceSpec zero = Spec(ObjectKind::kSponge, SequenceKind::kGrasp);
  zero.max_indentation = 0.0f;
  SequenceGenerator z;
  REQUIRE(z.Init(zero).ok());
  CHECK(z.first_contact_frame() > 0);
  CHECK(FinalDisplacement(z) < 1e-3f);
}

TEST_CASE("stiffness multiplies the indentation limit: deeper stops, larger deformation") {
  for (ObjectKind object : {ObjectKind::kSponge, ObjectKind::kBrick}) {
    float last_disp = 0.0f;
    const float base = object == ObjectKind::kSponge ? 0.018f : 0.006f;
    for (float stiffness : {0.5f, 1.0f, 1.5f}) {
      INFO(ObjectKindName(object), " stiffness ", stiffness);
      SequenceSpec spec = Spec(object, SequenceKind::kGrasp);
      spec.stiffness = stiffness;
      SequenceGenerator gen;
      REQUIRE(gen.Init(spec).ok());
      CHECK(gen.indentation() == doctest::Approx(base * stiffness));
      CHECK(MaxPenetration(gen) <= gen.indentation() + 1e-4f);
      CHECK(MaxPenetration(gen) > 0.5f * gen.indentation());
      CHECK(FinalDisplacement(gen) > last_disp);
      last_disp = FinalDisplacement(gen);
    }
  }
}

TEST_CASE("size scale: the hand closes on the scaled object at its scaled grasp height") {
  for (HandKind hand : {HandKind::kAllegro, HandKind::kShadow}) {
    int last_contact = 1 << 30;
    for (float scale : {0.7f, 1.0f, 1.3f}) {
      INFO(HandKindName(hand), " scale ", scale);
      SequenceSpec spec = Spec(ObjectKind::kBrick, SequenceKind::kGrasp);
      spec.hand = hand;
      spec.size_scale = scale;
      SequenceGenerator gen;
      REQUIRE(gen.Init(spec).ok());
      CHECK(gen.scene().object().LocalBox().max().z() == doctest::Approx(0.10f * scale));
      // A wider object is reached earlier on the same closing motion.
      CHECK(gen.first_contact_frame() < last_contact);
      last_contact = gen.first_contact_frame();
      CHECK(gen.truth(gen.frames() - 1).in_hand);
      CHECK(MaxPenetration(gen) <= gen.indentation() + 1e-4f);
      // The thumb-to-fingers midpoint holds the object at 6 cm x scale above the table.
      HandPose pose;
      REQUIRE(gen.hand().Pose(gen.joints(gen.frames() - 1), gen.world_T_base(), pose).ok());
      Eigen::Vector3f fingers = Eigen::Vector3f::Zero();
      for (std::size_t t = 0; t < pose.fingertips.size(); ++t) {
        if (t != gen.hand().thumb()) fingers += pose.fingertips[t];
      }
      fingers /= static_cast<float>(pose.fingertips.size() - 1);
      const Eigen::Vector3f mid = 0.5f * (fingers + pose.fingertips[gen.hand().thumb()]);
      CHECK(std::fabs(mid.z() - 0.06f * scale) < 0.015f);
      CHECK(std::fabs(mid.x()) < 0.02f);
      CHECK(std::fabs(mid.y()) < 0.02f);
    }
  }
}

TEST_CASE("the camera changes the view, not the hand placement; the object stays in view") {
  const SequenceSpec nominal = Spec(ObjectKind::kBrick, SequenceKind::kGrasp, 1);
  SequenceGenerator ref;
  REQUIRE(ref.Init(nominal).ok());
  struct Cam {
    float distance, elevation, azimuth, focal, du, dv;
  };
  for (const Cam& cam : {Cam{0.5f, 70.0f, 0.0f, 600.0f, 20.0f, 20.0f}, Cam{1.2f, 20.0f, 135.0f, 500.0f, -20.0f, 20.0f},
                         Cam{0.5f, 20.0f, -90.0f, 600.0f, -20.0f, -20.0f}, Cam{0.8f, 45.0f, 250.0f, 550.0f, 0.0f, 0.0f}}) {
    INFO(cam.distance, " m ", cam.elevation, " deg az ", cam.azimuth);
    SequenceSpec spec = nominal;
    spec.scene.camera_distance = cam.distance;
    spec.scene.camera_elevation_deg = cam.elevation;
    spec.scene.camera_azimuth_deg = cam.azimuth;
    spec.scene.focal = cam.focal;
    spec.scene.principal_offset_u = cam.du;
    spec.scene.principal_offset_v = cam.dv;
    SequenceGenerator gen;
    REQUIRE(gen.Init(spec).ok());
    CHECK(gen.world_T_base().isApprox(ref.world_T_base(), 1e-5f));
    CHECK(gen.camera_T_base().isApprox(gen.scene().camera_T_world() * gen.world_T_base(), 1e-5f));
    CHECK_FALSE(gen.camera_T_base().isApprox(ref.camera_T_base(), 1e-3f));
    CHECK(gen.first_contact_frame() == ref.first_contact_frame());
    CHECK(gen.deformed_frame() == ref.deformed_frame());
    for (int f = 0; f < gen.frames(); f += 10) {
      CHECK(gen.truth(f).max_displacement == doctest::Approx(ref.truth(f).max_displacement).epsilon(1e-3));
    }
    CHECK(gen.intrinsics().fx == doctest::Approx(cam.focal / 4.0f));  // 160x120
    // Rendered: the object is seen, and not cut by the image border.
    SequenceFrame fr;
    REQUIRE(gen.Render(gen.frames() - 1, fr).ok());
    int seen = 0;
    const auto obj = static_cast<std::uint8_t>(PixelLabel::kObject);
    for (int v = 0; v < fr.image.height; ++v) {
      for (int u = 0; u < fr.image.width; ++u) {
        if (fr.image.label[static_cast<std::size_t>(v * fr.image.width + u)] != obj) continue;
        ++seen;
        CHECK((u > 0 && v > 0 && u < fr.image.width - 1 && v < fr.image.height - 1));
      }
    }
    CHECK(seen > 20);
  }
  // Too close and too steep for the 1.3 x insole (32.5 cm long): a clear error, not a
  // session with the object cut off.
  SequenceSpec bad = Spec(ObjectKind::kInsole, SequenceKind::kGrasp);
  bad.size_scale = 1.3f;
  bad.scene.camera_distance = 0.5f;
  bad.scene.camera_elevation_deg = 70.0f;
  bad.scene.camera_azimuth_deg = 90.0f;
  bad.scene.focal = 600.0f;
  bad.scene.principal_offset_u = -20.0f;
  bad.scene.principal_offset_v = -20.0f;
  SequenceGenerator g;
  const Status st = g.Init(bad);
  CHECK(st.code() == StatusCode::kFailedPrecondition);
  CHECK(std::string(st.message()).find("insole") != std::string::npos);
  CHECK(std::string(st.message()).find("leaves the image") != std::string::npos);
  bad.scene.camera_distance = 0.8f;
  CHECK(g.Init(bad).ok());
}

TEST_CASE("sequence spec errors and names") {
  SequenceGenerator g;
  SequenceSpec s = Spec(ObjectKind::kBrick, SequenceKind::kGrasp);
  s.grasp = 3;
  CHECK(g.Init(s).code() == StatusCode::kInvalidArgument);
  s.grasp = 0;
  s.onset_frame = 400;
  CHECK(g.Init(s).code() == StatusCode::kInvalidArgument);
  CHECK(ParseSequenceKind("no_contact").value() == SequenceKind::kNoContact);
  CHECK(ParseSequenceKind("drop").status().code() == StatusCode::kInvalidArgument);
  s.onset_frame = 30;
  s.stiffness = 0.0f;
  CHECK(g.Init(s).code() == StatusCode::kInvalidArgument);
  s.stiffness = 1.0f;
  s.size_scale = 0.0f;
  CHECK(g.Init(s).code() == StatusCode::kInvalidArgument);
  s.size_scale = std::nanf("");
  CHECK(g.Init(s).code() == StatusCode::kInvalidArgument);
}

}  // namespace gw::sim
