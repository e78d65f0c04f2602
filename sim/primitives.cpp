#include "sim/primitives.h"

#include <algorithm>
#include <cmath>

namespace gw::sim {
namespace {

// Records a candidate if it is in (t_min, hit.t).
bool Take(float t, const Eigen::Vector3f& n, const Rgb& colour, int part, float t_min, Hit& hit) {
  if (!(t > t_min) || !(t < hit.t)) return false;
  hit.t = t;
  hit.n = n;
  hit.colour = colour;
  hit.part = part;
  return true;
}

Ray ToLocal(const Ray& ray, const Eigen::Isometry3f& pose) {
  const Eigen::Matrix3f rt = pose.linear().transpose();
  return Ray{rt * (ray.o - pose.translation()), rt * ray.d};
}

// Roots of a t^2 + 2 b t + c = 0 (half-b form); false if none (or a ~ 0).
bool Roots(float a, float b, float c, float* t0, float* t1) {
  if (!(a > 1e-12f)) return false;
  const float disc = b * b - a * c;
  if (disc < 0.0f) return false;
  const float s = std::sqrt(disc);
  *t0 = (-b - s) / a;
  *t1 = (-b + s) / a;
  return true;
}

}  // namespace

bool Intersect(const Ray& ray, const Plane& p, float t_min, Hit& hit) {
  const float dn = p.n.dot(ray.d);
  if (std::fabs(dn) < 1e-12f) return false;
  const float t = (p.offset - p.n.dot(ray.o)) / dn;
  return Take(t, dn < 0.0f ? p.n : Eigen::Vector3f(-p.n), p.colour, 0, t_min, hit);
}

bool Intersect(const Ray& ray, const Box& b, float t_min, Hit& hit) {
  const Ray r = ToLocal(ray, b.pose);
  float t_near = -std::numeric_limits<float>::infinity();
  float t_far = std::numeric_limits<float>::infinity();
  int axis = -1;
  float sign = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const float o = r.o[i], d = r.d[i], h = b.half[i];
    if (std::fabs(d) < 1e-12f) {
      if (o < -h || o > h) return false;
      continue;
    }
    float t0 = (-h - o) / d, t1 = (h - o) / d;
    float s = -1.0f;  // entering through the -h face when d > 0
    if (t0 > t1) {
      std::swap(t0, t1);
      s = 1.0f;
    }
    if (t0 > t_near) {
      t_near = t0;
      axis = i;
      sign = s;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  if (axis < 0) return false;
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  n[axis] = sign;
  return Take(t_near, b.pose.linear() * n, b.colour, 2 * axis + (sign > 0 ? 1 : 0), t_min, hit);
}

bool Intersect(const Ray& ray, const Sphere& s, float t_min, Hit& hit) {
  const Eigen::Vector3f oc = ray.o - s.c;
  float t0, t1;
  if (!Roots(ray.d.squaredNorm(), oc.dot(ray.d), oc.squaredNorm() - s.r * s.r, &t0, &t1)) return false;
  const Eigen::Vector3f p = ray.o + t0 * ray.d;
  return Take(t0, (p - s.c) / s.r, s.colour, 0, t_min, hit);
}

bool Intersect(const Ray& ray, const Cylinder& c, float t_min, Hit& hit) {
  const Ray r = ToLocal(ray, c.pose);
  const Eigen::Matrix3f& rot = c.pose.linear();
  bool any = false;
  float t0, t1;
  if (Roots(r.d.x() * r.d.x() + r.d.y() * r.d.y(), r.o.x() * r.d.x() + r.o.y() * r.d.y(),
            r.o.x() * r.o.x() + r.o.y() * r.o.y() - c.radius * c.radius, &t0, &t1)) {
    const Eigen::Vector3f p = r.o + t0 * r.d;
    if (std::fabs(p.z()) <= c.half_height) {
      any |= Take(t0, rot * Eigen::Vector3f(p.x() / c.radius, p.y() / c.radius, 0.0f), c.colour, 0,
                  t_min, hit);
    }
  }
  if (std::fabs(r.d.z()) > 1e-12f) {
    for (int k = 0; k < 2; ++k) {
      const float z0 = k == 0 ? -c.half_height : c.half_height;
      const float t = (z0 - r.o.z()) / r.d.z();
      const Eigen::Vector3f p = r.o + t * r.d;
      if (p.x() * p.x() + p.y() * p.y() <= c.radius * c.radius) {
        any |= Take(t, rot * Eigen::Vector3f(0.0f, 0.0f, k == 0 ? -1.0f : 1.0f), c.colour, 1 + k,
                    t_min, hit);
      }
    }
  }
  return any;
}

bool Intersect(const Ray& ray, const OpenCylinder& c, float t_min, Hit& hit) {
  const Ray r = ToLocal(ray, c.pose);
  const Eigen::Matrix3f& rot = c.pose.linear();
  const float ri = c.radius - c.wall;
  const float a = r.d.x() * r.d.x() + r.d.y() * r.d.y();
  const float b = r.o.x() * r.d.x() + r.o.y() * r.d.y();
  const float rho2 = r.o.x() * r.o.x() + r.o.y() * r.o.y();
  bool any = false;
  float t0, t1;
  // Outer wall: entry root only (the exit root is hidden behind the inner wall or the cavity).
  if (Roots(a, b, rho2 - c.radius * c.radius, &t0, &t1)) {
    const Eigen::Vector3f p = r.o + t0 * r.d;
    if (p.z() >= 0.0f && p.z() <= c.height) {
      any |= Take(t0, rot * Eigen::Vector3f(p.x() / c.radius, p.y() / c.radius, 0.0f), c.colour,
                  0, t_min, hit);
    }
  }
  // Inner wall seen from the cavity: the exit root of the inner cylinder.
  if (Roots(a, b, rho2 - ri * ri, &t0, &t1)) {
    const Eigen::Vector3f p = r.o + t1 * r.d;
    if (p.z() >= c.bottom && p.z() <= c.height) {
      any |= Take(t1, rot * Eigen::Vector3f(-p.x() / ri, -p.y() / ri, 0.0f), c.colour, 1, t_min,
                  hit);
    }
  }
  if (std::fabs(r.d.z()) > 1e-12f) {
    struct Disc {
      float z, rmin, rmax, nz;
      int part;
    };
    const Disc discs[3] = {{c.height, ri, c.radius, 1.0f, 2},
                           {0.0f, 0.0f, c.radius, -1.0f, 3},
                           {c.bottom, 0.0f, ri, 1.0f, 4}};
    for (const Disc& d : discs) {
      const float t = (d.z - r.o.z()) / r.d.z();
      const Eigen::Vector3f p = r.o + t * r.d;
      const float q = p.x() * p.x() + p.y() * p.y();
      if (q >= d.rmin * d.rmin && q <= d.rmax * d.rmax) {
        any |= Take(t, rot * Eigen::Vector3f(0.0f, 0.0f, d.nz), c.colour, d.part, t_min, hit);
      }
    }
  }
  return any;
}

bool Intersect(const Ray& ray, const Capsule& c, float t_min, Hit& hit) {
  const Eigen::Vector3f ba = c.b - c.a;
  const Eigen::Vector3f oa = ray.o - c.a;
  const float baba = ba.squaredNorm();
  const float bard = ba.dot(ray.d);
  const float baoa = ba.dot(oa);
  const float dd = ray.d.squaredNorm();
  // Body: the infinite cylinder around ab, |(x-a) x ba|^2 = r^2 |ba|^2, clipped to the segment.
  const float qa = baba * dd - bard * bard;
  const float qb = baba * oa.dot(ray.d) - baoa * bard;
  const float qc = baba * oa.squaredNorm() - baoa * baoa - c.r * c.r * baba;
  float t0, t1;
  if (baba > 1e-20f && Roots(qa, qb, qc, &t0, &t1)) {
    const float y = baoa + t0 * bard;
    if (y > 0.0f && y < baba) {
      const Eigen::Vector3f p = ray.o + t0 * ray.d;
      const Eigen::Vector3f n = (p - c.a - ba * (y / baba)) / c.r;
      return Take(t0, n, c.colour, 0, t_min, hit);
    }
  }
  // Caps: the nearer of the two end spheres that is hit (a sphere is convex and the capsule is
  // their hull with the body, so the first sphere hit outside the body slab is the surface).
  bool any = false;
  const Eigen::Vector3f ends[2] = {c.a, c.b};
  Hit best = hit;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3f oc = ray.o - ends[k];
    if (!Roots(dd, oc.dot(ray.d), oc.squaredNorm() - c.r * c.r, &t0, &t1)) continue;
    const Eigen::Vector3f p = ray.o + t0 * ray.d;
    const float y = ba.dot(p - c.a);
    // Only the hemisphere outside the body slab belongs to the surface.
    if ((k == 0 && y > 0.0f) || (k == 1 && y < baba)) continue;
    any |= Take(t0, (p - ends[k]) / c.r, c.colour, 1 + k, t_min, best);
  }
  if (any) hit = best;
  return any;
}

float BoxSignedDistanceLocal(const Eigen::Vector3f& p, const Eigen::Vector3f& half) {
  const Eigen::Vector3f q = p.cwiseAbs() - half;
  const float outside = q.cwiseMax(0.0f).norm();
  const float inside = std::min(std::max(q.x(), std::max(q.y(), q.z())), 0.0f);
  return outside + inside;
}

Sphere Bound(const Box& b) { return Sphere{b.pose.translation(), b.half.norm(), b.colour}; }
Sphere Bound(const Cylinder& c) {
  return Sphere{c.pose.translation(), std::hypot(c.radius, c.half_height), c.colour};
}
Sphere Bound(const OpenCylinder& c) {
  return Sphere{c.pose * Eigen::Vector3f(0.0f, 0.0f, 0.5f * c.height),
                std::hypot(c.radius, 0.5f * c.height), c.colour};
}
Sphere Bound(const Capsule& c) {
  return Sphere{0.5f * (c.a + c.b), 0.5f * (c.b - c.a).norm() + c.r, c.colour};
}

}  // namespace gw::sim
