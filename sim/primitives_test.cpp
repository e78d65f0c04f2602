#include "sim/primitives.h"

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

namespace gw::sim {
namespace {

using Sdf = std::function<float(const Eigen::Vector3f&)>;

// Independent reference: sphere tracing of a signed distance function along a unit ray.
// Returns the hit distance (in units of |d|) or +inf.
float March(const Sdf& sdf, const Ray& r, float t_max = 20.0f) {
  const float len = r.d.norm();
  const Eigen::Vector3f u = r.d / len;
  float t = 0.0f;
  for (int i = 0; i < 4000 && t < t_max; ++i) {
    const float d = sdf(r.o + t * u);
    if (d < 1e-6f) return t / len;
    t += d;
  }
  return std::numeric_limits<float>::infinity();
}

float SdBox(const Eigen::Vector3f& p, const Box& b) {
  return BoxSignedDistanceLocal(b.pose.inverse() * p, b.half);
}
float SdCylinder(const Eigen::Vector3f& pw, const Cylinder& c) {
  const Eigen::Vector3f p = c.pose.inverse() * pw;
  const float dr = std::hypot(p.x(), p.y()) - c.radius;
  const float dz = std::fabs(p.z()) - c.half_height;
  return std::min(std::max(dr, dz), 0.0f) + std::hypot(std::max(dr, 0.0f), std::max(dz, 0.0f));
}
float SdCapsule(const Eigen::Vector3f& p, const Capsule& c) {
  const Eigen::Vector3f ba = c.b - c.a;
  const float h = std::clamp((p - c.a).dot(ba) / ba.squaredNorm(), 0.0f, 1.0f);
  return (p - c.a - h * ba).norm() - c.r;
}
float SdCup(const Eigen::Vector3f& pw, const OpenCylinder& c) {
  const Eigen::Vector3f p = c.pose.inverse() * pw;
  auto cyl = [&](float r, float z0, float z1) {
    const float dr = std::hypot(p.x(), p.y()) - r;
    const float zc = 0.5f * (z0 + z1), hh = 0.5f * (z1 - z0);
    const float dz = std::fabs(p.z() - zc) - hh;
    return std::min(std::max(dr, dz), 0.0f) + std::hypot(std::max(dr, 0.0f), std::max(dz, 0.0f));
  };
  const float outer = cyl(c.radius, 0.0f, c.height);
  const float cavity = cyl(c.radius - c.wall, c.bottom, c.height + 1.0f);
  return std::max(outer, -cavity);
}

Ray RandomRayAt(std::mt19937& rng, const Eigen::Vector3f& centre, float spread) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Eigen::Vector3f o(u(rng), u(rng), u(rng));
  o = centre + 1.5f * o.normalized();
  const Eigen::Vector3f target = centre + spread * Eigen::Vector3f(u(rng), u(rng), u(rng));
  return Ray{o, (target - o) * (0.5f + 0.5f * (u(rng) + 1.0f))};  // not unit length
}

}  // namespace

TEST_CASE("plane: analytic distance, normal faces the ray, t_min and nearest-wins") {
  Plane p;
  p.n = Eigen::Vector3f(0, 0, 1);
  p.offset = 2.0f;
  Hit h;
  REQUIRE(Intersect(Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 1)}, p, 0.0f, h));
  CHECK(h.t == doctest::Approx(2.0f));
  CHECK(h.n.z() == doctest::Approx(-1.0f));
  // Oblique, unnormalised direction: t in units of |d|.
  Hit h2;
  REQUIRE(Intersect(Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f(0.5f, 0, 0.5f)}, p, 0.0f, h2));
  CHECK(h2.t == doctest::Approx(4.0f));
  // A closer hit already recorded is kept; t_min excludes hits before it.
  Hit closer;
  closer.t = 1.0f;
  CHECK_FALSE(Intersect(Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 1)}, p, 0.0f, closer));
  CHECK(closer.t == 1.0f);
  Hit h3;
  CHECK_FALSE(Intersect(Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 1)}, p, 2.5f, h3));
  // Parallel ray misses; a ray from the other side sees the flipped normal.
  Hit h4;
  CHECK_FALSE(Intersect(Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f(1, 0, 0)}, p, 0.0f, h4));
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0, 0, 5), Eigen::Vector3f(0, 0, -1)}, p, 0.0f, h4));
  CHECK(h4.n.z() == doctest::Approx(1.0f));
  CHECK(h4.t == doctest::Approx(3.0f));
}

