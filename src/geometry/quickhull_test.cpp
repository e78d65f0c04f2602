#include "geometry/quickhull.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"

namespace gw {
namespace {

using Pts = std::vector<Eigen::Vector3f>;

// A Quickhull with its own arena buffer (two-pass sizing, as the composition root does).
struct Hull {
  std::vector<std::byte> buf;
  Quickhull qh;
  explicit Hull(std::size_t cap) {
    testing::InitInArena(buf, [&](Arena& a) { return qh.Init(a, cap); });
  }
};

Pts RandomBall(std::mt19937& rng, std::size_t n, const Eigen::Vector3f& c, float r) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Pts pts;
  while (pts.size() < n) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    if (q.squaredNorm() <= 1.0f) pts.push_back(c + r * q);
  }
  return pts;
}

Pts RandomBox(std::mt19937& rng, std::size_t n, const Eigen::Vector3f& lo,
              const Eigen::Vector3f& hi) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Pts pts;
  for (std::size_t i = 0; i < n; ++i) {
    pts.push_back(lo + (hi - lo).cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng))));
  }
  return pts;
}

Pts FibonacciSphere(std::size_t n, double r) {
  Pts pts;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n);
    const double rad = std::sqrt(1.0 - z * z);
    const double phi = golden * static_cast<double>(i);
    pts.emplace_back(static_cast<float>(r * rad * std::cos(phi)),
                     static_cast<float>(r * rad * std::sin(phi)), static_cast<float>(r * z));
  }
  return pts;
}

Eigen::Vector3d D(const Eigen::Vector3f& v) { return v.cast<double>(); }

// Structural checks that hold for every correct triangulated hull.
void CheckInvariants(const Quickhull& qh, const Pts& pts) {
  const auto facets = qh.facets();
  const auto verts = qh.vertex_indices();
  REQUIRE(facets.size() >= 4);
  CHECK(qh.points().data() == pts.data());
  CHECK(qh.points().size() == pts.size());
  CHECK(qh.volume() > 0.0);
  double scale = 0.0;
  for (const auto& p : pts) scale = std::max(scale, D(p).cwiseAbs().maxCoeff());

  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::set<std::uint32_t> facet_verts;
  double vol6 = 0.0, area2 = 0.0;
  for (const HullFacet& f : facets) {
    const Eigen::Vector3d a = D(pts[f.v[0]]), b = D(pts[f.v[1]]), c = D(pts[f.v[2]]);
    CHECK(std::abs(f.normal.norm() - 1.0) < 1e-12);
    for (int e = 0; e < 3; ++e) {
      CHECK(std::abs(f.normal.dot(D(pts[f.v[e]])) + f.offset) < 1e-9 * (1.0 + scale));
      ++directed[{f.v[e], f.v[(e + 1) % 3]}];
      facet_verts.insert(f.v[e]);
    }
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    CHECK(cr.dot(f.normal) > 0.0);  // counter-clockwise seen from outside
    vol6 += a.dot(b.cross(c));
    area2 += cr.norm();
  }
  // Closed 2-manifold, consistently oriented: every directed edge once, its reverse present.
  bool manifold = true;
  for (const auto& [e, count] : directed) {
    if (count != 1 || directed.count({e.second, e.first}) != 1) manifold = false;
  }
  CHECK(manifold);
  const std::size_t edges = directed.size() / 2;
  // Euler characteristic of a sphere.
  CHECK(static_cast<long>(verts.size()) - static_cast<long>(edges) +
            static_cast<long>(facets.size()) ==
        2);
  CHECK(std::vector<std::uint32_t>(verts.begin(), verts.end()) ==
        std::vector<std::uint32_t>(facet_verts.begin(), facet_verts.end()));
  CHECK(qh.volume() == doctest::Approx(vol6 / 6.0).epsilon(1e-12));
  CHECK(qh.area() == doctest::Approx(area2 / 2.0).epsilon(1e-12));
  // Every input point inside or on the hull.
  std::size_t outside = 0;
  for (const auto& p : pts) outside += qh.Contains(D(p)) ? 0 : 1;
  CHECK(outside == 0);
}

// Independent O(n^4) hull for points in general position: a triple is a facet iff all other
// points lie strictly on one side of its plane (margin 1e-12 m; closer calls are reported). Returns
// sorted index triples and the volume.
struct Brute {
  std::set<std::array<std::uint32_t, 3>> facets;
  double volume = 0.0;
  bool general_position = true;
};

