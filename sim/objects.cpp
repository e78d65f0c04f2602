#include "sim/objects.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gw::sim {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float SmoothStep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

float WrapAngle(float a) {
  a = std::fmod(a + kPi, 2.0f * kPi);
  if (a < 0.0f) a += 2.0f * kPi;
  return a - kPi;
}

// Undeformed geometry (object frame), at size_scale 1.
constexpr float kSpongeH = 0.04f;
constexpr float kGlassR = 0.035f, kGlassH = 0.10f;
constexpr float kCanR = 0.033f, kCanH = 0.115f;
constexpr float kBrickSigma = 0.018f;
constexpr float kGlassSigmaTheta = 0.45f, kGlassSigmaZ = 0.025f;
constexpr float kInsoleSigma = 0.012f;

// Box signed distance with closest point, normal and face part (2*axis + positive side).
float BoxDistance(const Box& box, const Eigen::Vector3f& p_obj, Eigen::Vector3f* closest,
                  Eigen::Vector3f* normal, int* part) {
  const Eigen::Vector3f c = box.pose.translation();
  const Eigen::Vector3f p = p_obj - c;
  const Eigen::Vector3f& h = box.half;
  const Eigen::Vector3f q = p.cwiseAbs() - h;
  int axis = 0;
  if (q.y() > q[axis]) axis = 1;
  if (q.z() > q[axis]) axis = 2;
  const float sd = BoxSignedDistanceLocal(p, h);
  Eigen::Vector3f cl, n;
  if (sd > 0.0f) {
    cl = p.cwiseMax(-h).cwiseMin(h);
    n = (p - cl).normalized();
  } else {
    cl = p;
    cl[axis] = p[axis] >= 0.0f ? h[axis] : -h[axis];
    n = Eigen::Vector3f::Zero();
    n[axis] = p[axis] >= 0.0f ? 1.0f : -1.0f;
  }
  if (closest) *closest = cl + c;
  if (normal) *normal = n;
  if (part) *part = 2 * axis + (p[axis] >= 0.0f ? 1 : 0);
  return sd;
}

// Closed solid cylinder z in [0, H], radius R (the glass as seen by a fingertip, the can).
// Parts: 0 side, 2 top, 3 bottom.
float CylinderDistance(float r, float h, const Eigen::Vector3f& p, Eigen::Vector3f* closest,
                       Eigen::Vector3f* normal, int* part) {
  const float rho = std::hypot(p.x(), p.y());
  const Eigen::Vector3f radial =
      rho > 1e-9f ? Eigen::Vector3f(p.x() / rho, p.y() / rho, 0.0f) : Eigen::Vector3f::UnitX();
  const float dr = rho - r;
  const float zc = 0.5f * h;
  const float dz = std::fabs(p.z() - zc) - zc;
  const float top = p.z() >= zc ? 1.0f : -1.0f;
  float sd;
  Eigen::Vector3f cl, n;
  int pt;
  if (dr > 0.0f || dz > 0.0f) {
    sd = std::hypot(std::max(dr, 0.0f), std::max(dz, 0.0f));
    const float rc = std::min(rho, r);
    cl = Eigen::Vector3f(radial.x() * rc, radial.y() * rc, std::clamp(p.z(), 0.0f, h));
    n = (p - cl).normalized();
    pt = dz > dr ? (top > 0 ? 2 : 3) : 0;
  } else if (dr > dz) {  // inside, nearer to the side
    sd = dr;
    cl = Eigen::Vector3f(radial.x() * r, radial.y() * r, p.z());
    n = radial;
    pt = 0;
  } else {
    sd = dz;
    cl = Eigen::Vector3f(p.x(), p.y(), top > 0 ? h : 0.0f);
    n = Eigen::Vector3f(0.0f, 0.0f, top);
    pt = top > 0 ? 2 : 3;
  }
  if (closest) *closest = cl;
  if (normal) *normal = n;
  if (part) *part = pt;
  return sd;
}

std::uint32_t Mix(std::uint32_t a, std::uint32_t b) {
  std::uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u + (a << 6) + (a >> 2));
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return h;
}

}  // namespace

const char* ObjectKindName(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kSponge: return "sponge";
    case ObjectKind::kBrick: return "brick";
    case ObjectKind::kGlass: return "glass";
    case ObjectKind::kInsole: return "insole";
    case ObjectKind::kBlock: return "block";
    case ObjectKind::kCan: return "can";
  }
  return "?";
}

