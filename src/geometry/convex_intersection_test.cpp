#include "geometry/convex_intersection.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"
#include "geometry/quickhull.h"

namespace gw {
namespace {

using Pts = std::vector<Eigen::Vector3f>;

// Owns arena memory for a Quickhull / ConvexIntersection (two-pass sizing).
struct Hull {
  std::vector<std::byte> buf;
  Quickhull qh;
  Pts pts;
  explicit Hull(Pts p, std::size_t cap = 0) : pts(std::move(p)) {
    if (cap == 0) cap = pts.size();
    testing::InitInArena(buf, [&](Arena& a) { return qh.Init(a, cap); });
    const Status s = qh.Compute(pts);
    (void)s;  // degenerate sets are tested on purpose
  }
};

struct Inter {
  std::vector<std::byte> buf;
  ConvexIntersection ci;
  Inter(std::size_t ca, std::size_t cb) {
    testing::InitInArena(buf, [&](Arena& a) { return ci.Init(a, ca, cb); });
  }
  double operator()(const Quickhull& a, const Quickhull& b) {
    const Result<double> r = ci.Volume(a, b);
    REQUIRE_MESSAGE(r.ok(), r.status().message());
    return *r;
  }
};

Pts Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& side) {
  Pts pts;
  for (int i = 0; i < 8; ++i) {
    pts.push_back(lo + Eigen::Vector3f(static_cast<float>(i & 1), static_cast<float>((i >> 1) & 1),
                                       static_cast<float>((i >> 2) & 1))
                           .cwiseProduct(side));
  }
  return pts;
}
Pts Cube(const Eigen::Vector3f& lo, float side = 1.0f) {
  return Box(lo, Eigen::Vector3f::Constant(side));
}

Pts RandomBall(std::mt19937& rng, std::size_t n, const Eigen::Vector3f& c, float r) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Pts pts;
  while (pts.size() < n) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    if (q.squaredNorm() <= 1.0f) pts.push_back(c + r * q);
  }
  return pts;
}

// Independent reference (the vertex-enumeration method): the vertices of A∩B are the vertices
// of each hull inside the other and the points where an edge of one crosses the boundary of the
// other (segment clipped by the half-spaces, Cyrus-Beck). Volume = volume of their hull. The
// candidates are handed to Quickhull as floats relative to `origin`, which moves each vertex by
// up to delta = sqrt(3) * 2^-24 * R (R: the largest |candidate - origin|; half an ulp per
// coordinate). Moving the vertices of a convex polytope by <= delta changes its volume by at most
// delta * (surface area) to first order (the hull stays between the inward and outward offsets
// of the boundary by delta), so the reference is good to `tolerance` = 2 * delta * area: the
// factor 2 covers the second-order term and the double-precision clipping, whose errors are
// ~1e-16 relative. This scales with the sliver: a thin intersection of small volume has a large
// area per volume, and a tolerance relative to the volume alone would be too tight there.
struct Reference {
  double volume = 0.0;
  double tolerance = 0.0;
};

void ClipSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Quickhull& h,
                 const Eigen::Vector3d& origin, std::vector<Eigen::Vector3f>& out) {
  double t0 = 0.0, t1 = 1.0;
  for (const HullFacet& f : h.facets()) {
    const double dp = f.normal.dot(p) + f.offset;
    const double dq = f.normal.dot(q) + f.offset;
    if (dp > 0 && dq > 0) return;
    if (dp > 0) t0 = std::max(t0, dp / (dp - dq));
    if (dq > 0) t1 = std::min(t1, dp / (dp - dq));
  }
  if (t0 > t1) return;
  out.push_back((p + t0 * (q - p) - origin).cast<float>());
  out.push_back((p + t1 * (q - p) - origin).cast<float>());
}

Reference ReferenceVolume(const Quickhull& a, const Quickhull& b) {
  if (a.facets().empty() || b.facets().empty()) return {};
  std::vector<Eigen::Vector3f> cand;
  const Eigen::Vector3d origin = a.points()[a.vertex_indices()[0]].cast<double>();
  for (int side = 0; side < 2; ++side) {
    const Quickhull& x = side == 0 ? a : b;
    const Quickhull& y = side == 0 ? b : a;
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const HullFacet& f : x.facets()) {
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t u = f.v[e], v = f.v[(e + 1) % 3];
        edges.insert({std::min(u, v), std::max(u, v)});
      }
    }
    for (const auto& [u, v] : edges) {
      ClipSegment(x.points()[u].cast<double>(), x.points()[v].cast<double>(), y, origin, cand);
    }
  }
  if (cand.size() < 4) return {};
  Quickhull qh;
  std::vector<std::byte> buf(cand.size() * Quickhull::BytesPerPoint() + 4096);
  Arena arena(buf);
  REQUIRE(qh.Init(arena, cand.size()).ok());
  if (!qh.Compute(cand).ok()) return {};
  double extent = 0.0;
  for (const Eigen::Vector3f& c : cand) extent = std::max(extent, c.cast<double>().norm());
  const double delta = std::sqrt(3.0) * std::ldexp(1.0, -24) * extent;
  return {qh.volume(), 2.0 * delta * qh.area()};
}