Brute BruteForceHull(const Pts& pts) {
  Brute out;
  const std::size_t n = pts.size();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : pts) centroid += D(p);
  centroid /= static_cast<double>(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = i + 1; j < n; ++j) {
      for (std::uint32_t k = j + 1; k < n; ++k) {
        const Eigen::Vector3d a = D(pts[i]), b = D(pts[j]), c = D(pts[k]);
        const Eigen::Vector3d nrm = (b - a).cross(c - a).normalized();
        int above = 0, below = 0, near = 0;
        for (std::uint32_t t = 0; t < n; ++t) {
          if (t == i || t == j || t == k) continue;
          const double d = nrm.dot(D(pts[t]) - a);
          if (d > 1e-12) ++above;
          if (d < -1e-12) ++below;
          if (std::abs(d) <= 1e-12) ++near;
        }
        if (above == 0 || below == 0) {
          // A fourth point (nearly) on a supporting plane: the facet set is not unique.
          if (near > 0) out.general_position = false;
          out.facets.insert({i, j, k});
          out.volume += std::abs((a - centroid).dot((b - centroid).cross(c - centroid))) / 6.0;
        }
      }
    }
  }
  return out;
}

std::set<std::array<std::uint32_t, 3>> SortedFacets(const Quickhull& qh) {
  std::set<std::array<std::uint32_t, 3>> s;
  for (const HullFacet& f : qh.facets()) {
    std::array<std::uint32_t, 3> t = {f.v[0], f.v[1], f.v[2]};
    std::sort(t.begin(), t.end());
    s.insert(t);
  }
  return s;
}

void CheckDegenerate(Hull& h, const Pts& pts, const char* word) {
  const Status s = h.qh.Compute(pts);
  CHECK(s.code() == StatusCode::kFailedPrecondition);
  CHECK_MESSAGE(std::strstr(s.message(), word) != nullptr, s.message());
  CHECK(h.qh.volume() == 0.0);
  CHECK(h.qh.area() == 0.0);
  CHECK(h.qh.facets().empty());
  CHECK(h.qh.vertex_indices().empty());
  CHECK(h.qh.points().size() == pts.size());
  CHECK_FALSE(h.qh.Contains(Eigen::Vector3d::Zero(), 1.0));
}

Pts CubeCorners(const Eigen::Vector3f& lo, float side) {
  Pts pts;
  for (int i = 0; i < 8; ++i) {
    pts.push_back(lo + side * Eigen::Vector3f(static_cast<float>(i & 1),
                                              static_cast<float>((i >> 1) & 1),
                                              static_cast<float>((i >> 2) & 1)));
  }
  return pts;
}