bool IsRigid(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kBlock:
    case ObjectKind::kCan: return true;
    case ObjectKind::kSponge:
    case ObjectKind::kBrick:
    case ObjectKind::kGlass:
    case ObjectKind::kInsole: return false;
  }
  return false;
}

Result<ObjectKind> ParseObjectKind(std::string_view name) {
  for (ObjectKind k : kAllObjectKinds) {
    if (name == ObjectKindName(k)) return k;
  }
  return InvalidArgument("unknown object '%.*s' (sponge, brick, glass, insole, block, can)",
                         static_cast<int>(name.size()), name.data());
}

DeformableObject::DeformableObject(ObjectKind kind, std::uint32_t seed, float size_scale)
    : kind_(kind), scale_(size_scale), seed_(seed) {
  const float s = size_scale;  // x 1.0f is exact: the default sizes are bit-identical
  switch (kind) {
    case ObjectKind::kSponge:
      box_.half = Eigen::Vector3f(0.05f, 0.035f, 0.5f * kSpongeH) * s;
      box_.pose.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.5f * kSpongeH) * s;
      colour_ = Rgb{230, 200, 40};
      break;
    case ObjectKind::kBrick:
      box_.half = Eigen::Vector3f(0.03f, 0.02f, 0.05f) * s;
      box_.pose.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.05f) * s;
      colour_ = Rgb{225, 120, 35};
      break;
    case ObjectKind::kGlass:
      radius_ = kGlassR * s;
      height_ = kGlassH * s;
      cup_.radius = radius_;
      cup_.height = height_;
      cup_.wall = 0.0015f * s;
      cup_.bottom = 0.002f * s;
      colour_ = Rgb{150, 190, 235};
      break;
    case ObjectKind::kInsole:
      box_.half = Eigen::Vector3f(0.125f, 0.0025f, 0.045f) * s;
      box_.pose.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.045f) * s;
      colour_ = Rgb{60, 85, 150};
      break;
    case ObjectKind::kBlock:
      box_.half = Eigen::Vector3f(0.04f, 0.025f, 0.025f) * s;
      box_.pose.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.025f) * s;
      colour_ = Rgb{214, 178, 124};  // light wood
      break;
    case ObjectKind::kCan:
      radius_ = kCanR * s;
      height_ = kCanH * s;
      tin_.radius = radius_;
      tin_.half_height = 0.5f * height_;
      tin_.pose.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.5f * height_);
      colour_ = Rgb{160, 164, 170};  // grey metal
      break;
  }
  box_.colour = colour_;
  cup_.colour = colour_;
  tin_.colour = colour_;
  BuildSamples();
}

bool DeformableObject::Cylindrical() const { return kind_ == ObjectKind::kGlass || kind_ == ObjectKind::kCan; }

Eigen::AlignedBox3f DeformableObject::LocalBox() const {
  if (Cylindrical()) {
    return Eigen::AlignedBox3f(Eigen::Vector3f(-radius_, -radius_, 0.0f), Eigen::Vector3f(radius_, radius_, height_));
  }
  const Eigen::Vector3f c = box_.pose.translation();
  return Eigen::AlignedBox3f(c - box_.half, c + box_.half);
}

void DeformableObject::SetPose(const Eigen::Isometry3f& parent_T_object) { pose_ = parent_T_object; }

void DeformableObject::BuildSamples() {
  samples_.clear();
  if (IsRigid(kind_)) return;  // nothing moves: MaxDisplacement is 0 without sampling
  if (kind_ == ObjectKind::kGlass) {
    constexpr int kTheta = 64, kZ = 24;
    for (int i = 0; i < kTheta; ++i) {
      const float th = 2.0f * kPi * static_cast<float>(i) / kTheta;
      const Eigen::Vector3f n(std::cos(th), std::sin(th), 0.0f);
      for (int j = 0; j <= kZ; ++j) {
        const float z = height_ * static_cast<float>(j) / kZ;
        samples_.push_back({Eigen::Vector3f(n.x() * radius_, n.y() * radius_, z), n, 0});
      }
    }
    return;
  }
  constexpr int kN = 16;
  const Eigen::Vector3f c = box_.pose.translation();
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = side ? 1.0f : -1.0f;
      for (int i = 0; i <= kN; ++i) {
        for (int j = 0; j <= kN; ++j) {
          Eigen::Vector3f p = c;
          p[axis] += n[axis] * box_.half[axis];
          p[a1] += box_.half[a1] * (2.0f * static_cast<float>(i) / kN - 1.0f);
          p[a2] += box_.half[a2] * (2.0f * static_cast<float>(j) / kN - 1.0f);
          samples_.push_back({p, n, 2 * axis + side});
        }
      }
    }
  }
}

