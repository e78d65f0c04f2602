#include "grasp/object_hull.h"

#include <doctest/doctest.h>

#include <initializer_list>
#include <random>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"

namespace gw {
namespace {

struct Hulls {
  std::vector<std::byte> mem;
  ObjectHull object;
  HandHull hand;
  Intersection inter;
  explicit Hulls(std::size_t n) {
    testing::InitInArena(mem, [&](Arena& a) { return Build(a, n); });
  }
  Status Build(Arena& a, std::size_t n) {
    GW_RETURN_IF_ERROR(object.Init(a, n));
    GW_RETURN_IF_ERROR(hand.Init(a));
    return inter.Init(a, n);
  }
};

// A 10 cm cube's corners plus interior points, centred at c.
std::vector<Point> Cube(const Eigen::Vector3f& c, float side, int interior, unsigned seed) {
  std::vector<Point> pts;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int i = 0; i < 8; ++i) {
    Point p;
    p.p = c + side * Eigen::Vector3f((i & 1) ? 0.5f : -0.5f, (i & 2) ? 0.5f : -0.5f, (i & 4) ? 0.5f : -0.5f);
    p.valid = 1;
    pts.push_back(p);
  }
  for (int i = 0; i < interior; ++i) {
    Point p;
    p.p = c + side * Eigen::Vector3f(u(rng), u(rng), u(rng));
    p.valid = 1;
    pts.push_back(p);
  }
  return pts;
}

// Hand: palm + 4 tips at the corners of a regular-ish tetrahedron-like cap — here the 8 corners
// of a cube are too many (kMaxTips = 6), so use palm + 5 tips = an octahedron minus one vertex.
HandPose OctaHand(const Eigen::Vector3f& c, float h) {
  HandPose pose;
  pose.palm = c + Eigen::Vector3f(0, 0, -h);
  pose.fingertips.push_back(c + Eigen::Vector3f(h, 0, 0));
  pose.fingertips.push_back(c + Eigen::Vector3f(-h, 0, 0));
  pose.fingertips.push_back(c + Eigen::Vector3f(0, h, 0));
  pose.fingertips.push_back(c + Eigen::Vector3f(0, -h, 0));
  pose.fingertips.push_back(c + Eigen::Vector3f(0, 0, h));
  return pose;
}

TEST_CASE("O of a cube, H of an octahedron, I of the octahedron inside the cube") {
  Hulls h(2000);
  const Eigen::Vector3f c(0.01f, -0.02f, 0.8f);
  std::vector<Point> cube = Cube(c, 0.1f, 500, 1);
  REQUIRE(h.object.Update(cube).ok());
  CHECK_FALSE(h.object.degenerate());
  CHECK(h.object.volume() == doctest::Approx(1e-3).scale(0).epsilon(1e-4));
  // Octahedron with half-diagonal 4 cm: volume (4/3) h^3, entirely inside the cube.
  REQUIRE(h.hand.Update(OctaHand(c, 0.04f)).ok());
  const double octa = 4.0 / 3.0 * 0.04 * 0.04 * 0.04;
  CHECK(h.hand.volume() == doctest::Approx(octa).scale(0).epsilon(1e-4));
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == doctest::Approx(octa).scale(0).epsilon(1e-4));
  // Move the hand 5 cm along +x: the octahedron's x >= 0.05-0.04... half of it leaves the cube
  // face at x = c.x + 0.05 exactly through its centre: I = octa / 2.
  REQUIRE(h.hand.Update(OctaHand(c + Eigen::Vector3f(0.05f, 0, 0), 0.04f)).ok());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == doctest::Approx(octa / 2).scale(0).epsilon(1e-3));
  // Far away: I = 0.
  REQUIRE(h.hand.Update(OctaHand(c + Eigen::Vector3f(1, 0, 0), 0.04f)).ok());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == 0.0);
  // Centroid of the object points.
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const Point& p : cube) s += p.p.cast<double>();
  CHECK((h.object.centroid().cast<double>() - s / cube.size()).norm() < 1e-6);
}

// An axis-aligned box [lo, hi]: its 8 corners plus interior points (its hull is the box).
std::vector<Point> Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, int interior, unsigned seed) {
  std::vector<Point> pts;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 8 + interior; ++i) {
    const Eigen::Vector3f t = i < 8 ? Eigen::Vector3f((i & 1) ? 1.0f : 0.0f, (i & 2) ? 1.0f : 0.0f, (i & 4) ? 1.0f : 0.0f)
                                    : Eigen::Vector3f(u(rng), u(rng), u(rng));
    Point p;
    p.p = lo + (hi - lo).cwiseProduct(t);
    p.valid = 1;
    pts.push_back(p);
  }
  return pts;
}