TEST_CASE("axis-aligned cubes: overlaps, shared faces, touching, disjoint, nested, identical") {
  Inter inter(64, 64);
  const Hull unit(Cube(Eigen::Vector3f::Zero()));
  REQUIRE(unit.qh.volume() == doctest::Approx(1.0));
  SUBCASE("offset 0.5 on x (four coplanar face pairs)") {
    const Hull b(Cube(Eigen::Vector3f(0.5f, 0, 0)));
    CHECK(inter(unit.qh, b.qh) == doctest::Approx(0.5).epsilon(1e-12));
    CHECK(inter(b.qh, unit.qh) == doctest::Approx(0.5).epsilon(1e-12));
  }
  SUBCASE("box sharing two face planes with the cube, result below both volumes") {
    // The result is not clamped by min(vol A, vol B), so double counting would show.
    const Hull b(Box(Eigen::Vector3f(0.5f, 0, 0), Eigen::Vector3f(1.0f, 0.5f, 2.0f)));
    CHECK(inter(unit.qh, b.qh) == doctest::Approx(0.25).epsilon(1e-12));
    CHECK(inter(b.qh, unit.qh) == doctest::Approx(0.25).epsilon(1e-12));
  }
  SUBCASE("offset (0.5, 0.5, 0.5)") {
    const Hull b(Cube(Eigen::Vector3f(0.5f, 0.5f, 0.5f)));
    CHECK(inter(unit.qh, b.qh) == doctest::Approx(0.125).epsilon(1e-12));
    CHECK(inter(b.qh, unit.qh) == doctest::Approx(0.125).epsilon(1e-12));
  }
  SUBCASE("offset (0.25, -0.5, 0.75)") {
    const Hull b(Cube(Eigen::Vector3f(0.25f, -0.5f, 0.75f)));
    CHECK(inter(unit.qh, b.qh) == doctest::Approx(0.75 * 0.5 * 0.25).epsilon(1e-12));
  }
  SUBCASE("disjoint and touching give 0") {
    const Hull far(Cube(Eigen::Vector3f(3, 0, 0)));
    const Hull face(Cube(Eigen::Vector3f(1, 0, 0)));
    const Hull face_shifted(Cube(Eigen::Vector3f(1, 0.3f, -0.2f)));
    const Hull edge(Cube(Eigen::Vector3f(1, 1, 0)));
    const Hull corner(Cube(Eigen::Vector3f(1, 1, 1)));
    for (const Hull* h : {&far, &face, &face_shifted, &edge, &corner}) {
      CHECK(std::abs(inter(unit.qh, h->qh)) <= 1e-12);
      CHECK(std::abs(inter(h->qh, unit.qh)) <= 1e-12);
    }
    // Separated only along a diagonal plane, bounding boxes overlapping.
    const Hull tet_a(Pts{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    const Hull tet_b(Pts{{1, 1, 1}, {0.6f, 0.6f, 0.6f}, {1, 1, 0.2f}, {0.2f, 1, 1}, {1, 0.2f, 1}});
    CHECK(inter(tet_a.qh, tet_b.qh) == 0.0);
  }
  SUBCASE("nested: the inner volume") {
    const Hull inner(Box(Eigen::Vector3f(0.2f, 0.3f, 0.1f), Eigen::Vector3f(0.5f, 0.25f, 0.75f)));
    const double v = inner.qh.volume();
    CHECK(v == doctest::Approx(0.5 * 0.25 * 0.75).epsilon(1e-6));
    CHECK(inter(unit.qh, inner.qh) == doctest::Approx(v).epsilon(1e-12));
    CHECK(inter(inner.qh, unit.qh) == doctest::Approx(v).epsilon(1e-12));
    // Inner box sharing three faces with the outer one.
    const Hull corner_box(Box(Eigen::Vector3f::Zero(), Eigen::Vector3f(0.5f, 0.25f, 0.75f)));
    CHECK(inter(unit.qh, corner_box.qh) == doctest::Approx(0.5 * 0.25 * 0.75).epsilon(1e-12));
    CHECK(inter(corner_box.qh, unit.qh) == doctest::Approx(0.5 * 0.25 * 0.75).epsilon(1e-12));
  }
  SUBCASE("identical hulls: their volume") {
    const Hull same(Cube(Eigen::Vector3f::Zero()));
    CHECK(inter(unit.qh, same.qh) == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(inter(unit.qh, unit.qh) == doctest::Approx(1.0).epsilon(1e-12));
    std::mt19937 rng(5);
    const Hull blob(RandomBall(rng, 50, Eigen::Vector3f(0.1f, 0.2f, 0.9f), 0.05f));
    CHECK(inter(blob.qh, blob.qh) == doctest::Approx(blob.qh.volume()).epsilon(1e-12));
  }
  SUBCASE("tetrahedron inside the cube, then poking out") {
    const Hull tet(
        Pts{{0.1f, 0.1f, 0.1f}, {0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}, {0.1f, 0.1f, 0.9f}});
    const double v = 0.8 * 0.8 * 0.8 / 6.0;
    CHECK(inter(unit.qh, tet.qh) == doctest::Approx(v).epsilon(1e-6));
    CHECK(inter(tet.qh, unit.qh) == doctest::Approx(tet.qh.volume()).epsilon(1e-12));
    // Corner tetrahedron x,y,z >= 0.5, x+y+z <= 2.5 cut by the cube's faces x,y,z <= 1:
    // the simplex of edge 1 at (0.5,0.5,0.5) minus three corner simplices of edge 0.5.
    const Hull poke(
        Pts{{0.5f, 0.5f, 0.5f}, {1.5f, 0.5f, 0.5f}, {0.5f, 1.5f, 0.5f}, {0.5f, 0.5f, 1.5f}});
    const double want = 1.0 / 6.0 - 3.0 * (0.125 / 6.0);
    CHECK(inter(unit.qh, poke.qh) == doctest::Approx(want).epsilon(1e-12));
    CHECK(inter(poke.qh, unit.qh) == doctest::Approx(want).epsilon(1e-12));
  }
}

TEST_CASE("random convex sets agree with the vertex-enumeration reference and Monte-Carlo") {
  std::mt19937 rng(2016);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Inter inter(400, 400);
  int nonzero = 0, mc_runs = 0;
  for (int trial = 0; trial < 12; ++trial) {
    CAPTURE(trial);
    const std::size_t na = 6 + 30 * static_cast<std::size_t>(trial % 4);
    const std::size_t nb = 400 - 25 * static_cast<std::size_t>(trial);
    const Eigen::Vector3f ca(0.0f, 0.0f, 0.8f);
    const Eigen::Vector3f cb = ca + Eigen::Vector3f(0.02f * static_cast<float>(trial % 5) - 0.04f,
                                                    0.015f * static_cast<float>(trial % 3), -0.01f);
    const Hull a(RandomBall(rng, na, ca, 0.05f), 400);
    const Hull b(RandomBall(rng, nb, cb, 0.04f), 400);
    REQUIRE(a.qh.facets().size() > 0);
    REQUIRE(b.qh.facets().size() > 0);
    const double v_ab = inter(a.qh, b.qh);
    const double v_ba = inter(b.qh, a.qh);
    const Reference ref = ReferenceVolume(a.qh, b.qh);
    CAPTURE(ref.volume);
    CAPTURE(ref.tolerance);
    CHECK(std::abs(v_ab - ref.volume) <= ref.tolerance);
    CHECK(v_ab == doctest::Approx(v_ba).epsilon(1e-12).scale(1e-18));  // symmetric
    CHECK(v_ab <= std::min(a.qh.volume(), b.qh.volume()));
    nonzero += v_ab > 0 ? 1 : 0;

    if (v_ab > 1e-6 && mc_runs < 4) {
      ++mc_runs;
      // Monte-Carlo over the common bounding box: 200k samples, tolerance 4 sigma.
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
      for (const Hull* h : {&a, &b}) {
        Eigen::Vector3d hlo = Eigen::Vector3d::Constant(1e9), hhi = -hlo;
        for (const auto& p : h->pts) {
          hlo = hlo.cwiseMin(p.cast<double>());
          hhi = hhi.cwiseMax(p.cast<double>());
        }
        lo = h == &a ? hlo : lo.cwiseMax(hlo);
        hi = h == &a ? hhi : hi.cwiseMin(hhi);
      }
      REQUIRE((hi - lo).minCoeff() > 0);
      const int samples = 200000;
      int hits = 0;
      for (int s = 0; s < samples; ++s) {
        const Eigen::Vector3d x =
            lo + (hi - lo).cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng)));
        hits += (a.qh.Contains(x, 0.0) && b.qh.Contains(x, 0.0)) ? 1 : 0;
      }
      const double box = (hi - lo).prod();
      const double p = static_cast<double>(hits) / samples;
      const double mc = box * p;
      const double sigma = box * std::sqrt(p * (1 - p) / samples);
      CAPTURE(mc);
      CAPTURE(sigma);
      CHECK(std::abs(v_ab - mc) <= 4.0 * sigma + 1e-12);
    }
  }
  CHECK(nonzero >= 10);  // the configurations mostly overlap: the comparisons are not vacuous
  CHECK(mc_runs == 4);
}

