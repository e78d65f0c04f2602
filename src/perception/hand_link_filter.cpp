#include "perception/hand_link_filter.h"

#include <algorithm>

namespace gw {

float SegmentDistanceSquared(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                             const Eigen::Vector3f& b) {
  const Eigen::Vector3f ab = b - a;
  const float len2 = ab.squaredNorm();
  float t = 0.0f;
  if (len2 > 0.0f) t = std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f);
  return (a + t * ab - p).squaredNorm();
}

std::size_t RemoveHandPoints(const HandPose& pose, float margin, Vector<Point>& points) {
  const float m2 = margin * margin;
  // Cull per segment with its bounding box grown by the margin: most crop points are far from
  // most bones, and the box test is 6 compares.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i].p;
    bool hand = false;
    for (const Eigen::Vector3f& tip : pose.fingertips) {
      if ((tip - p).squaredNorm() <= m2) {
        hand = true;
        break;
      }
    }
    for (std::size_t s = 0; !hand && s < pose.segments.size(); ++s) {
      const LinkSegment& seg = pose.segments[s];
      const Eigen::Vector3f lo = seg.a.cwiseMin(seg.b).array() - margin;
      const Eigen::Vector3f hi = seg.a.cwiseMax(seg.b).array() + margin;
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
      hand = SegmentDistanceSquared(p, seg.a, seg.b) <= m2;
    }
    if (!hand) points[kept++] = points[i];
  }
  const std::size_t removed = points.size() - kept;
  points.truncate(kept);
  return removed;
}

}  // namespace gw