// A posed capsule a -> b of radius r on a finger link; the shape frame's x is `x_dir` (made
// orthogonal to the axis), so the hull's ring points include a, b +- r x_dir.
PosedShape FingerCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float r, const Eigen::Vector3f& x_dir) {
  PosedShape s;
  s.type = ShapeType::kCapsule;
  s.a = a;
  s.b = b;
  s.radius = r;
  s.finger = true;
  const Eigen::Vector3f z = (b - a).normalized();
  const Eigen::Vector3f x = (x_dir - x_dir.dot(z) * z).normalized();
  s.camera_T_shape.linear() << x, z.cross(x), z;
  s.camera_T_shape.translation() = 0.5f * (a + b);
  return s;
}

PosedShape FingerSphere(const Eigen::Vector3f& c, float r, const Eigen::Vector3f& x_dir) {
  PosedShape s = FingerCapsule(c, c + Eigen::Vector3f(0, 0, 1e-3f), r, x_dir);
  s.type = ShapeType::kSphere;
  s.b = c;
  s.camera_T_shape.translation() = c;
  return s;
}

// A finger: bones through `joints` (a capsule and a segment each), a tip sphere at the last.
void AddFinger(HandPose& pose, std::initializer_list<Eigen::Vector3f> joints, float r, const Eigen::Vector3f& x_dir) {
  const Eigen::Vector3f* prev = nullptr;
  for (const Eigen::Vector3f& j : joints) {
    if (prev != nullptr) {
      pose.shapes.push_back(FingerCapsule(*prev, j, r, x_dir));
      pose.segments.push_back(LinkSegment{*prev, j, true});
    }
    prev = &j;
  }
  pose.fingertips.push_back(*prev);
  pose.shapes.push_back(FingerSphere(*prev, r, x_dir));
}

// The same pose as the paper's H sees it: palm and fingertips only (no finger geometry).
HandPose TipsAndPalm(HandPose pose) {
  for (PosedShape& s : pose.shapes) s.finger = false;
  for (LinkSegment& s : pose.segments) s.finger = false;
  return pose;
}

HandPose Moved(HandPose pose, const Eigen::Vector3f& d) {
  pose.palm += d;
  for (Eigen::Vector3f& t : pose.fingertips) t += d;
  for (LinkSegment& s : pose.segments) {
    s.a += d;
    s.b += d;
  }
  for (PosedShape& s : pose.shapes) {
    s.a += d;
    s.b += d;
    s.camera_T_shape.pretranslate(d);
  }
  return pose;
}

// Three fingers caging a tall 4 x 4 x 15 cm box in one horizontal plane z = h (palm, bones and
// tips all in it): conv(fingertips ∪ palm) is flat (volume 0, I = 0) although the box is held.
// The finger solids (r = 1 cm, shape x = world z) give H = the plane's polygon Q of the bone end
// points thickened to |z - h| <= r: every hull point has |z - h| <= r, the ring points
// bone ends +- r z make the cross-section at |z - h| = r exactly Q, and Q contains the box's
// 4 x 4 cm section, so I = 0.04 * 0.04 * 2r exactly.
TEST_CASE("H encloses the finger links: a flat caging grasp of a tall box, I = section * 2r") {
  Hulls h(2000);
  const float z = 0.075f, r = 0.01f;
  const std::vector<Point> box = Box(Eigen::Vector3f(-0.02f, -0.02f, 0.0f), Eigen::Vector3f(0.02f, 0.02f, 0.15f), 300, 4);
  REQUIRE(h.object.Update(box).ok());
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  HandPose pose;
  pose.palm = Eigen::Vector3f(-0.07f, 0.0f, z);
  // Two fingers along the box's +-y sides (1 cm off its faces), the thumb against its +x face.
  AddFinger(pose, {{-0.05f, -0.03f, z}, {0.0f, -0.03f, z}, {0.03f, -0.03f, z}}, r, up);
  AddFinger(pose, {{-0.05f, 0.03f, z}, {0.0f, 0.03f, z}, {0.03f, 0.03f, z}}, r, up);
  AddFinger(pose, {{0.08f, 0.0f, z}, {0.03f, 0.0f, z}}, r, up);
  // The paper's H: palm and tips coplanar.
  REQUIRE(h.hand.Update(TipsAndPalm(pose)).ok());
  CHECK(h.hand.degenerate());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == 0.0);
  // The grasping hand's H.
  REQUIRE(h.hand.Update(pose).ok());
  CHECK_FALSE(h.hand.degenerate());
  CHECK(h.hand.points().size() == 1 + 3 + 2 * 5 + 5 * 14 + 3 * 8);  // palm, tips, 5 bones, 5 capsules, 3 spheres
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == doctest::Approx(0.04 * 0.04 * 2 * r).scale(0).epsilon(1e-4));
  CHECK(h.inter.volume() / h.object.volume() == doctest::Approx(2 * r / 0.15).epsilon(1e-4));
  // The hand centre (fall test) is still the mean of palm and fingertips.
  CHECK((h.hand.centroid() - Eigen::Vector3f(-0.07f + 0.03f * 3, 0.0f, 4 * z) / 4).norm() < 1e-6f);
}