float DeformableObject::SignedDistance(const Eigen::Vector3f& p_parent, Eigen::Vector3f* closest,
                                       Eigen::Vector3f* normal, int* part) const {
  const Eigen::Vector3f p = pose_.inverse() * p_parent;
  Eigen::Vector3f cl, n;
  const float sd = Cylindrical() ? CylinderDistance(radius_, height_, p, &cl, &n, part)
                                 : BoxDistance(box_, p, &cl, &n, part);
  if (closest) *closest = pose_ * cl;
  if (normal) *normal = pose_.linear() * n;
  return sd;
}

namespace {
// A probe touches when it penetrates (depth > 0); the contact is reported if asked for.
bool Contact(const Eigen::Vector3f& point, const Eigen::Vector3f& normal, float depth, int part,
             SurfaceContact* c) {
  if (!(depth > 0.0f)) return false;
  if (c) {
    c->point = point;
    c->normal = normal;
    c->depth = depth;
    c->part = part;
  }
  return true;
}
}  // namespace

bool DeformableObject::Probe(const Eigen::Vector3f& centre_parent, float radius,
                             SurfaceContact* c) const {
  const Eigen::Vector3f p = pose_.inverse() * centre_parent;
  Eigen::Vector3f cl, n;
  int part = 0;
  const float sd = Cylindrical() ? CylinderDistance(radius_, height_, p, &cl, &n, &part)
                                 : BoxDistance(box_, p, &cl, &n, &part);
  const float depth = radius - sd;
  return Contact(cl, n, depth, part, c);
}

bool DeformableObject::ProbeFace(const Eigen::Vector3f& centre_parent, float radius, int part,
                                 SurfaceContact* c) const {
  const Eigen::Vector3f p = pose_.inverse() * centre_parent;
  Eigen::Vector3f cl, n;
  float height;
  if (Cylindrical()) {
    if (part != 0) return Probe(centre_parent, radius, c);
    const float rho = std::hypot(p.x(), p.y());
    if (rho < 1e-9f || p.z() < -radius || p.z() > height_ + radius) return false;
    n = Eigen::Vector3f(p.x() / rho, p.y() / rho, 0.0f);
    height = rho - radius_;
    cl = Eigen::Vector3f(n.x() * radius_, n.y() * radius_, std::clamp(p.z(), 0.0f, height_));
  } else {
    if (part < 0 || part > 5) return false;
    const int axis = part / 2;
    const float sign = (part % 2) ? 1.0f : -1.0f;
    const Eigen::Vector3f q = p - box_.pose.translation();
    for (int i = 0; i < 3; ++i) {
      if (i != axis && std::fabs(q[i]) > box_.half[i] + radius) return false;
    }
    n = Eigen::Vector3f::Zero();
    n[axis] = sign;
    height = sign * q[axis] - box_.half[axis];
    Eigen::Vector3f qc = q.cwiseMax(-box_.half).cwiseMin(box_.half);
    qc[axis] = sign * box_.half[axis];
    cl = qc + box_.pose.translation();
  }
  const float depth = radius - height;
  return Contact(cl, n, depth, part, c);
}

Status DeformableObject::SetContacts(std::span<const SurfaceContact> contacts) {
  if (contacts.size() > kMaxContacts) {
    return ResourceExhausted("%zu contacts, at most %zu", contacts.size(), kMaxContacts);
  }
  for (const SurfaceContact& c : contacts) {
    if (!std::isfinite(c.depth) || c.depth < 0.0f) {
      return InvalidArgument("contact depth must be finite and >= 0, got %g",
                             static_cast<double>(c.depth));
    }
  }
  num_contacts_ = contacts.size();
  std::copy(contacts.begin(), contacts.end(), contacts_.begin());
  UpdateDerived();
  return Status::Ok();
}