TEST_CASE("sphere: analytic near root and normal") {
  Sphere s{Eigen::Vector3f(0, 0, 5), 1.0f, {}};
  Hit h;
  REQUIRE(Intersect(Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 2)}, s, 0.0f, h));
  CHECK(h.t == doctest::Approx(2.0f));  // point z = 4, |d| = 2
  CHECK(h.n.z() == doctest::Approx(-1.0f));
  // Off-axis: ray along z at x = 0.6 hits at z = 5 - 0.8.
  Hit h2;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0.6f, 0, 0), Eigen::Vector3f(0, 0, 1)}, s, 0.0f, h2));
  CHECK(h2.t == doctest::Approx(4.2f));
  CHECK(h2.n.x() == doctest::Approx(0.6f));
  CHECK(h2.n.z() == doctest::Approx(-0.8f));
  Hit h3;
  CHECK_FALSE(Intersect(Ray{Eigen::Vector3f(1.01f, 0, 0), Eigen::Vector3f(0, 0, 1)}, s, 0.0f, h3));
}

TEST_CASE("box: faces, parts and a rotated box") {
  Box b;
  b.pose.translation() = Eigen::Vector3f(0, 0, 3);
  b.half = Eigen::Vector3f(0.5f, 0.25f, 1.0f);
  Hit h;
  REQUIRE(Intersect(Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 1)}, b, 0.0f, h));
  CHECK(h.t == doctest::Approx(2.0f));
  CHECK(h.n.z() == doctest::Approx(-1.0f));
  CHECK(h.part == 4);  // -z face
  Hit hx;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(3, 0, 3), Eigen::Vector3f(-1, 0, 0)}, b, 0.0f, hx));
  CHECK(hx.t == doctest::Approx(2.5f));
  CHECK(hx.part == 1);  // +x face
  CHECK(hx.n.x() == doctest::Approx(1.0f));
  // Rotated 45 deg about z: a unit cube seen along x shows its edge at distance sqrt(2)/2.
  Box r;
  r.pose = Eigen::Translation3f(5, 0, 0) * Eigen::AngleAxisf(static_cast<float>(M_PI / 4), Eigen::Vector3f::UnitZ());
  r.half = Eigen::Vector3f::Constant(0.5f);
  Hit hr;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0, 0.1f, 0), Eigen::Vector3f(1, 0, 0)}, r, 0.0f, hr));
  CHECK(hr.t == doctest::Approx(5.0f - std::sqrt(0.5f) + 0.1f).epsilon(1e-4));
  CHECK(std::fabs(hr.n.x()) == doctest::Approx(std::sqrt(0.5f)).epsilon(1e-4));
  Hit miss;
  CHECK_FALSE(Intersect(Ray{Eigen::Vector3f(0, 0.3f, 0), Eigen::Vector3f(0, 0, 1)}, b, 0.0f, miss));
}

TEST_CASE("cylinder (closed): side and caps") {
  Cylinder c;
  c.pose.translation() = Eigen::Vector3f(0, 0, 2);
  c.radius = 0.5f;
  c.half_height = 0.25f;
  Hit side;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(-3, 0, 2), Eigen::Vector3f(1, 0, 0)}, c, 0.0f, side));
  CHECK(side.t == doctest::Approx(2.5f));
  CHECK(side.part == 0);
  CHECK(side.n.x() == doctest::Approx(-1.0f));
  Hit cap;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0.2f, 0, 0), Eigen::Vector3f(0, 0, 1)}, c, 0.0f, cap));
  CHECK(cap.t == doctest::Approx(1.75f));
  CHECK(cap.part == 1);
  CHECK(cap.n.z() == doctest::Approx(-1.0f));
  Hit miss;
  CHECK_FALSE(Intersect(Ray{Eigen::Vector3f(0.6f, 0, 0), Eigen::Vector3f(0, 0, 1)}, c, 0.0f, miss));
}