// A top grasp of a tall box seen from -y: the visible part (O) is its front 8 mm. Two fingers on
// its -x face (at y = -+8 mm), the thumb on its +x face, the palm above: the tetrahedron of tips
// and palm stays within |y| <= 8 mm and misses O (y <= -12 mm): I = 0. The fingers' solids
// (r = 11 mm, shape x = world y) reach y = -19 mm (finger_1) and -11 mm (thumb) along their
// vertical bones, so H contains, for z in [0.075, 0.15], the quadrilateral (-0.031, -0.019),
// (0.031, -0.011), (0.031, 0), (-0.031, -0.008); its part inside O's section is the region above
// y_b(x) = -0.019 + (x + 0.031) 0.008 / 0.062 up to -0.012 over |x| <= 0.02: 1.2e-4 m^2, so
// I >= 1.2e-4 * 0.075 = 9.0e-6 m^3 (I/O >= 0.19).
HandPose TopGrasp() {
  const float r = 0.011f;
  const Eigen::Vector3f y = Eigen::Vector3f::UnitY();
  HandPose pose;
  pose.palm = Eigen::Vector3f(0.0f, 0.0f, 0.19f);
  AddFinger(pose, {{-0.01f, 0.0f, 0.18f}, {-0.031f, -0.008f, 0.15f}, {-0.031f, -0.008f, 0.075f}}, r, y);
  AddFinger(pose, {{-0.01f, 0.0f, 0.18f}, {-0.031f, 0.008f, 0.15f}, {-0.031f, 0.008f, 0.075f}}, r, y);
  AddFinger(pose, {{0.01f, 0.0f, 0.18f}, {0.031f, 0.0f, 0.15f}, {0.031f, 0.0f, 0.075f}}, r, y);
  return pose;
}

TEST_CASE("H of the grasping hand reaches the visible part of a tall box the tip tetrahedron misses") {
  Hulls h(2000);
  const Eigen::Vector3f lo(-0.02f, -0.02f, 0.0f), hi(0.02f, -0.012f, 0.15f);
  const std::vector<Point> front = Box(lo, hi, 300, 5);
  REQUIRE(h.object.Update(front).ok());
  const HandPose pose = TopGrasp();
  REQUIRE(h.hand.Update(TipsAndPalm(pose)).ok());
  CHECK_FALSE(h.hand.degenerate());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == 0.0);  // the thin tetrahedron misses it
  REQUIRE(h.hand.Update(pose).ok());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  MESSAGE("I = " << h.inter.volume() << " m^3, I/O = " << h.inter.volume() / h.object.volume());
  CHECK(h.inter.volume() >= 9.0e-6 * (1 - 1e-4));
  CHECK(h.inter.volume() <= h.object.volume());
  CHECK(h.inter.volume() / h.object.volume() > 0.19 * (1 - 1e-4));

  // Released: the box slid 0.15 m along +x out of the hand (the simulator's slip). H ends at
  // x = 0.031 + r < 0.13: I = 0.
  std::vector<Point> slid = front;
  for (Point& p : slid) p.p.x() += 0.15f;
  REQUIRE(h.object.Update(slid).ok());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == 0.0);

  // An open hand above the box: the fingers spread out to the sides, the lowest hand point is
  // 0.20 - r > 0.15 (the box top): I = 0.
  REQUIRE(h.object.Update(front).ok());
  HandPose open;
  open.palm = Eigen::Vector3f(0.0f, 0.0f, 0.30f);
  const Eigen::Vector3f y = Eigen::Vector3f::UnitY();
  AddFinger(open, {{-0.01f, 0.0f, 0.29f}, {-0.06f, -0.01f, 0.25f}, {-0.09f, -0.01f, 0.20f}}, 0.011f, y);
  AddFinger(open, {{-0.01f, 0.0f, 0.29f}, {-0.06f, 0.01f, 0.25f}, {-0.09f, 0.01f, 0.20f}}, 0.011f, y);
  AddFinger(open, {{0.01f, 0.0f, 0.29f}, {0.06f, 0.0f, 0.25f}, {0.09f, 0.0f, 0.20f}}, 0.011f, y);
  REQUIRE(h.hand.Update(open).ok());
  CHECK(h.hand.volume() > 0.0);
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == 0.0);
  // The same open hand lowered 0.1 m (its fingertips level with the box's upper part, the box
  // between them): the object is inside the open hand's volume, I > 0.
  REQUIRE(h.hand.Update(Moved(open, Eigen::Vector3f(0, 0, -0.1f))).ok());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() > 0.0);
}