void DeformableObject::UpdateDerived() {
  bulge_ = 0.0f;
  bend_amp_ = 0.0f;
  bend_x0_ = 0.0f;
  max_displacement_ = 0.0f;
  if (num_contacts_ == 0 || IsRigid(kind_)) return;
  switch (kind_) {
    case ObjectKind::kSponge: {
      float volume = 0.0f;
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        width_[i] = 0.012f + 0.5f * contacts_[i].depth;
        volume += contacts_[i].depth * 2.0f * kPi * width_[i] * width_[i];
      }
      // Free area: all faces but the bottom one on the table. Half the dented volume returns
      // as a bulge (a sponge is porous: it does not keep its volume exactly).
      const Eigen::Vector3f s = 2.0f * box_.half;
      const float area = 2.0f * (s.x() * s.z() + s.y() * s.z()) + s.x() * s.y();
      bulge_ = 0.5f * volume / area;
      break;
    }
    case ObjectKind::kGlass:
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        float sum = 0.0f;
        for (int m = 0; m < 3; ++m) {
          const std::uint32_t h = Mix(Mix(seed_, static_cast<std::uint32_t>(contacts_[i].id)),
                                      static_cast<std::uint32_t>(m));
          lobe_amp_[i][m] = 0.3f + 0.7f * static_cast<float>(h & 0xFFFF) / 65535.0f;
          lobe_phase_[i][m] = 2.0f * kPi * static_cast<float>(h >> 16) / 65536.0f;
          sum += lobe_amp_[i][m];
        }
        for (int m = 0; m < 3; ++m) lobe_amp_[i][m] /= sum;
      }
      break;
    case ObjectKind::kInsole: {
      float sum_depth = 0.0f, x_mean = 0.0f;
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        sum_depth += contacts_[i].depth;
        x_mean += contacts_[i].depth * contacts_[i].point.x();
      }
      if (sum_depth > 0.0f) x_mean /= sum_depth;
      // The ends follow the push (-normal.y) of the contacts farthest from the centre.
      float push = 0.0f;
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        const float dx = contacts_[i].point.x() - x_mean;
        push += -contacts_[i].normal.y() * contacts_[i].depth * (dx * dx + 1e-6f);
      }
      bend_x0_ = x_mean;
      bend_amp_ = (push >= 0.0f ? 1.0f : -1.0f) * sum_depth;
      break;
    }
    case ObjectKind::kBrick:
    case ObjectKind::kBlock:
    case ObjectKind::kCan:
      break;
  }
  float m = 0.0f;
  for (const Sample& s : samples_) m = std::max(m, std::fabs(InwardDisplacement(s.p, s.n, s.part)));
  for (std::size_t i = 0; i < num_contacts_; ++i) {
    const SurfaceContact& c = contacts_[i];
    m = std::max(m, std::fabs(InwardDisplacement(c.point, c.normal, c.part)));
  }
  if (kind_ == ObjectKind::kInsole) {
    // The bend moves the side faces too (tangentially, so not in the inward field).
    for (float x : {-box_.half.x(), box_.half.x()}) {
      const float u = (x - bend_x0_) / box_.half.x();
      m = std::max(m, std::fabs(bend_amp_) * u * u);
    }
  }
  max_displacement_ = m;
}

float DeformableObject::InwardDisplacement(const Eigen::Vector3f& p, const Eigen::Vector3f& n,
                                           int part) const {
  if (num_contacts_ == 0) return 0.0f;
  float d = 0.0f;
  switch (kind_) {
    case ObjectKind::kSponge: {
      if (part == 4) return 0.0f;  // the face on the table
      float g_sum = 0.0f;
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        const float w = width_[i];
        const float g = std::exp(-(p - contacts_[i].point).squaredNorm() / (2.0f * w * w));
        d += contacts_[i].depth * g;
        g_sum += g;
      }
      const float fade = std::min(1.0f, p.z() / box_.half.z());
      d -= bulge_ * std::max(0.0f, fade) * (1.0f - std::min(1.0f, g_sum));
      return d;
    }
    case ObjectKind::kBrick: {
      const int axis = part / 2;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const Eigen::Vector3f q = p - box_.pose.translation();
      const float u = q[a1] / box_.half[a1], v = q[a2] / box_.half[a2];
      const float panel = std::sqrt(std::max(0.0f, (1.0f - u * u) * (1.0f - v * v)));
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        if (contacts_[i].part != part) continue;
        const float g = std::exp(-(p - contacts_[i].point).squaredNorm() /
                                 (2.0f * kBrickSigma * kBrickSigma));
        d += contacts_[i].depth * g * panel;
      }
      return d;
    }
    case ObjectKind::kGlass: {
      if (part != 0 && part != 1) return 0.0f;
      const float th = std::atan2(p.y(), p.x());
      const float stiff = SmoothStep(0.0f, 0.03f, p.z()) *
                          (1.0f - 0.5f * SmoothStep(height_ - 0.015f, height_, p.z()));
      float dr = 0.0f;
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        const SurfaceContact& c = contacts_[i];
        const float dth = WrapAngle(th - std::atan2(c.point.y(), c.point.x()));
        const float dz = p.z() - c.point.z();
        const float g = std::exp(-dth * dth / (2.0f * kGlassSigmaTheta * kGlassSigmaTheta));
        const float env = std::exp(-dz * dz / (2.0f * kGlassSigmaZ * kGlassSigmaZ));
        // Buckling: lobes grow in beyond ~4 mm; each is 0 at the contact so d(contact) = depth.
        const float lambda = 0.45f * SmoothStep(0.002f, 0.006f, c.depth);
        float lobes = 0.0f;
        for (int m = 0; m < 3; ++m) {
          const float order = static_cast<float>(m + 3);
          lobes += lobe_amp_[i][m] *
                   (std::cos(order * dth + lobe_phase_[i][m]) - std::cos(lobe_phase_[i][m]) * g);
        }
        dr += c.depth * env * (g + lambda * lobes);
      }
      dr *= stiff;
      return part == 0 ? dr : -dr;  // the inner wall moves with the outer one
    }
    case ObjectKind::kInsole: {
      for (std::size_t i = 0; i < num_contacts_; ++i) {
        if (contacts_[i].part != part) continue;
        const float g = std::exp(-(p - contacts_[i].point).squaredNorm() /
                                 (2.0f * kInsoleSigma * kInsoleSigma));
        d += contacts_[i].depth * g;
      }
      const float u = (p.x() - bend_x0_) / box_.half.x();
      const float w = bend_amp_ * u * u;  // displacement along +y of the whole plate
      return d - w * n.y();
    }
    case ObjectKind::kBlock:
    case ObjectKind::kCan:
      return 0.0f;  // rigid controls
  }
  return 0.0f;
}