TEST_CASE("6-point hand hull against an 800-point object hull") {
  std::mt19937 rng(9);
  Inter inter(8, 800);
  const Hull object(RandomBall(rng, 800, Eigen::Vector3f(0.0f, 0.0f, 0.8f), 0.06f));
  const Pts hand_pts = {{-0.08f, -0.02f, 0.76f}, {0.01f, -0.03f, 0.74f}, {-0.05f, 0.05f, 0.79f},
                        {-0.07f, 0.0f, 0.86f},   {0.02f, 0.03f, 0.83f},  {-0.03f, -0.06f, 0.82f}};
  const Hull hand(hand_pts, 8);
  REQUIRE(hand.qh.facets().size() == 8);
  const double v = inter(hand.qh, object.qh);
  CHECK(v > 0.0);
  CHECK(v < hand.qh.volume());
  const Reference ref = ReferenceVolume(hand.qh, object.qh);
  CHECK(ref.tolerance < 1e-5 * ref.volume);  // the bound is tight enough to mean something
  CHECK(std::abs(v - ref.volume) <= ref.tolerance);
  Inter reverse(800, 8);
  CHECK(v == doctest::Approx(reverse(object.qh, hand.qh)).epsilon(1e-12));
}

TEST_CASE("degenerate hulls give 0; capacity and initialisation errors") {
  Inter inter(8, 8);
  const Hull cube(Cube(Eigen::Vector3f::Zero()));
  const Hull flat(Pts{{0, 0, 0.5f}, {1, 0, 0.5f}, {1, 1, 0.5f}, {0, 1, 0.5f}});
  REQUIRE(flat.qh.facets().empty());
  CHECK(inter(cube.qh, flat.qh) == 0.0);
  CHECK(inter(flat.qh, cube.qh) == 0.0);
  const Quickhull never_computed;
  CHECK(inter(never_computed, cube.qh) == 0.0);

  std::mt19937 rng(3);
  const Hull big(RandomBall(rng, 100, Eigen::Vector3f(0.5f, 0.5f, 0.5f), 0.5f));
  REQUIRE(big.qh.facets().size() > 16);
  const Result<double> r = inter.ci.Volume(cube.qh, big.qh);
  CHECK(r.status().code() == StatusCode::kResourceExhausted);
  CHECK(std::strstr(r.status().message(), "hull B") != nullptr);
  CHECK(inter.ci.Volume(big.qh, cube.qh).status().code() == StatusCode::kResourceExhausted);

  ConvexIntersection uninit;
  CHECK(uninit.Volume(cube.qh, cube.qh).status().code() == StatusCode::kFailedPrecondition);
  std::vector<std::byte> small(64);
  Arena tiny(small);
  CHECK(uninit.Init(tiny, 100, 100).code() == StatusCode::kResourceExhausted);
}

TEST_CASE("steady-state Volume makes no allocation") {
  std::mt19937 rng(12);
  const Hull object(RandomBall(rng, 800, Eigen::Vector3f(0.0f, 0.0f, 0.8f), 0.06f));
  const Hull hand(RandomBall(rng, 6, Eigen::Vector3f(0.03f, 0.0f, 0.78f), 0.05f), 8);
  Inter inter(8, 800);
  Inter reverse(800, 8);
  const double first = inter(hand.qh, object.qh);
  const double first_reverse = reverse(object.qh, hand.qh);
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope scope;
  const Result<double> r1 = inter.ci.Volume(hand.qh, object.qh);
  const Result<double> r2 = reverse.ci.Volume(object.qh, hand.qh);
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(allocations == 0);
  REQUIRE(r1.ok());
  REQUIRE(r2.ok());
  CHECK(*r1 == first);
  CHECK(first > 0.0);
  CHECK(*r2 == first_reverse);
  CHECK(*r2 == doctest::Approx(first).epsilon(1e-12));
}

}  // namespace
}  // namespace gw