TEST_CASE("H leaves out what is not the grasping hand: palm body, wrist, forearm") {
  Hulls h(100);
  HandPose pose = TopGrasp();
  REQUIRE(h.hand.Update(pose).ok());
  const double v = h.hand.volume();
  const std::size_t n = h.hand.points().size();
  // A forearm bone and a big wrist capsule below the palm (not on a finger).
  pose.segments.push_back(LinkSegment{Eigen::Vector3f(0, 0, 0.19f), Eigen::Vector3f(0, 0, 0.45f), false});
  PosedShape wrist = FingerCapsule(Eigen::Vector3f(0, 0, 0.2f), Eigen::Vector3f(0, 0, 0.4f), 0.035f, Eigen::Vector3f::UnitY());
  wrist.finger = false;
  pose.shapes.push_back(wrist);
  REQUIRE(h.hand.Update(pose).ok());
  CHECK(h.hand.points().size() == n);
  CHECK(h.hand.volume() == v);
  // Every board/hands-sized pose fits: kMaxShapes solids and kMaxJoints bones, all on fingers.
  HandPose full;
  full.palm = Eigen::Vector3f(0, 0, 1);
  for (std::size_t i = 0; i < kMaxTips; ++i) full.fingertips.push_back(Eigen::Vector3f(0.01f * i, 0.02f, 1.1f));
  for (std::size_t i = 0; i < kMaxJoints; ++i) {
    const float t = static_cast<float>(i);
    full.segments.push_back(LinkSegment{Eigen::Vector3f(0.001f * t, 0, 1), Eigen::Vector3f(0, 0.001f * t, 1.05f), true});
  }
  for (std::size_t i = 0; i < kMaxShapes; ++i) {
    const float t = static_cast<float>(i);
    full.shapes.push_back(FingerCapsule(Eigen::Vector3f(0.001f * t, 0, 1), Eigen::Vector3f(0.001f * t, 0.05f, 1.02f), 0.01f,
                                        Eigen::Vector3f::UnitZ()));
  }
  REQUIRE(h.hand.Update(full).ok());
  CHECK(h.hand.points().size() == HandHull::kMaxPoints);
  CHECK(h.hand.volume() > 0.0);
}

TEST_CASE("degenerate sets give zero volume, not an error; capacity is an error") {
  Hulls h(100);
  HandPose flat;  // palm and tips in one plane
  flat.palm = Eigen::Vector3f(0, 0, 1);
  for (int i = 0; i < 4; ++i) flat.fingertips.push_back(Eigen::Vector3f(0.05f * (i - 1.5f), 0.05f * (i % 2), 1));
  REQUIRE(h.hand.Update(flat).ok());
  CHECK(h.hand.degenerate());
  CHECK(h.hand.volume() == 0.0);
  std::vector<Point> two = Cube(Eigen::Vector3f(0, 0, 1), 0.1f, 0, 1);
  two.resize(2);
  REQUIRE(h.object.Update(two).ok());
  CHECK(h.object.degenerate());
  REQUIRE(h.inter.Update(h.hand, h.object).ok());
  CHECK(h.inter.volume() == 0.0);
  std::vector<Point> many = Cube(Eigen::Vector3f(0, 0, 1), 0.1f, 200, 2);
  CHECK(h.object.Update(many).code() == StatusCode::kResourceExhausted);
}

TEST_CASE("hull updates allocate nothing") {
  Hulls h(2000);
  std::vector<Point> cube = Cube(Eigen::Vector3f(0, 0, 1), 0.1f, 1500, 3);
  HandPose hand = Moved(TopGrasp(), Eigen::Vector3f(0, 0.01f, 0.9f));  // finger solids too
  REQUIRE(h.object.Update(cube).ok());
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope scope;
  for (int i = 0; i < 20; ++i) {
    REQUIRE(h.object.Update(cube).ok());
    REQUIRE(h.hand.Update(hand).ok());
    REQUIRE(h.inter.Update(h.hand, h.object).ok());
  }
  const auto n = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(n == 0);
}

}  // namespace
}  // namespace gw
