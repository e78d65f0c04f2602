#include "kinematics/shape_distance.h"

#include <algorithm>

namespace gw {

float DistanceToShape(const PosedShape& s, const Eigen::Vector3f& p) {
  float d = 0.0f;
  switch (s.type) {
    case ShapeType::kCapsule: {
      const Eigen::Vector3f ab = s.b - s.a;
      const float len2 = ab.squaredNorm();
      const float t = len2 > 0.0f ? std::clamp((p - s.a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
      d = (p - (s.a + t * ab)).norm() - s.radius;
      break;
    }
    case ShapeType::kSphere:
      d = (p - s.a).norm() - s.radius;
      break;
    case ShapeType::kBox: {
      // Rigid transform: the inverse is R^T (p - t).
      const Eigen::Vector3f local =
          s.camera_T_shape.linear().transpose() * (p - s.camera_T_shape.translation());
      d = (local.cwiseAbs() - s.half_extents).cwiseMax(0.0f).norm();
      break;
    }
  }
  return std::max(d, 0.0f);
}

void ShapeBounds(const PosedShape& s, float grow, Eigen::Vector3f* lo, Eigen::Vector3f* hi) {
  const float r = s.type == ShapeType::kBox ? s.half_extents.norm() : s.radius;
  *lo = s.a.cwiseMin(s.b).array() - (r + grow);
  *hi = s.a.cwiseMax(s.b).array() + (r + grow);
}

}  // namespace gw