TEST_CASE("open cylinder (cup): outer wall, inner wall through the opening, bottoms, rim") {
  OpenCylinder c;  // r 0.035, h 0.10, wall 1.5 mm, bottom 2 mm, base at the origin
  const float ri = c.radius - c.wall;
  Hit outer;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0, -1, 0.05f), Eigen::Vector3f(0, 1, 0)}, c, 0.0f, outer));
  CHECK(outer.t == doctest::Approx(1.0f - c.radius));
  CHECK(outer.part == 0);
  Hit bottom;  // straight down the axis into the cup
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, 0, -1)}, c, 0.0f, bottom));
  CHECK(bottom.t == doctest::Approx(1.0f - c.bottom));
  CHECK(bottom.part == 4);
  CHECK(bottom.n.z() == doctest::Approx(1.0f));
  Hit rim;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(c.radius - 0.5f * c.wall, 0, 1), Eigen::Vector3f(0, 0, -1)}, c, 0.0f, rim));
  CHECK(rim.t == doctest::Approx(1.0f - c.height));
  CHECK(rim.part == 2);
  // Down at 45 deg through the opening from above the near rim: hits the far inner wall at
  // x = ri, having descended (ri - x0) from z0.
  const float x0 = -0.02f, z0 = 0.12f;
  Hit inner;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(x0, 0, z0), Eigen::Vector3f(1, 0, -1)}, c, 0.0f, inner));
  CHECK(inner.part == 1);
  CHECK(inner.t == doctest::Approx(ri - x0).epsilon(1e-4));
  CHECK(inner.n.x() == doctest::Approx(-1.0f));
  Hit under;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0.01f, 0, -1), Eigen::Vector3f(0, 0, 1)}, c, 0.0f, under));
  CHECK(under.t == doctest::Approx(1.0f));
  CHECK(under.part == 3);
}

TEST_CASE("capsule: body, caps, along the axis") {
  Capsule c;
  c.a = Eigen::Vector3f(0, 0, 0);
  c.b = Eigen::Vector3f(1, 0, 0);
  c.r = 0.1f;
  Hit body;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(0.5f, -2, 0), Eigen::Vector3f(0, 1, 0)}, c, 0.0f, body));
  CHECK(body.t == doctest::Approx(1.9f));
  CHECK(body.part == 0);
  CHECK(body.n.y() == doctest::Approx(-1.0f));
  Hit axis;
  REQUIRE(Intersect(Ray{Eigen::Vector3f(-2, 0, 0), Eigen::Vector3f(2, 0, 0)}, c, 0.0f, axis));
  CHECK(axis.t == doctest::Approx(0.95f));  // x = -0.1, |d| = 2
  CHECK(axis.part == 1);
  Hit cap_b;  // beside the end cap: passes the cylinder slab, hits the sphere at b
  REQUIRE(Intersect(Ray{Eigen::Vector3f(1.06f, -2, 0), Eigen::Vector3f(0, 1, 0)}, c, 0.0f, cap_b));
  CHECK(cap_b.part == 2);
  CHECK(cap_b.t == doctest::Approx(2.0f - std::sqrt(0.01f - 0.0036f)).epsilon(1e-4));
  Sphere s{Eigen::Vector3f(1, 2, 3), 0.05f, {}};
  Capsule point{s.c, s.c, s.r, {}};  // zero-length capsule = sphere
  Hit hs, hp;
  const Ray r{Eigen::Vector3f::Zero(), Eigen::Vector3f(1, 2, 3)};
  REQUIRE(Intersect(r, s, 0.0f, hs));
  REQUIRE(Intersect(r, point, 0.0f, hp));
  CHECK(hp.t == doctest::Approx(hs.t));
}

