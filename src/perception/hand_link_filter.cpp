#include "perception/hand_link_filter.h"

#include <algorithm>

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

namespace {

// Axis-aligned bounds of a posed solid grown by `grow`: most crop points are far from most
// links, and the box test is six compares.
void Bounds(const PosedShape& s, float grow, Eigen::Vector3f* lo, Eigen::Vector3f* hi) {
  float r = s.radius;
  if (s.type == ShapeType::kBox) r = s.half_extents.norm();
  *lo = s.a.cwiseMin(s.b).array() - (r + grow);
  *hi = s.a.cwiseMax(s.b).array() + (r + grow);
}

}  // namespace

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
  for (std::size_t k = 0; k < body.size(); ++k) Bounds(body[k], cfg.margin, &lo[k], &hi[k]);

  std::size_t marked = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].valid == kPointInvalid) continue;
    const Eigen::Vector3f& p = points[i].p;
    for (std::size_t k = 0; k < body.size(); ++k) {
      if ((p.array() < lo[k].array()).any() || (p.array() > hi[k].array()).any()) continue;
      if (DistanceToShape(body[k], p) <= cfg.margin) {
        points[i].valid = kPointHand;
        ++marked;
        break;
      }
    }
  }
  return marked;
}

}  // namespace gw
