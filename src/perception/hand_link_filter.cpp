#include "perception/hand_link_filter.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "kinematics/shape_distance.h"

namespace gw {

float SegmentDistanceSquared(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                             const Eigen::Vector3f& b) {
  const Eigen::Vector3f ab = b - a;
  const float len2 = ab.squaredNorm();
  float t = 0.0f;
  if (len2 > 0.0f) t = std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f);
  return (a + t * ab - p).squaredNorm();
}

std::size_t MarkHandPoints(const HandPose& pose, const HandFilterConfig& cfg, Vector<Point>& points) {
  // The body as a list of solids: the model's own, or capsules around the bones.
  FixedVector<PosedShape, kMaxShapes + kMaxJoints + kMaxTips> body;
  if (!pose.shapes.empty()) {
    for (const PosedShape& s : pose.shapes) body.push_back(s);
  } else {
    for (const LinkSegment& seg : pose.segments) {
      PosedShape s;
      s.type = ShapeType::kCapsule;
      s.a = seg.a;
      s.b = seg.b;
      s.radius = cfg.bone_radius;
      body.push_back(s);
    }
    for (const Eigen::Vector3f& tip : pose.fingertips) {
      PosedShape s;
      s.type = ShapeType::kSphere;
      s.a = s.b = tip;
      s.radius = cfg.bone_radius;
      body.push_back(s);
    }
  }
  Eigen::Vector3f lo[kMaxShapes + kMaxJoints + kMaxTips], hi[kMaxShapes + kMaxJoints + kMaxTips];
  // Most crop points are far from most links: six compares first (shape_distance.h).
  for (std::size_t k = 0; k < body.size(); ++k) ShapeBounds(body[k], cfg.margin, &lo[k], &hi[k]);
  auto belongs = [&](std::size_t k, const Eigen::Vector3f& p) {
    if ((p.array() < lo[k].array()).any() || (p.array() > hi[k].array()).any()) return false;
    return DistanceToShape(body[k], p) <= cfg.margin;
  };

  bool finite = true;
  for (std::size_t k = 0; k < body.size(); ++k) finite = finite && lo[k].allFinite() && hi[k].allFinite();

  std::size_t marked = 0;
  if (body.size() > 64 || body.empty() || !finite) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].valid == kPointInvalid) continue;
      for (std::size_t k = 0; k < body.size(); ++k) {
        if (belongs(k, points[i].p)) {
          points[i].valid = kPointHand;
          ++marked;
          break;
        }
      }
    }
    return marked;
  }

  // Slabs: each axis of the box around all bounds cut into kSlabs; bit k of slab[a][j] says that
  // solid k's bounds reach into slab j of axis a. A point's three slabs give the solids whose
  // bounds can hold it (the slab index is monotonic in the coordinate, so bounds that hold the
  // point always overlap its slabs); only those get the exact test, in the same order.
  constexpr int kSlabs = 64;
  Eigen::Vector3f box_lo = lo[0], box_hi = hi[0];
  for (std::size_t k = 1; k < body.size(); ++k) {
    box_lo = box_lo.cwiseMin(lo[k]);
    box_hi = box_hi.cwiseMax(hi[k]);
  }
  float scale[3];
  for (int a = 0; a < 3; ++a) {
    const float extent = box_hi(a) - box_lo(a);
    scale[a] = extent > 0.0f ? static_cast<float>(kSlabs) / extent : 0.0f;
    if (!std::isfinite(scale[a])) scale[a] = 0.0f;
  }
  auto slab = [&](float v, int a) {
    const float t = (v - box_lo(a)) * scale[a];
    return t < static_cast<float>(kSlabs - 1) ? static_cast<int>(t) : kSlabs - 1;  // t >= 0
  };
  std::uint64_t slabs[3][kSlabs] = {};
  for (std::size_t k = 0; k < body.size(); ++k) {
    for (int a = 0; a < 3; ++a) {
      const int j1 = slab(hi[k](a), a);
      for (int j = slab(lo[k](a), a); j <= j1; ++j) slabs[a][j] |= std::uint64_t{1} << k;
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].valid == kPointInvalid) continue;
    const Eigen::Vector3f& p = points[i].p;
    // Outside the box (or NaN): outside every solid's bounds.
    if (!(p.x() >= box_lo.x() && p.x() <= box_hi.x() && p.y() >= box_lo.y() && p.y() <= box_hi.y() &&
          p.z() >= box_lo.z() && p.z() <= box_hi.z())) {
      continue;
    }
    std::uint64_t candidates = slabs[0][slab(p.x(), 0)] & slabs[1][slab(p.y(), 1)] & slabs[2][slab(p.z(), 2)];
    while (candidates != 0) {
      const auto k = static_cast<std::size_t>(std::countr_zero(candidates));
      candidates &= candidates - 1;
      if (belongs(k, p)) {
        points[i].valid = kPointHand;
        ++marked;
        break;
      }
    }
  }
  return marked;
}

}  // namespace gw
