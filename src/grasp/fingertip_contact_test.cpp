#include "grasp/fingertip_contact.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"
#include "testing/fingertips.h"

namespace gw {
namespace {

struct Box {
  std::vector<std::byte> mem;
  ObjectHull hull;
  std::vector<Point> pts;
  // Corners of an axis-aligned box of half extents h at the origin plus random interior points.
  explicit Box(const Eigen::Vector3f& h) {
    testing::InitInArena(mem, [&](Arena& a) { return hull.Init(a, 64); });
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 8; ++i) {
      Point p;
      p.p = Eigen::Vector3f((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
      p.valid = 1;
      pts.push_back(p);
    }
    for (int i = 0; i < 30; ++i) {
      Point p;
      p.p = Eigen::Vector3f(u(rng) * h.x(), u(rng) * h.y(), u(rng) * h.z());
      p.valid = 1;
      pts.push_back(p);
    }
    REQUIRE(hull.Update(pts).ok());
    REQUIRE(!hull.degenerate());
  }
};

using testing::Tips;

// Euclidean distance from p to the solid axis-aligned box (0 inside): the analytic truth.
float BoxDistance(const Eigen::Vector3f& p, const Eigen::Vector3f& h) {
  return (p.cwiseAbs() - h).cwiseMax(0.0f).norm();
}

TEST_CASE("gaps to a box hull: the facet distance minus the tip sphere's radius") {
  const Eigen::Vector3f h(0.05f, 0.035f, 0.02f);
  Box box(h);
  FingertipContact c;
  REQUIRE(c.Configure(FingertipContactConfig{}).ok());
  // Tip 0 faces the +x face 2 cm away, tip 1 is 3 mm above the top face, tip 2 presses 4 mm in.
  const HandPose pose = Tips({Eigen::Vector3f(0.05f + 0.012f + 0.02f, 0.0f, 0.0f),
                              Eigen::Vector3f(0.01f, -0.01f, 0.02f + 0.012f + 0.003f),
                              Eigen::Vector3f(-0.02f, 0.035f + 0.012f - 0.004f, 0.0f)},
                             0.012f);
  c.Update(pose, box.hull);
  REQUIRE(c.tips() == 3);
  CHECK(c.gap(0) == doctest::Approx(0.02).epsilon(1e-4));
  CHECK(c.gap(1) == doctest::Approx(0.003).epsilon(1e-3));
  CHECK(c.gap(2) == doctest::Approx(-0.004).epsilon(1e-3));
  CHECK(c.nearest_tip() == 2);
  CHECK(c.min_gap() == doctest::Approx(-0.004).epsilon(1e-3));
  CHECK(c.touching());
  CHECK(c.gap(7) == FingertipContact::kNoGap);
}

TEST_CASE("facing a face, the gap is the Euclidean distance; off an edge it is a lower bound") {
  const Eigen::Vector3f h(0.04f, 0.04f, 0.04f);
  Box box(h);
  FingertipContact c;
  REQUIRE(c.Configure(FingertipContactConfig{}).ok());
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  int facing = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3f p(u(rng), u(rng), u(rng));
    c.Update(Tips({p}, 0.01f), box.hull);
    const float truth = BoxDistance(p, h);
    if (truth == 0.0f) {
      // Inside: minus the depth below the nearest face.
      const float depth = (h - p.cwiseAbs()).minCoeff();
      CHECK(c.gap(0) == doctest::Approx(-depth - 0.01f).epsilon(1e-3));
      continue;
    }
    const int outside_axes = (p.cwiseAbs().array() > h.array()).count();
    if (outside_axes == 1) {
      ++facing;
      CHECK(c.gap(0) == doctest::Approx(truth - 0.01f).epsilon(1e-3));
    } else {
      CHECK(c.gap(0) <= truth - 0.01f + 1e-5f);
      CHECK(c.gap(0) >= truth / std::sqrt(3.0f) - 0.01f - 1e-5f);
    }
  }
  CHECK(facing > 50);
}

TEST_CASE("touching follows touch_gap; no hull or no sphere") {
  const Eigen::Vector3f h(0.05f, 0.05f, 0.05f);
  Box box(h);
  FingertipContact c;
  FingertipContactConfig cfg;
  cfg.touch_gap = 0.004f;
  cfg.fallback_radius = 0.02f;
  REQUIRE(c.Configure(cfg).ok());
  c.Update(Tips({Eigen::Vector3f(0.05f + 0.012f + 0.0045f, 0.0f, 0.0f)}, 0.012f), box.hull);
  CHECK_FALSE(c.touching());
  c.Update(Tips({Eigen::Vector3f(0.05f + 0.012f + 0.0035f, 0.0f, 0.0f)}, 0.012f), box.hull);
  CHECK(c.touching());
  // No tip sphere in the model: the fallback radius.
  c.Update(Tips({Eigen::Vector3f(0.05f + 0.03f, 0.0f, 0.0f)}, 0.0f), box.hull);
  CHECK(c.gap(0) == doctest::Approx(0.01).epsilon(1e-3));
  // A degenerate hull (flat points) never touches.
  std::vector<std::byte> mem;
  ObjectHull flat;
  testing::InitInArena(mem, [&](Arena& a) { return flat.Init(a, 16); });
  std::vector<Point> pts(4);
  pts[0].p = {0, 0, 0};
  pts[1].p = {0.1f, 0, 0};
  pts[2].p = {0, 0.1f, 0};
  pts[3].p = {0.1f, 0.1f, 0};
  REQUIRE(flat.Update(pts).ok());
  REQUIRE(flat.degenerate());
  c.Update(Tips({Eigen::Vector3f(0.05f, 0.05f, 0.0f)}, 0.012f), flat);
  CHECK_FALSE(c.touching());
  CHECK(c.min_gap() == FingertipContact::kNoGap);
  CHECK(c.nearest_tip() == -1);
  FingertipContactConfig bad;
  bad.touch_gap = 0.2f;
  CHECK(c.Configure(bad).code() == StatusCode::kInvalidArgument);
  CHECK(c.config().touch_gap == 0.004f);
}

TEST_CASE("touched() latches after touch_frames consecutive touching frames, until Reset") {
  const Eigen::Vector3f h(0.05f, 0.05f, 0.05f);
  Box box(h);
  FingertipContact c;
  FingertipContactConfig cfg;
  cfg.touch_frames = 3;
  REQUIRE(c.Configure(cfg).ok());
  const HandPose near = Tips({Eigen::Vector3f(0.05f + 0.012f + 0.001f, 0.0f, 0.0f)}, 0.012f);
  const HandPose far = Tips({Eigen::Vector3f(0.05f + 0.012f + 0.02f, 0.0f, 0.0f)}, 0.012f);
  // touching: 1 1 0 1 1 1 0 -> latched on the 6th frame and kept.
  const bool seq[] = {true, true, false, true, true, true, false};
  const bool want[] = {false, false, false, false, false, true, true};
  for (int i = 0; i < 7; ++i) {
    c.Update(seq[i] ? near : far, box.hull);
    CHECK(c.touching() == seq[i]);
    CHECK(c.touched() == want[i]);
  }
  c.Reset();
  CHECK_FALSE(c.touched());
}

// The surface of an axis-aligned cube of half extent h at the origin on a 2 mm grid, without
// the points the hand filter marks (within r + margin of the tip centre).
struct HoledCube {
  std::vector<std::byte> mem;
  ObjectHull hull;
  std::vector<Point> pts;
  HoledCube(float h, const Eigen::Vector3f& tip, float hole) {
    const int n = static_cast<int>(std::lround(2.0f * h / 0.002f));
    for (int axis = 0; axis < 3; ++axis) {
      for (float sign : {-1.0f, 1.0f}) {
        for (int i = 0; i <= n; ++i) {
          for (int j = 0; j <= n; ++j) {
            Eigen::Vector3f q;
            q[axis] = sign * h;
            q[(axis + 1) % 3] = -h + 0.002f * static_cast<float>(i);
            q[(axis + 2) % 3] = -h + 0.002f * static_cast<float>(j);
            if ((q - tip).norm() <= hole) continue;
            Point p;
            p.p = q;
            p.valid = 1;
            pts.push_back(p);
          }
        }
      }
    }
    testing::InitInArena(mem, [&](Arena& a) { return hull.Init(a, pts.size()); });
    REQUIRE(hull.Update(pts).ok());
    REQUIRE(!hull.degenerate());
  }
};

TEST_CASE("hand margin: facets on the rim of the hole the hand filter cut do not count") {
  // A 12 mm fingertip 1 mm off the +x face of a 8 cm cube, 4 mm from its +z and -y edges;
  // the hand filter (margin 8 mm) removed every point within 20 mm of the tip centre, so the
  // hull bevels the cube's corner there (the rest of an edge spans a hole in its middle; at a
  // corner, or where the face beyond a silhouette is not seen, nothing does) and the bevel
  // reads the gap several mm too large. The planes of the other facets (the +x face beyond
  // the hole) give the true 1 mm.
  const float h = 0.04f, r = 0.012f, margin = 0.008f, g = 0.001f;
  const Eigen::Vector3f tip(h + r + g, -h + 0.004f, h - 0.004f);
  HoledCube cube(h, tip, r + margin);
  const HandPose pose = Tips({tip}, r);
  FingertipContact plain, holed;
  REQUIRE(plain.Configure(FingertipContactConfig{}).ok());
  REQUIRE(holed.Configure(FingertipContactConfig{}, margin).ok());
  plain.Update(pose, cube.hull);
  holed.Update(pose, cube.hull);
  MESSAGE("gap without / with the hand margin: " << plain.gap(0) << " / " << holed.gap(0));
  CHECK(plain.gap(0) > g + 0.002f);  // the bevel (3.5 mm)
  CHECK_FALSE(plain.touching());
  CHECK(holed.gap(0) == doctest::Approx(g).epsilon(0.05));
  CHECK(holed.touching());
  // In the middle of the face the rim facets are coplanar with it: the same gap either way.
  const Eigen::Vector3f mid(h + r + g, 0.0f, 0.0f);
  HoledCube flat(h, mid, r + margin);
  const HandPose pose_mid = Tips({mid}, r);
  plain.Update(pose_mid, flat.hull);
  holed.Update(pose_mid, flat.hull);
  CHECK(plain.gap(0) == doctest::Approx(g).epsilon(0.05));
  CHECK(holed.gap(0) == doctest::Approx(g).epsilon(0.05));
  // Far from the object no facet is on the tip's rim: the gap is the plain one.
  const HandPose far = Tips({Eigen::Vector3f(h + r + 0.03f, -h + 0.004f, h - 0.004f)}, r);
  plain.Update(far, cube.hull);
  holed.Update(far, cube.hull);
  CHECK(holed.gap(0) == plain.gap(0));
  // Steady state allocates nothing.
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  for (int i = 0; i < 5; ++i) holed.Update(pose, cube.hull);
  CHECK(s.allocations() == 0);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(holed.Configure(FingertipContactConfig{}, -0.001f).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("steady-state Update allocates nothing") {
  Box box(Eigen::Vector3f(0.05f, 0.05f, 0.05f));
  FingertipContact c;
  REQUIRE(c.Configure(FingertipContactConfig{}).ok());
  const HandPose pose = Tips({Eigen::Vector3f(0.1f, 0, 0), Eigen::Vector3f(0, 0.1f, 0)}, 0.012f);
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  for (int i = 0; i < 10; ++i) c.Update(pose, box.hull);
  CHECK(s.allocations() == 0);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(c.min_gap() == doctest::Approx(0.1 - 0.05 - 0.012).epsilon(1e-4));
}

}  // namespace
}  // namespace gw
