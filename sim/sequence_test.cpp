#include "sim/sequence.h"

#include <doctest/doctest.h>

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
}

}  // namespace gw::sim