TEST_CASE("unit cube corners plus interior points: volume 1, area 6, 12 triangles") {
  std::mt19937 rng(1);
  Pts pts = CubeCorners(Eigen::Vector3f::Zero(), 1.0f);
  const Pts inner =
      RandomBox(rng, 200, Eigen::Vector3f::Constant(0.01f), Eigen::Vector3f::Constant(0.99f));
  // Interleave so the corners are not simply the first points.
  Pts mixed;
  for (std::size_t i = 0; i < inner.size(); ++i) {
    mixed.push_back(inner[i]);
    if (i % 25 == 0 && i / 25 < 8) mixed.push_back(pts[i / 25]);
  }
  Hull h(mixed.size());
  REQUIRE(h.qh.Compute(mixed).ok());
  CHECK(h.qh.volume() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(h.qh.area() == doctest::Approx(6.0).epsilon(1e-12));
  CHECK(h.qh.facets().size() == 12);  // coplanar triangles are not merged
  REQUIRE(h.qh.vertex_indices().size() == 8);
  for (std::uint32_t v : h.qh.vertex_indices()) {
    const Eigen::Vector3f p = mixed[v];
    CHECK(((p.array() == 0.0f) || (p.array() == 1.0f)).all());
  }
  CheckInvariants(h.qh, mixed);
  CHECK(h.qh.Contains(Eigen::Vector3d(0.5, 0.5, 0.5)));
  CHECK(h.qh.Contains(Eigen::Vector3d(1.0, 0.5, 0.5)));
  CHECK_FALSE(h.qh.Contains(Eigen::Vector3d(1.0 + 1e-9, 0.5, 0.5)));
  CHECK_FALSE(h.qh.Contains(Eigen::Vector3d(-0.1, -0.1, -0.1)));
  CHECK(h.qh.skipped_points() == 0);
}

TEST_CASE("random point sets match an O(n^4) brute-force hull") {
  std::mt19937 rng(42);
  Hull h(60);
  int compared = 0;
  for (std::size_t n = 10; n <= 60; n += 5) {
    for (int kind = 0; kind < 3; ++kind) {
      Pts pts;
      if (kind == 0)
        pts = RandomBox(rng, n, Eigen::Vector3f::Constant(-1.0f), Eigen::Vector3f::Constant(1.0f));
      if (kind == 1) pts = RandomBall(rng, n, Eigen::Vector3f::Zero(), 1.0f);
      // A small object far from the camera origin, as the pipeline produces.
      if (kind == 2) pts = RandomBall(rng, n, Eigen::Vector3f(0.12f, -0.05f, 0.85f), 0.04f);
      CAPTURE(n);
      CAPTURE(kind);
      const Brute bf = BruteForceHull(pts);
      REQUIRE(bf.general_position);
      REQUIRE(h.qh.Compute(pts).ok());
      CheckInvariants(h.qh, pts);
      CHECK(SortedFacets(h.qh) == bf.facets);
      CHECK(h.qh.volume() == doctest::Approx(bf.volume).epsilon(1e-9));
      ++compared;
    }
  }
  CHECK(compared == 33);
}

TEST_CASE("points on a sphere: all are vertices and the volume converges to 4/3 pi R^3") {
  const double r = 0.07;
  const double ball = 4.0 / 3.0 * M_PI * r * r * r;
  double prev_deficit = 1.0;
  for (std::size_t n : {20u, 100u, 500u, 2000u, 8000u}) {
    CAPTURE(n);
    const Pts pts = FibonacciSphere(n, r);
    Hull h(n);
    REQUIRE(h.qh.Compute(pts).ok());
    CheckInvariants(h.qh, pts);
    CHECK(h.qh.vertex_indices().size() == n);
    CHECK(h.qh.facets().size() == 2 * n - 4);
    // Inscribed: inside the ball, and containing the ball tangent to its nearest facet plane.
    double r_in = r;
    for (const HullFacet& f : h.qh.facets()) r_in = std::min(r_in, -f.offset);
    CHECK(h.qh.volume() <= ball * (1.0 + 1e-6));
    CHECK(h.qh.volume() >= 4.0 / 3.0 * M_PI * r_in * r_in * r_in);
    const double deficit = 1.0 - h.qh.volume() / ball;
    CHECK(deficit < prev_deficit);
    // Well-spread vertices: the relative volume deficit falls like 1/n (about 4.3/n here).
    CHECK(deficit < 6.0 / static_cast<double>(n));
    prev_deficit = deficit;
  }
}

TEST_CASE("random clouds of many points satisfy the invariants") {
  std::mt19937 rng(7);
  Hull h(5000);
  for (std::size_t n : {100u, 800u, 5000u}) {
    CAPTURE(n);
    const Pts ball = RandomBall(rng, n, Eigen::Vector3f(0.3f, 0.1f, 1.1f), 0.05f);
    REQUIRE(h.qh.Compute(ball).ok());
    CheckInvariants(h.qh, ball);
    CHECK(h.qh.volume() < 4.0 / 3.0 * M_PI * 0.05 * 0.05 * 0.05);
    const Pts box =
        RandomBox(rng, n, Eigen::Vector3f(-0.1f, -0.2f, 0.5f), Eigen::Vector3f(0.1f, 0.0f, 0.6f));
    REQUIRE(h.qh.Compute(box).ok());
    CheckInvariants(h.qh, box);
    CHECK(h.qh.volume() < 0.2 * 0.2 * 0.1 * (1.0 + 1e-6));
  }
}

TEST_CASE("many exactly coplanar and collinear points: lattice and points on cube faces") {
  SUBCASE("5x5x5 lattice") {
    Pts pts;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        for (int k = 0; k < 5; ++k) pts.emplace_back(0.25f * i, 0.25f * j, 0.25f * k);
    Hull h(pts.size());
    REQUIRE(h.qh.Compute(pts).ok());
    CheckInvariants(h.qh, pts);
    CHECK(h.qh.volume() == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(h.qh.area() == doctest::Approx(6.0).epsilon(1e-12));
  }
  SUBCASE("random points on the faces of a box, corners included") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Eigen::Vector3f lo(0.2f, -0.1f, 0.7f);
    const Eigen::Vector3f side(0.125f, 0.0625f, 0.25f);
    Pts pts = CubeCorners(Eigen::Vector3f::Zero(), 1.0f);
    for (auto& p : pts) p = lo + p.cwiseProduct(side);
    for (int i = 0; i < 3000; ++i) {
      Eigen::Vector3f q(u(rng), u(rng), u(rng));
      q[i % 3] = (i / 3) % 2 == 0 ? 0.0f : 1.0f;
      pts.push_back(lo + q.cwiseProduct(side));
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    Hull h(pts.size());
    REQUIRE(h.qh.Compute(pts).ok());
    CheckInvariants(h.qh, pts);
    // The float box: its far corner is lo + side rounded to float.
    const Eigen::Vector3d ext = (lo + side).cast<double>() - lo.cast<double>();
    const double v = ext.prod();
    const double a = 2.0 * (ext.x() * ext.y() + ext.y() * ext.z() + ext.x() * ext.z());
    CHECK(h.qh.volume() == doctest::Approx(v).epsilon(1e-9));
    CHECK(h.qh.area() == doctest::Approx(a).epsilon(1e-9));
  }
  SUBCASE("duplicated points of a random cloud") {
    std::mt19937 rng(4);
    Pts pts = RandomBall(rng, 40, Eigen::Vector3f::Zero(), 1.0f);
    const Brute bf = BruteForceHull(pts);
    REQUIRE(bf.general_position);
    const Pts once = pts;
    for (const auto& p : once) pts.push_back(p);
    for (const auto& p : once) pts.push_back(p);
    Hull h(pts.size());
    REQUIRE(h.qh.Compute(pts).ok());
    CheckInvariants(h.qh, pts);
    CHECK(h.qh.volume() == doctest::Approx(bf.volume).epsilon(1e-9));
  }
}

TEST_CASE("degenerate input gives volume 0 and a FailedPrecondition naming the degeneracy") {
  Hull h(64);
  CheckDegenerate(h, {}, "no points");
  CheckDegenerate(h, {Eigen::Vector3f(1, 2, 3)}, "fewer than 4");
  CheckDegenerate(h, {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(0, 0, 1)}, "fewer than 4");
  CheckDegenerate(h, {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, 1, 1)},
                  "fewer than 4");
  CheckDegenerate(h, Pts(10, Eigen::Vector3f(0.1f, 0.2f, 0.9f)), "coincide");
  Pts line;
  for (int i = 0; i < 10; ++i)
    line.push_back(Eigen::Vector3f(0.1f, 0.2f, 0.9f) + 0.01f * i * Eigen::Vector3f(1, 2, -1));
  CheckDegenerate(h, line, "collinear");
  Pts square = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0.5f, 0.5f, 1}, {0.25f, 0.5f, 1}};
  CheckDegenerate(h, square, "coplanar");
  Pts tilted;  // a coplanar set in a general plane (its floats are only approximately coplanar)
  const Eigen::Vector3d e1 = Eigen::Vector3d(1, 2, 3).normalized();
  const Eigen::Vector3d e2 = e1.cross(Eigen::Vector3d(0, 0, 1)).normalized();
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d q =
        Eigen::Vector3d(0.1, 0.2, 0.8) + 0.1 * std::cos(i) * e1 + 0.1 * std::sin(3 * i) * e2;
    tilted.push_back(q.cast<float>());
  }
  CheckDegenerate(h, tilted, "coplanar");
  // Nearly coplanar: one point a float step above the plane z = 1, or 1e-12 above z = 0.
  Pts nearly = square;
  nearly[4].z() = std::nextafter(1.0f, 2.0f);
  CheckDegenerate(h, nearly, "coplanar");
  for (auto& p : nearly) p.z() = 0.0f;
  nearly[5].z() = 1e-12f;
  CheckDegenerate(h, nearly, "coplanar");
  // The same shape lifted clearly is a valid pyramid: volume = base * height / 3.
  Pts pyramid = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 1e-3f}};
  REQUIRE(h.qh.Compute(pyramid).ok());
  CHECK(h.qh.volume() == doctest::Approx(1e-3 / 3.0).epsilon(1e-6));
  CheckInvariants(h.qh, pyramid);
  // A later degenerate call clears the previous hull.
  CheckDegenerate(h, square, "coplanar");
}

