#include "grasp/fingertip_indentation.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <span>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"
#include "testing/fingertips.h"

namespace gw {
namespace {

using testing::Tips;

// The pipeline's composition (app/pipeline.cpp): the contact latch updated first, then the
// indentation with the latch as it was before that update.
struct Tracked {
  FingertipContact contact;
  FingertipIndentation indent;
  Status Configure(const FingertipContactConfig& c) {
    GW_RETURN_IF_ERROR(contact.Configure(c));
    return indent.Configure(c.indent_depth);
  }
  void Reset() {
    contact.Reset();
    indent.Reset();
  }
  void NoObject() {
    contact.NoObject();
    indent.NoObject();
  }
  void Update(const HandPose& pose, const ObjectHull& hull, std::span<const Point> pts, const Eigen::Vector3f& eye) {
    const bool latched = contact.touched();
    contact.Update(pose, hull);
    indent.Update(pose, contact, latched, pts, eye);
  }
  void Update(const HandPose& pose, const ObjectHull& hull, const Eigen::Vector3f& eye) { Update(pose, hull, {}, eye); }
  bool touching() const { return contact.touching(); }
  bool touched() const { return contact.touched(); }
  float gap(std::size_t t) const { return contact.gap(t); }
  float depth(std::size_t t) const { return indent.depth(t); }
  float indentation() const { return indent.indentation(); }
  bool indenting() const { return indent.indenting(); }
  const SurfaceMemory& memory(std::size_t t) const { return indent.memory(t); }
  const FingertipContactConfig& config() const { return contact.config(); }
};

// A 10 x 7 x 4 cm box at the origin whose +y face (seen from the camera at +y) is sampled on a
// 2 mm grid with a checkerboard of +1 / −1 mm depth noise that flips every frame (its mean
// surface over any two frames is y = h.y exactly; the hull's facets lie on the +1 mm points),
// plus the four back corners. The points do not change when a tip presses: the dent is hidden
// under the finger, as in the simulator's sponge. Update(c, pose, eye) feeds the next frame.
// `shift` moves the whole box by −shift along y (the object pushed away or slid out).
struct NoisyFace {
  const Eigen::Vector3f h{0.05f, 0.035f, 0.02f};
  std::array<std::vector<std::byte>, 2> mem;
  std::array<ObjectHull, 2> hull;
  std::array<std::vector<Point>, 2> pts;
  int frame = 0;
  explicit NoisyFace(float shift = 0.0f) {
    for (int parity = 0; parity < 2; ++parity) {
      auto add = [&](float x, float y, float z) {
        Point p;
        p.p = Eigen::Vector3f(x, y - shift, z);
        p.valid = 1;
        pts[parity].push_back(p);
      };
      for (int i = -25; i <= 25; ++i) {
        for (int k = -10; k <= 10; ++k) {
          add(0.002f * static_cast<float>(i),
              h.y() + (((i + k + parity) & 1) ? -0.001f : 0.001f), 0.002f * static_cast<float>(k));
        }
      }
      for (int i = 0; i < 4; ++i) add((i & 1) ? h.x() : -h.x(), -h.y(), (i & 2) ? h.z() : -h.z());
      testing::InitInArena(mem[parity], [&](Arena& a) { return hull[parity].Init(a, 2048); });
      REQUIRE(hull[parity].Update(pts[parity]).ok());
    }
  }
  void Update(Tracked& c, const HandPose& pose, const Eigen::Vector3f& eye) {
    const int k = frame++ & 1;
    c.Update(pose, hull[k], pts[k], eye);
  }
};

TEST_CASE("indentation: a tip past the surface remembered before contact reads the dent") {
  NoisyFace face;
  const Eigen::Vector3f eye(0.0f, 0.8f, 0.0f);
  Tracked c;
  FingertipContactConfig cfg;
  cfg.indent_depth = 0.002f;
  cfg.touch_frames = 2;
  REQUIRE(c.Configure(cfg).ok());
  const float r = 0.012f;
  // A tip over the face at (x, z) = (4, 2) mm whose sphere is `g` from the true (mean) surface.
  auto at = [&](float g) { return Tips({Eigen::Vector3f(0.004f, face.h.y() + r + g, 0.002f)}, r); };
  // Approach: 25, 20, 15, 10 mm off (remembered, not touching), then touching.
  for (float g : {0.025f, 0.02f, 0.015f, 0.01f}) {
    face.Update(c, at(g), eye);
    CHECK_FALSE(c.touched());
    CHECK(c.indentation() == 0.0f);
  }
  CHECK(c.memory(0).cells() > 100);
  // Inside the hull before the latch: nothing remembered is trusted yet (the tip may still be
  // approaching another part), no indentation.
  face.Update(c, at(-0.001f), eye);
  CHECK(c.touching());
  CHECK_FALSE(c.touched());
  CHECK(c.indentation() == 0.0f);
  face.Update(c, at(0.0f), eye);
  CHECK(c.touched());
  // From the latch the depth past the remembered mean surface: the checkerboard averages out
  // (the facet would read 1 mm more), with no temporal filter.
  for (float d : {0.001f, 0.0025f, 0.004f, 0.006f}) {
    face.Update(c, at(-d), eye);
    CHECK(c.depth(0) == doctest::Approx(d).epsilon(0.05).scale(0.0003));
    CHECK(c.indentation() == c.depth(0));
    CHECK(c.indenting() == (d > cfg.indent_depth));
    CHECK(c.gap(0) == doctest::Approx(-d - 0.001f).epsilon(1e-3));
  }
  // Back off the surface: 0 again at once.
  face.Update(c, at(0.002f), eye);
  CHECK(c.indentation() == 0.0f);
  CHECK_FALSE(c.indenting());
  // A tip that has left the object (gap > kNearSurface) says nothing, even past the memory's
  // plane elsewhere; a frame without an object reads 0.
  face.Update(c, at(kNearSurface + 0.002f), eye);
  CHECK(c.indentation() == 0.0f);
  // The object moved 3 cm away (it slid out of the hand): a tip 4 mm past where its surface
  // was is not on it now, and says nothing.
  NoisyFace gone(0.03f);
  gone.Update(c, at(-0.004f), eye);
  CHECK(c.gap(0) > kNearSurface);
  CHECK(c.indentation() == 0.0f);
  c.NoObject();
  CHECK(c.indentation() == 0.0f);
  // The memory is kept across NoObject, frozen after the latch, and forgotten by Reset.
  const std::size_t cells = c.memory(0).cells();
  face.Update(c, at(-0.004f), eye);
  CHECK(c.memory(0).cells() == cells);
  CHECK(c.depth(0) == doctest::Approx(0.004).epsilon(0.05).scale(0.0003));
  c.Reset();
  CHECK(c.memory(0).cells() == 0);
  face.Update(c, at(-0.004f), eye);
  CHECK(c.indentation() == 0.0f);
  // indent_depth 0: measured, never indenting.
  cfg.indent_depth = 0.0f;
  REQUIRE(c.Configure(cfg).ok());
  for (float g : {0.02f, 0.01f, 0.0f, 0.0f}) face.Update(c, at(g), eye);
  REQUIRE(c.touched());
  face.Update(c, at(-0.01f), eye);
  CHECK(c.indentation() == doctest::Approx(0.01).epsilon(0.05));
  CHECK_FALSE(c.indenting());
  FingertipContactConfig bad;
  bad.indent_depth = -0.001f;
  CHECK(c.Configure(bad).code() == StatusCode::kInvalidArgument);
  bad.indent_depth = 0.06f;
  CHECK(c.Configure(bad).code() == StatusCode::kInvalidArgument);
  CHECK(c.config().indent_depth == 0.0f);
  // The indentation's own check of the value, and the kept value after a refused one.
  CHECK(c.indent.Configure(-0.001f).code() == StatusCode::kInvalidArgument);
  CHECK(c.indent.Configure(0.06f).code() == StatusCode::kInvalidArgument);
  CHECK(c.indent.indent_depth() == 0.0f);
}

TEST_CASE("remembered gaps: the surface seen before contact tells a touch the hull cannot") {
  NoisyFace face;
  const Eigen::Vector3f eye(0.0f, 0.8f, 0.0f);
  Tracked c;
  REQUIRE(c.Configure(FingertipContactConfig{}).ok());
  const float r = 0.012f;
  auto at = [&](float g) { return Tips({Eigen::Vector3f(0.004f, face.h.y() + r + g, 0.002f)}, r); };
  std::array<float, 1> gaps{};
  // Nothing remembered yet: no reading.
  REQUIRE(c.indent.RememberedGaps(at(0.02f), c.contact, r, eye, gaps) == 1);
  CHECK(gaps[0] == FingertipContact::kNoGap);
  for (float g : {0.025f, 0.02f, 0.015f, 0.01f}) face.Update(c, at(g), eye);
  // The remembered surface is the face's mean (the ±1 mm checkerboard averages out): a tip
  // g from it reads g.
  for (float g : {0.006f, 0.002f, 0.0f}) {
    CAPTURE(g);
    REQUIRE(c.indent.RememberedGaps(at(g), c.contact, r, eye, gaps) == 1);
    CHECK(std::fabs(gaps[0] - g) < 0.0003f);
  }
  // A hull 8 mm inside the surface (the chord across a finger's hole on a curved wall) reads a
  // touching tip as 8 mm away; with the remembered gap the tip touches.
  NoisyFace inside(0.008f);
  FingertipContact plain, with_memory;
  REQUIRE(plain.Configure(FingertipContactConfig{}).ok());
  REQUIRE(with_memory.Configure(FingertipContactConfig{}).ok());
  const HandPose touching_pose = at(0.0f);
  REQUIRE(c.indent.RememberedGaps(touching_pose, c.contact, r, eye, gaps) == 1);
  plain.Update(touching_pose, inside.hull[0]);
  with_memory.Update(touching_pose, inside.hull[0], gaps);
  CHECK(plain.gap(0) > 0.006f);
  CHECK_FALSE(plain.touching());
  CHECK(with_memory.touching());
  // 5 mm off the remembered surface is not a touch either way.
  REQUIRE(c.indent.RememberedGaps(at(0.005f), c.contact, r, eye, gaps) == 1);
  with_memory.Update(at(0.005f), inside.hull[0], gaps);
  CHECK_FALSE(with_memory.touching());
}

TEST_CASE("indentation: where nothing was seen (the back face) or without points, nothing") {
  NoisyFace face;
  const Eigen::Vector3f eye(0.0f, 0.8f, 0.0f);
  const float r = 0.012f;
  Tracked c;
  REQUIRE(c.Configure(FingertipContactConfig{}).ok());
  // Tip 0 on the seen face, tip 1 (the thumb) behind the plate, where only the far corners are.
  auto pose = [&](float g0, float g1) {
    return Tips({Eigen::Vector3f(0.0f, face.h.y() + r + g0, 0.0f),
                 Eigen::Vector3f(0.0f, -face.h.y() - r - g1, 0.0f)},
                r);
  };
  for (float g : {0.02f, 0.01f, 0.0f, 0.0f}) face.Update(c, pose(g, g), eye);
  REQUIRE(c.touched());
  face.Update(c, pose(0.0f, -0.008f), eye);  // the thumb 8 mm into the hull
  CHECK(c.gap(1) < -0.007f);
  CHECK(c.depth(1) == 0.0f);
  const float touching = c.indentation();  // tip 0 on the mean surface: within the ±1 mm noise
  CHECK(touching < 0.001f);
  face.Update(c, pose(-0.003f, -0.008f), eye);
  CHECK(c.depth(1) == 0.0f);
  CHECK(c.indentation() - touching == doctest::Approx(0.003).epsilon(0.1));
  // The hull-only Update remembers nothing.
  Tracked bare;
  REQUIRE(bare.Configure(FingertipContactConfig{}).ok());
  for (float g : {0.02f, 0.01f, 0.0f, 0.0f, -0.005f}) bare.Update(pose(g, g), face.hull[0], eye);
  CHECK(bare.touched());
  CHECK(bare.memory(0).cells() == 0);
  CHECK(bare.indentation() == 0.0f);
}

TEST_CASE("indentation against a brute-force reference on random tips at a box's corner") {
  // The seen faces of a 6 cm cube (+x, +y, +z; eye at (1,1,1)) on a 1 mm grid with random
  // ±0.8 mm noise, remembered over 5 frames of fresh noise from tips approaching a corner;
  // after the latch the depth of random tips near the corner equals r − the reference's
  // surface distance (its 3 mm cells in a std::map, brute force, Eigen's eigen-solver).
  const float h = 0.03f, r = 0.012f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> noise(-0.0008f, 0.0008f);
  auto cloud = [&]() {
    std::vector<Point> pts;
    for (int axis = 0; axis < 3; ++axis) {
      for (int i = 0; i <= 60; ++i) {
        for (int j = 0; j <= 60; ++j) {
          Point p;
          p.p[axis] = h + noise(rng);
          p.p[(axis + 1) % 3] = -h + 0.001f * static_cast<float>(i);
          p.p[(axis + 2) % 3] = -h + 0.001f * static_cast<float>(j);
          p.valid = 1;
          pts.push_back(p);
        }
      }
    }
    Point back;
    back.p = Eigen::Vector3f(-h, -h, -h);
    back.valid = 1;
    pts.push_back(back);
    return pts;
  };
  const Eigen::Vector3f corner(h, h, h), eye(1.0f, 1.0f, 1.0f);
  const Eigen::Vector3f out = Eigen::Vector3f::Ones().normalized();
  Tracked c;
  FingertipContactConfig cfg;
  cfg.touch_frames = 1;
  REQUIRE(c.Configure(cfg).ok());
  std::map<std::array<int, 3>, std::pair<Eigen::Vector3d, int>> ref;
  std::vector<std::byte> mem;
  ObjectHull hull;
  testing::InitInArena(mem, [&](Arena& a) { return hull.Init(a, 12000); });
  std::vector<Point> last;
  for (int f = 0; f < 5; ++f) {
    last = cloud();
    REQUIRE(hull.Update(last).ok());
    // Approaching the corner along the diagonal, 25 .. 5 mm off; the last frame latches.
    const Eigen::Vector3f tip = corner + out * (r + 0.025f - 0.005f * static_cast<float>(f));
    c.Update(Tips({tip}, r), hull, last, eye);
    for (const Point& q : last) {  // every frame remembers (the latching one too)
      if ((q.p - tip).norm() > kRememberRadius) continue;
      std::array<int, 3> key;
      for (int a = 0; a < 3; ++a) key[a] = static_cast<int>(std::floor(q.p[a] / kSurfaceCellSize));
      auto [cell, added] = ref.try_emplace(key, Eigen::Vector3d::Zero(), 0);
      cell->second.first += q.p.cast<double>();
      ++cell->second.second;
    }
  }
  REQUIRE(c.touched());
  REQUIRE(c.memory(0).dropped() == 0);
  std::uniform_real_distribution<float> u(-0.012f, 0.004f);
  int pressing = 0, filled = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3f tip = corner + out * r + Eigen::Vector3f(u(rng), u(rng), u(rng));
    c.Update(Tips({tip}, r), hull, last, eye);
    // The reference's surface distance: the plane (Eigen's solver) of the cells within
    // kPlaneRadius of the nearest one, never less than the distance to that cell.
    std::vector<Eigen::Vector3d> means;
    std::vector<double> counts;
    for (const auto& [key, cell] : ref) {
      if (cell.second < kMinCellSamples) continue;
      means.push_back(cell.first / cell.second);
      counts.push_back(cell.second);
    }
    const Eigen::Vector3d pd = tip.cast<double>();
    std::size_t ni = 0;
    for (std::size_t k = 1; k < means.size(); ++k) {
      if ((means[k] - pd).norm() < (means[ni] - pd).norm()) ni = k;
    }
    std::vector<std::size_t> patch;  // sample-weighted, as the memory's plane
    double weight = 0.0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < means.size(); ++k) {
      if ((means[k] - means[ni]).norm() > kPlaneRadius) continue;
      patch.push_back(k);
      weight += counts[k];
      centroid += counts[k] * means[k];
    }
    REQUIRE(patch.size() >= static_cast<std::size_t>(kMinPlaneCells));
    centroid /= weight;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t k : patch) cov += counts[k] * (means[k] - centroid) * (means[k] - centroid).transpose();
    Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
    if (normal.dot(eye.cast<double>() - centroid) < 0.0) normal = -normal;
    const double plane = normal.dot(pd - centroid), nearest = (means[ni] - pd).norm();
    double best = std::max(plane, nearest);
    if (plane < nearest && plane > 0.0) {
      // Over a hole: the plane of the cells within kFillTolerance of the plane and kFillRadius
      // of the tip's foot on it, if they lie in all four quadrants around the foot (axes:
      // Eigen's unitOrthogonal of the normal, and normal × it).
      const Eigen::Vector3d foot = pd - plane * normal;
      const Eigen::Vector3d ax = normal.unitOrthogonal(), bx = normal.cross(ax);
      bool quadrant[4] = {false, false, false, false};
      double w_ring = 0.0;
      Eigen::Vector3d c_ring = Eigen::Vector3d::Zero();
      std::vector<std::size_t> ring;
      for (std::size_t k = 0; k < means.size(); ++k) {
        const Eigen::Vector3d q = means[k] - foot;
        const double off = normal.dot(q);
        if (std::fabs(off) > kFillTolerance || (q - off * normal).norm() > kFillRadius) continue;
        quadrant[(ax.dot(q) >= 0.0 ? 1 : 0) + (bx.dot(q) >= 0.0 ? 2 : 0)] = true;
        ring.push_back(k);
        w_ring += counts[k];
        c_ring += counts[k] * means[k];
      }
      if (quadrant[0] && quadrant[1] && quadrant[2] && quadrant[3] &&
          ring.size() >= static_cast<std::size_t>(kMinPlaneCells)) {
        c_ring /= w_ring;
        Eigen::Matrix3d cr = Eigen::Matrix3d::Zero();
        for (std::size_t k : ring) cr += counts[k] * (means[k] - c_ring) * (means[k] - c_ring).transpose();
        Eigen::Vector3d nr = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cr).eigenvectors().col(0);
        if (nr.dot(eye.cast<double>() - c_ring) < 0.0) nr = -nr;
        best = nr.dot(pd - c_ring);
        ++filled;
      }
    }
    const double want = best < r ? r - best : 0.0;
    if (c.gap(0) > kNearSurface) {
      CHECK(c.depth(0) == 0.0f);
      continue;
    }
    if (want > 0.0) ++pressing;
    CHECK(std::fabs(c.depth(0) - want) < 2e-6);  // float vs double sums
  }
  CHECK(pressing > 50);
  MESSAGE("tips over a filled hole: " << filled << " of 200");
}

TEST_CASE("indentation: steady-state Update allocates nothing") {
  NoisyFace face;
  const Eigen::Vector3f eye(0.0f, 0.8f, 0.0f);
  const float r = 0.012f;
  Tracked c;
  REQUIRE(c.Configure(FingertipContactConfig{}).ok());
  auto at = [&](float g) { return Tips({Eigen::Vector3f(0.0f, face.h.y() + r + g, 0.0f)}, r); };
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  for (float g : {0.02f, 0.01f, 0.0f, 0.0f, -0.004f}) face.Update(c, at(g), eye);
  c.NoObject();
  face.Update(c, at(-0.004f), eye);
  CHECK(s.allocations() == 0);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(c.indentation() == doctest::Approx(0.004).epsilon(0.1));
  CHECK(c.indenting());
}

}  // namespace
}  // namespace gw
