#include "sim/objects.h"

#include <doctest/doctest.h>

#include <cmath>
#include <iterator>
#include <string>
#include <vector>

namespace gw::sim {
namespace {

SurfaceContact At(const DeformableObject& o, const Eigen::Vector3f& tip, float r, int id = 0) {
  SurfaceContact c;
  REQUIRE(o.Probe(tip, r, &c));
  c.id = id;
  return c;
}

}  // namespace

TEST_CASE("object kinds parse and print") {
  int rigid = 0;
  for (ObjectKind k : kAllObjectKinds) {
    Result<ObjectKind> r = ParseObjectKind(ObjectKindName(k));
    REQUIRE(r.ok());
    CHECK(*r == k);
    rigid += IsRigid(k) ? 1 : 0;
  }
  CHECK(std::size(kAllObjectKinds) == 6);
  CHECK(rigid == 2);
  CHECK(IsRigid(ObjectKind::kBlock));
  CHECK(IsRigid(ObjectKind::kCan));
  CHECK_FALSE(IsRigid(ObjectKind::kSponge));
  CHECK(std::string(ObjectKindName(ObjectKind::kBlock)) == "block");
  CHECK(std::string(ObjectKindName(ObjectKind::kCan)) == "can");
  CHECK(ParseObjectKind("cup").status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("rigid controls: block 8 x 5 x 5 cm lying, can r 3.3 cm h 11.5 cm closed, never displaced") {
  const DeformableObject block(ObjectKind::kBlock, 1);
  Eigen::Vector3f cl, n;
  CHECK(block.SignedDistance(Eigen::Vector3f(0, -0.035f, 0.025f), &cl, &n) == doctest::Approx(0.01f));
  CHECK(n.y() == doctest::Approx(-1.0f));
  CHECK(block.SignedDistance(Eigen::Vector3f(0.05f, 0, 0.025f), nullptr, nullptr) == doctest::Approx(0.01f));
  CHECK(block.SignedDistance(Eigen::Vector3f(0, 0, 0.06f), nullptr, nullptr) == doctest::Approx(0.01f));
  CHECK(block.SignedDistance(Eigen::Vector3f(0, 0, 0.025f), nullptr, nullptr) == doctest::Approx(-0.025f));
  const DeformableObject can(ObjectKind::kCan, 1);
  CHECK(can.SignedDistance(Eigen::Vector3f(0.05f, 0, 0.05f), &cl, &n) == doctest::Approx(0.017f));
  CHECK(n.x() == doctest::Approx(1.0f));
  CHECK(can.SignedDistance(Eigen::Vector3f(0, 0, 0.125f), nullptr, nullptr) == doctest::Approx(0.01f));
  CHECK(can.SignedDistance(Eigen::Vector3f(0, 0, 0.05f), nullptr, nullptr) == doctest::Approx(-0.033f));
  // Rays: the can is closed (a ray down the axis stops on the lid, not the bottom as in the
  // open glass), the block's top face is at 5 cm.
  Hit lid;
  REQUIRE(can.Intersect(Ray{Eigen::Vector3f(0, 0, 0.5f), Eigen::Vector3f(0, 0, -1)}, 0.0f, lid));
  CHECK(lid.t == doctest::Approx(0.5f - 0.115f));
  CHECK(lid.n.z() == doctest::Approx(1.0f));
  Hit side;
  REQUIRE(can.Intersect(Ray{Eigen::Vector3f(0, -0.5f, 0.05f), Eigen::Vector3f(0, 1, 0)}, 0.0f, side));
  CHECK(side.t == doctest::Approx(0.5f - 0.033f));
  Hit top;
  REQUIRE(block.Intersect(Ray{Eigen::Vector3f(0.01f, 0.01f, 0.5f), Eigen::Vector3f(0, 0, -1)}, 0.0f, top));
  CHECK(top.t == doctest::Approx(0.45f));
  CHECK(block.colour().r > block.colour().b);  // wood, not grey
  CHECK(std::abs(can.colour().r - can.colour().b) < 16);  // grey metal
  CHECK(std::abs(can.colour().g - can.colour().b) < 16);

  // Deep contacts on both: no displacement anywhere, and the rendered surface does not move.
  for (const DeformableObject* base : {&block, &can}) {
    DeformableObject o = *base;
    INFO(ObjectKindName(o.kind()));
    const SurfaceContact c1 = At(o, Eigen::Vector3f(0, -0.025f - 0.012f + 0.008f - (o.kind() == ObjectKind::kCan ? 0.008f : 0.0f), 0.03f), 0.012f, 0);
    const SurfaceContact c2 = At(o, Eigen::Vector3f(0, 0.025f + 0.012f - 0.008f + (o.kind() == ObjectKind::kCan ? 0.008f : 0.0f), 0.03f), 0.012f, 1);
    CHECK(c1.depth == doctest::Approx(0.008f));
    const Ray r{Eigen::Vector3f(0, -0.5f, 0.03f), Eigen::Vector3f(0, 1, 0)};
    Hit before, after;
    REQUIRE(o.Intersect(r, 0.0f, before));
    const SurfaceContact both[] = {c1, c2};
    REQUIRE(o.SetContacts(both).ok());
    CHECK(o.MaxDisplacement() == 0.0f);
    CHECK(o.InwardDisplacement(c1.point, c1.normal, c1.part) == 0.0f);
    CHECK(o.InwardDisplacement(c2.point, c2.normal, c2.part) == 0.0f);
    REQUIRE(o.Intersect(r, 0.0f, after));
    CHECK(after.t == before.t);
    CHECK(after.n.isApprox(before.n));
  }
}

TEST_CASE("size scale multiplies every dimension; 1 is the default exactly") {
  for (ObjectKind k : kAllObjectKinds) {
    INFO(ObjectKindName(k));
    const DeformableObject one(k, 3), def(k, 3, 1.0f), big(k, 3, 1.3f), small(k, 3, 0.7f);
    const Eigen::AlignedBox3f b1 = one.LocalBox(), bb = big.LocalBox(), bs = small.LocalBox();
    CHECK(def.LocalBox().min() == b1.min());
    CHECK(def.LocalBox().max() == b1.max());
    CHECK(b1.min().z() == 0.0f);  // every object stands on the table
    CHECK((bb.max() - 1.3f * b1.max()).norm() < 1e-6f);
    CHECK((bb.min() - 1.3f * b1.min()).norm() < 1e-6f);
    CHECK((bs.max() - 0.7f * b1.max()).norm() < 1e-6f);
    // The distance field scales with the solid: a point scaled with it keeps its (scaled) distance.
    const Eigen::Vector3f p(0.01f, -0.08f, 0.03f);
    CHECK(big.SignedDistance(1.3f * p, nullptr, nullptr) ==
          doctest::Approx(1.3f * one.SignedDistance(p, nullptr, nullptr)).epsilon(1e-4));
    CHECK(big.size_scale() == 1.3f);
  }
  // Analytic sizes at 1: sponge 10 x 7 x 4, brick 6 x 4 x 10, glass r 3.5 h 10, insole
  // 25 x 0.5 x 9, block 8 x 5 x 5, can r 3.3 h 11.5 (cm).
  const auto size = [](ObjectKind k) { return Eigen::Vector3f(DeformableObject(k, 1).LocalBox().sizes()); };
  CHECK((size(ObjectKind::kSponge) - Eigen::Vector3f(0.10f, 0.07f, 0.04f)).norm() < 1e-6f);
  CHECK((size(ObjectKind::kBrick) - Eigen::Vector3f(0.06f, 0.04f, 0.10f)).norm() < 1e-6f);
  CHECK((size(ObjectKind::kGlass) - Eigen::Vector3f(0.07f, 0.07f, 0.10f)).norm() < 1e-6f);
  CHECK((size(ObjectKind::kInsole) - Eigen::Vector3f(0.25f, 0.005f, 0.09f)).norm() < 1e-6f);
  CHECK((size(ObjectKind::kBlock) - Eigen::Vector3f(0.08f, 0.05f, 0.05f)).norm() < 1e-6f);
  CHECK((size(ObjectKind::kCan) - Eigen::Vector3f(0.066f, 0.066f, 0.115f)).norm() < 1e-6f);
  // A scaled glass is rendered at its scaled radius.
  const DeformableObject glass(ObjectKind::kGlass, 1, 0.7f);
  Hit h;
  REQUIRE(glass.Intersect(Ray{Eigen::Vector3f(0, -0.5f, 0.03f), Eigen::Vector3f(0, 1, 0)}, 0.0f, h));
  CHECK(h.t == doctest::Approx(0.5f - 0.7f * 0.035f));
}

TEST_CASE("signed distance and fingertip probes against the undeformed solids") {
  const DeformableObject sponge(ObjectKind::kSponge, 1);  // 10 x 7 x 4 cm on z = 0
  Eigen::Vector3f cl, n;
  CHECK(sponge.SignedDistance(Eigen::Vector3f(0, -0.045f, 0.02f), &cl, &n) == doctest::Approx(0.01f));
  CHECK(n.y() == doctest::Approx(-1.0f));
  CHECK(cl.y() == doctest::Approx(-0.035f));
  CHECK(sponge.SignedDistance(Eigen::Vector3f(0, 0, 0.02f), nullptr, nullptr) == doctest::Approx(-0.02f));
  SurfaceContact c;
  CHECK(sponge.Probe(Eigen::Vector3f(0, -0.04f, 0.02f), 0.012f, &c));
  CHECK(c.depth == doctest::Approx(0.007f));
  CHECK(c.part == 2);  // -y face
  CHECK_FALSE(sponge.Probe(Eigen::Vector3f(0, -0.05f, 0.02f), 0.012f, &c));

  const DeformableObject glass(ObjectKind::kGlass, 1);  // r 3.5 cm, h 10 cm
  CHECK(glass.SignedDistance(Eigen::Vector3f(0.05f, 0, 0.05f), &cl, &n) == doctest::Approx(0.015f));
  CHECK(n.x() == doctest::Approx(1.0f));
  CHECK(glass.SignedDistance(Eigen::Vector3f(0, 0, 0.12f), nullptr, nullptr) == doctest::Approx(0.02f));

  // A rigid pose moves everything.
  DeformableObject moved(ObjectKind::kSponge, 1);
  moved.SetPose(Eigen::Isometry3f(Eigen::Translation3f(1, 0, 0)));
  CHECK(moved.SignedDistance(Eigen::Vector3f(1, -0.045f, 0.02f), nullptr, nullptr) == doctest::Approx(0.01f));
  // ProbeFace keeps measuring against the first face even past the middle of a thin box end.
  CHECK(sponge.ProbeFace(Eigen::Vector3f(0.045f, -0.02f, 0.02f), 0.012f, 2, &c));
  CHECK(c.depth == doctest::Approx(0.012f + 0.015f));
  CHECK(c.part == 2);
  CHECK_FALSE(sponge.ProbeFace(Eigen::Vector3f(0.08f, -0.03f, 0.02f), 0.012f, 2, &c));
}

TEST_CASE("contacts are validated") {
  DeformableObject o(ObjectKind::kBrick, 1);
  std::vector<SurfaceContact> many(DeformableObject::kMaxContacts + 1);
  CHECK(o.SetContacts(many).code() == StatusCode::kResourceExhausted);
  SurfaceContact bad;
  bad.depth = -1.0f;
  CHECK(o.SetContacts(std::span<const SurfaceContact>(&bad, 1)).code() == StatusCode::kInvalidArgument);
  CHECK(o.MaxDisplacement() == 0.0f);
}

TEST_CASE("sponge: Gaussian dent as deep as the penetration, a small bulge elsewhere, fixed bottom") {
  DeformableObject s(ObjectKind::kSponge, 1);
  const SurfaceContact c = At(s, Eigen::Vector3f(0, -0.035f - 0.012f + 0.01f, 0.02f), 0.012f);
  CHECK(c.depth == doctest::Approx(0.01f));
  REQUIRE(s.SetContacts(std::span<const SurfaceContact>(&c, 1)).ok());
  CHECK(s.InwardDisplacement(c.point, c.normal, c.part) == doctest::Approx(0.01f));
  CHECK(s.MaxDisplacement() == doctest::Approx(0.01f).epsilon(0.02));
  // Width w = 1.2 cm + depth / 2 = 1.7 cm: one w away the dent is exp(-1/2) of the depth (minus
  // the bulge share).
  const Eigen::Vector3f one_w = c.point + Eigen::Vector3f(0.017f, 0, 0);
  const float d1 = s.InwardDisplacement(one_w, c.normal, c.part);
  CHECK(d1 < 0.01f * std::exp(-0.5f) + 1e-4f);
  CHECK(d1 > 0.01f * std::exp(-0.5f) - 0.001f);
  // Far side: bulges out (negative), less than a millimetre.
  const float far = s.InwardDisplacement(Eigen::Vector3f(0, 0.035f, 0.03f), Eigen::Vector3f::UnitY(), 3);
  CHECK(far < 0.0f);
  CHECK(far > -0.001f);
  CHECK(s.InwardDisplacement(Eigen::Vector3f(0, 0, 0), -Eigen::Vector3f::UnitZ(), 4) == 0.0f);
}

TEST_CASE("deformed rendering moves the surface along the view ray by the displacement") {
  DeformableObject s(ObjectKind::kSponge, 1);
  s.SetPose(Eigen::Isometry3f(Eigen::Translation3f(0, 0.5f, 0)));  // front face at y = 0.465
  const Ray r{Eigen::Vector3f(0, 0, 0.02f), Eigen::Vector3f(0, 1, 0)};
  Hit before;
  REQUIRE(s.Intersect(r, 0.0f, before));
  CHECK(before.t == doctest::Approx(0.465f));
  SurfaceContact c = At(s, Eigen::Vector3f(0, 0.465f - 0.012f + 0.008f, 0.02f), 0.012f);
  REQUIRE(s.SetContacts(std::span<const SurfaceContact>(&c, 1)).ok());
  Hit after;
  REQUIRE(s.Intersect(r, 0.0f, after));
  // Normal incidence at the contact point: exactly the dent depth deeper.
  CHECK(after.t == doctest::Approx(0.465f + 0.008f).epsilon(1e-4));
  // Oblique ray at 45 deg aimed at the contact: the displaced tangent plane is hit
  // d / cos(45) further along the ray, approximately (the field is re-sampled).
  const Ray o{Eigen::Vector3f(-0.3f, 0.165f, 0.02f), Eigen::Vector3f(1, 1, 0)};
  Hit ob0, ob1;
  REQUIRE(s.SetContacts({}).ok());
  REQUIRE(s.Intersect(o, 0.0f, ob0));
  REQUIRE(s.SetContacts(std::span<const SurfaceContact>(&c, 1)).ok());
  REQUIRE(s.Intersect(o, 0.0f, ob1));
  const float moved = (ob1.t - ob0.t) * std::sqrt(2.0f);  // metres along the ray
  CHECK(moved > 0.5f * 0.008f * std::sqrt(2.0f));
  CHECK(moved < 1.05f * 0.008f * std::sqrt(2.0f));
  // A far pixel is barely affected.
  const Ray side{Eigen::Vector3f(0.045f, 0, 0.005f), Eigen::Vector3f(0, 1, 0)};
  Hit s0;
  REQUIRE(s.Intersect(side, 0.0f, s0));
  CHECK(std::fabs(s0.t - 0.465f) < 0.002f);
}

TEST_CASE("brick: dents in the middle of the contacted face only, rigid edges") {
  DeformableObject b(ObjectKind::kBrick, 1);  // 6 x 4 x 10 cm, centre z = 5 cm
  const SurfaceContact c = At(b, Eigen::Vector3f(0, -0.02f - 0.012f + 0.005f, 0.05f), 0.012f);
  REQUIRE(b.SetContacts(std::span<const SurfaceContact>(&c, 1)).ok());
  CHECK(b.InwardDisplacement(c.point, c.normal, c.part) == doctest::Approx(0.005f));
  CHECK(b.MaxDisplacement() == doctest::Approx(0.005f).epsilon(0.02));
  // Face edge (x = half width) and the other faces do not move.
  CHECK(b.InwardDisplacement(Eigen::Vector3f(0.03f, -0.02f, 0.05f), c.normal, c.part) == doctest::Approx(0.0f));
  CHECK(b.InwardDisplacement(Eigen::Vector3f(0.03f, 0, 0.05f), Eigen::Vector3f::UnitX(), 1) == 0.0f);
  // A contact near an edge dents less than its penetration (the panel gives in towards its
  // middle instead).
  const SurfaceContact e = At(b, Eigen::Vector3f(0.027f, -0.02f - 0.012f + 0.005f, 0.05f), 0.012f);
  REQUIRE(b.SetContacts(std::span<const SurfaceContact>(&e, 1)).ok());
  CHECK(b.MaxDisplacement() < 0.8f * 0.005f);
  CHECK(b.InwardDisplacement(e.point, e.normal, e.part) < 0.5f * 0.005f);
}

TEST_CASE("glass: dent at the contact, seeded angular lobes in and out, inner wall follows") {
  DeformableObject g1(ObjectKind::kGlass, 11), g2(ObjectKind::kGlass, 12);
  const SurfaceContact c = At(g1, Eigen::Vector3f(0, -0.035f - 0.012f + 0.008f, 0.05f), 0.012f, 2);
  REQUIRE(g1.SetContacts(std::span<const SurfaceContact>(&c, 1)).ok());
  REQUIRE(g2.SetContacts(std::span<const SurfaceContact>(&c, 1)).ok());
  CHECK(g1.InwardDisplacement(c.point, c.normal, 0) == doctest::Approx(0.008f).epsilon(0.01));
  int outward = 0, differ = 0;
  for (int i = 0; i < 72; ++i) {
    const float th = 2.0f * static_cast<float>(M_PI) * i / 72.0f;
    const Eigen::Vector3f n(std::cos(th), std::sin(th), 0);
    const Eigen::Vector3f p(0.035f * n.x(), 0.035f * n.y(), 0.05f);
    const float d = g1.InwardDisplacement(p, n, 0);
    outward += d < -1e-4f;
    differ += std::fabs(d - g2.InwardDisplacement(p, n, 0)) > 1e-4f;
    CHECK(g1.InwardDisplacement(p, -n, 1) == doctest::Approx(-d));  // inner wall moves the same way
  }
  CHECK(outward > 3);
  CHECK(differ > 10);
  // The lobes grow in with the depth: a shallow contact is a plain dent (nothing outward).
  SurfaceContact shallow = c;
  shallow.depth = 0.0015f;
  REQUIRE(g1.SetContacts(std::span<const SurfaceContact>(&shallow, 1)).ok());
  for (int i = 0; i < 72; ++i) {
    const float th = 2.0f * static_cast<float>(M_PI) * i / 72.0f;
    const Eigen::Vector3f n(std::cos(th), std::sin(th), 0);
    CHECK(g1.InwardDisplacement(Eigen::Vector3f(0.035f * n.x(), 0.035f * n.y(), 0.05f), n, 0) > -1e-6f);
  }
}

TEST_CASE("insole: local compression plus a bend of the ends towards the outer pushes") {
  DeformableObject s(ObjectKind::kInsole, 1);  // 25 cm along x, 5 mm along y, 9 cm tall
  std::vector<SurfaceContact> cs;
  // Two outer fingers on the -y face push +y, the thumb on +y pushes -y in the middle.
  cs.push_back(At(s, Eigen::Vector3f(0.045f, -0.0025f - 0.012f + 0.001f, 0.07f), 0.012f, 1));
  cs.push_back(At(s, Eigen::Vector3f(-0.045f, -0.0025f - 0.012f + 0.001f, 0.07f), 0.012f, 2));
  cs.push_back(At(s, Eigen::Vector3f(0, 0.0025f + 0.012f - 0.001f, 0.07f), 0.012f, 0));
  REQUIRE(s.SetContacts(cs).ok());
  // The ends move along +y (the outer fingers' push): the -y face then moves against its
  // outward normal (inward displacement > 0), the +y face along it.
  const float end_minus = s.InwardDisplacement(Eigen::Vector3f(0.125f, -0.0025f, 0.05f), -Eigen::Vector3f::UnitY(), 2);
  const float end_plus = s.InwardDisplacement(Eigen::Vector3f(0.125f, 0.0025f, 0.05f), Eigen::Vector3f::UnitY(), 3);
  CHECK(end_minus == doctest::Approx(0.003f).epsilon(0.05));  // sum of depths at |u| = 1
  CHECK(end_plus == doctest::Approx(-end_minus));
  CHECK(s.MaxDisplacement() >= 0.003f);
  CHECK(s.InwardDisplacement(cs[0].point, cs[0].normal, cs[0].part) > 0.001f * 0.9f);
}

}  // namespace gw::sim