TEST_CASE("non-finite input, capacity and initialisation errors") {
  Hull h(8);
  Pts pts = CubeCorners(Eigen::Vector3f::Zero(), 1.0f);
  REQUIRE(h.qh.Compute(pts).ok());
  pts[3].y() = std::numeric_limits<float>::quiet_NaN();
  Status s = h.qh.Compute(pts);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::strstr(s.message(), "point 3") != nullptr);
  CHECK(h.qh.volume() == 0.0);
  CHECK(h.qh.facets().empty());
  pts[3].y() = std::numeric_limits<float>::infinity();
  CHECK(h.qh.Compute(pts).code() == StatusCode::kInvalidArgument);

  pts = CubeCorners(Eigen::Vector3f::Zero(), 1.0f);
  pts.push_back(Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  s = h.qh.Compute(pts);  // 9 > 8
  CHECK(s.code() == StatusCode::kResourceExhausted);
  CHECK(std::strstr(s.message(), "capacity") != nullptr);
  CHECK(h.qh.volume() == 0.0);
  CHECK(h.qh.points().empty());
  pts.pop_back();
  REQUIRE(h.qh.Compute(pts).ok());  // exactly at capacity
  CHECK(h.qh.volume() == doctest::Approx(1.0));
  CHECK(h.qh.max_facets() == 16);

  Quickhull uninit;
  CHECK(uninit.Compute(pts).code() == StatusCode::kFailedPrecondition);
  Quickhull sized_only;
  Arena sizing;
  REQUIRE(sized_only.Init(sizing, 8).ok());
  CHECK(sizing.used() >= 8 * Quickhull::BytesPerPoint());
  CHECK(sized_only.Compute(pts).code() == StatusCode::kFailedPrecondition);

  std::vector<std::byte> small(100);
  Arena tiny(small);
  Quickhull q;
  CHECK(q.Init(tiny, 8).code() == StatusCode::kResourceExhausted);
  Arena sizing2;
  CHECK(q.Init(sizing2, Quickhull::kMaxCapacity + 1).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("a reused Quickhull gives exactly the result of a fresh one") {
  std::mt19937 rng(21);
  const Pts big = RandomBall(rng, 3000, Eigen::Vector3f(0.0f, 0.1f, 0.7f), 0.1f);
  const Pts small = RandomBox(rng, 50, Eigen::Vector3f(-0.01f, -0.01f, 0.5f),
                              Eigen::Vector3f(0.01f, 0.02f, 0.52f));
  Hull reused(3000);
  REQUIRE(reused.qh.Compute(big).ok());
  CHECK(reused.qh.Compute(Pts(3, Eigen::Vector3f::Zero())).code() ==
        StatusCode::kFailedPrecondition);
  REQUIRE(reused.qh.Compute(small).ok());
  Hull fresh(50);
  REQUIRE(fresh.qh.Compute(small).ok());
  CHECK(SortedFacets(reused.qh) == SortedFacets(fresh.qh));
  CHECK(reused.qh.volume() == fresh.qh.volume());
  CHECK(reused.qh.area() == fresh.qh.area());
  CheckInvariants(reused.qh, small);
}

TEST_CASE("steady-state Compute makes no allocation") {
  std::mt19937 rng(11);
  const Pts a = RandomBall(rng, 800, Eigen::Vector3f(0.0f, 0.0f, 0.9f), 0.06f);
  const Pts b = FibonacciSphere(800, 0.05);
  Hull h(800);
  REQUIRE(h.qh.Compute(a).ok());
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope scope;
  const bool ok_a = h.qh.Compute(a).ok();
  const double va = h.qh.volume();
  const bool ok_b = h.qh.Compute(b).ok();
  const bool inside = h.qh.Contains(Eigen::Vector3d::Zero());
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(allocations == 0);
  CHECK(ok_a);
  CHECK(ok_b);
  CHECK(va > 0.0);
  CHECK(inside);
}

}  // namespace
}  // namespace gw