bool DeformableObject::IntersectUndeformed(const Ray& r, float t_min, Hit& hit) const {
  if (kind_ == ObjectKind::kGlass) return sim::Intersect(r, cup_, t_min, hit);
  if (kind_ == ObjectKind::kCan) {
    if (!sim::Intersect(r, tin_, t_min, hit)) return false;
    if (hit.part == 1) hit.part = 3;  // the primitive's bottom cap: CylinderDistance's part 3
    return true;
  }
  return sim::Intersect(r, box_, t_min, hit);
}

bool DeformableObject::Intersect(const Ray& ray_parent, float t_min, Hit& hit) const {
  const Eigen::Matrix3f rt = pose_.linear().transpose();
  const Ray r{rt * (ray_parent.o - pose_.translation()), rt * ray_parent.d};
  Hit h0;
  // The undeformed hit may be behind t_min while the deformed one is not (and vice versa);
  // with the camera well outside the object that never matters.
  if (!IntersectUndeformed(r, t_min, h0)) return false;
  float t = h0.t;
  Eigen::Vector3f n = h0.n;
  if (num_contacts_ > 0) {
    const Eigen::Vector3f p0 = r.o + h0.t * r.d;
    const float dnorm = r.d.norm();
    const float c = std::max(-n.dot(r.d) / dnorm, 0.2f) * dnorm;
    Eigen::Vector3f q = p0;
    float d = InwardDisplacement(q, n, h0.part);
    t = h0.t + d / c;
    for (int it = 0; it < 2; ++it) {
      const Eigen::Vector3f x = r.o + t * r.d;
      q = x - n.dot(x - p0) * n;
      d = InwardDisplacement(q, n, h0.part);
      t = h0.t + d / c;
    }
    if (d != 0.0f) {
      // Shading normal of the displaced surface s - d n: n + grad_tangent(d).
      const Eigen::Vector3f e1 = n.unitOrthogonal();
      const Eigen::Vector3f e2 = n.cross(e1);
      constexpr float kH = 0.002f;
      const float g1 = (InwardDisplacement(q + kH * e1, n, h0.part) - d) / kH;
      const float g2 = (InwardDisplacement(q + kH * e2, n, h0.part) - d) / kH;
      n = (n + g1 * e1 + g2 * e2).normalized();
    }
  }
  if (!(t > t_min) || !(t < hit.t)) return false;
  hit.t = t;
  hit.n = pose_.linear() * n;
  hit.colour = colour_;
  hit.part = h0.part;
  return true;
}

Sphere DeformableObject::Bound() const {
  Sphere s = kind_ == ObjectKind::kGlass ? sim::Bound(cup_)
             : kind_ == ObjectKind::kCan ? sim::Bound(tin_)
                                         : sim::Bound(box_);
  s.c = pose_ * s.c;
  s.r += 0.03f;
  return s;
}

}  // namespace gw::sim