TEST_CASE("all primitives agree with sphere tracing of their SDF on random rays") {
  std::mt19937 rng(7);
  Box box;
  box.pose = Eigen::Translation3f(0.1f, -0.2f, 0.3f) *
             Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized());
  box.half = Eigen::Vector3f(0.3f, 0.2f, 0.05f);
  Cylinder cyl;
  cyl.pose = Eigen::Translation3f(0.0f, 0.1f, 0.0f) * Eigen::AngleAxisf(1.1f, Eigen::Vector3f::UnitX());
  cyl.radius = 0.2f;
  cyl.half_height = 0.3f;
  Capsule cap{Eigen::Vector3f(-0.2f, 0, 0.1f), Eigen::Vector3f(0.25f, 0.1f, -0.1f), 0.08f, {}};
  OpenCylinder cup;
  cup.pose = Eigen::Translation3f(0, 0, -0.05f) * Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY());
  cup.radius = 0.2f;
  cup.height = 0.3f;
  cup.wall = 0.02f;
  cup.bottom = 0.03f;
  Sphere sph{Eigen::Vector3f(0.05f, 0, 0), 0.25f, {}};
  struct Case {
    const char* name;
    std::function<bool(const Ray&, Hit&)> hit;
    Sdf sdf;
  };
  const Case cases[] = {
      {"box", [&](const Ray& r, Hit& h) { return Intersect(r, box, 0.0f, h); },
       [&](const Eigen::Vector3f& p) { return SdBox(p, box); }},
      {"cylinder", [&](const Ray& r, Hit& h) { return Intersect(r, cyl, 0.0f, h); },
       [&](const Eigen::Vector3f& p) { return SdCylinder(p, cyl); }},
      {"capsule", [&](const Ray& r, Hit& h) { return Intersect(r, cap, 0.0f, h); },
       [&](const Eigen::Vector3f& p) { return SdCapsule(p, cap); }},
      {"cup", [&](const Ray& r, Hit& h) { return Intersect(r, cup, 0.0f, h); },
       [&](const Eigen::Vector3f& p) { return SdCup(p, cup); }},
      {"sphere", [&](const Ray& r, Hit& h) { return Intersect(r, sph, 0.0f, h); },
       [&](const Eigen::Vector3f& p) { return (p - sph.c).norm() - sph.r; }},
  };
  for (const Case& c : cases) {
    INFO(std::string(c.name));
    int hits = 0, misses = 0, disagree = 0;
    for (int i = 0; i < 600; ++i) {
      const Ray r = RandomRayAt(rng, Eigen::Vector3f::Zero(), 0.3f);
      if (c.sdf(r.o) <= 0.0f) continue;
      Hit h;
      const bool got = c.hit(r, h);
      const float ref = March(c.sdf, r);
      const bool ref_hit = std::isfinite(ref);
      if (got != ref_hit) {
        // Tangent rays may legitimately differ; they are rare.
        ++disagree;
        continue;
      }
      if (!got) {
        ++misses;
        continue;
      }
      ++hits;
      CHECK(h.t == doctest::Approx(ref).epsilon(1e-3));
      // The normal is the SDF gradient at the hit.
      const Eigen::Vector3f p = r.o + h.t * r.d;
      const float e = 1e-4f;
      Eigen::Vector3f g(c.sdf(p + e * Eigen::Vector3f::UnitX()) - c.sdf(p - e * Eigen::Vector3f::UnitX()),
                        c.sdf(p + e * Eigen::Vector3f::UnitY()) - c.sdf(p - e * Eigen::Vector3f::UnitY()),
                        c.sdf(p + e * Eigen::Vector3f::UnitZ()) - c.sdf(p - e * Eigen::Vector3f::UnitZ()));
      if (g.norm() > 1e-6f) CHECK(h.n.dot(g.normalized()) > 0.95f);
    }
    CHECK(hits > 100);
    CHECK(misses > 10);
    CHECK(disagree <= 6);
  }
}

TEST_CASE("box signed distance") {
  const Eigen::Vector3f half(1, 2, 3);
  CHECK(BoxSignedDistanceLocal(Eigen::Vector3f(0, 0, 0), half) == doctest::Approx(-1.0f));
  CHECK(BoxSignedDistanceLocal(Eigen::Vector3f(2, 0, 0), half) == doctest::Approx(1.0f));
  CHECK(BoxSignedDistanceLocal(Eigen::Vector3f(4, 6, 3), half) == doctest::Approx(5.0f));
}

}  // namespace gw::sim
