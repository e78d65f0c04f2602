#include "grasp/object_hull.h"

#include <doctest/doctest.h>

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
  HandPose hand = OctaHand(Eigen::Vector3f(0, 0, 1), 0.04f);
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
