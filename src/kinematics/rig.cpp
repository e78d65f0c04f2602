#include "kinematics/rig.h"

#include <cmath>

namespace gw {

Result<Eigen::Isometry3f> FromRowMajor(std::span<const float, 16> m) {
  Eigen::Matrix4f t;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const float v = m[static_cast<std::size_t>(4 * r + c)];
      if (!std::isfinite(v)) return InvalidArgument("rig matrix entry (%d,%d) is not finite", r, c);
      t(r, c) = v;
    }
  }
  const Eigen::Vector4f last_row = t.row(3).transpose();
  if ((last_row - Eigen::Vector4f(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6f) {
    return InvalidArgument("rig matrix last row is (%g %g %g %g), expected (0 0 0 1)",
                           static_cast<double>(last_row[0]), static_cast<double>(last_row[1]),
                           static_cast<double>(last_row[2]), static_cast<double>(last_row[3]));
  }
  const Eigen::Matrix3f r = t.topLeftCorner<3, 3>();
  const float ortho = (r.transpose() * r - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff();
  if (ortho > kRotationTolerance) {
    return InvalidArgument("rig rotation is not orthonormal: max |R^T R - I| = %g > %g",
                           static_cast<double>(ortho), static_cast<double>(kRotationTolerance));
  }
  const float det = r.determinant();
  if (std::abs(det - 1.0f) > kRotationTolerance) {
    return InvalidArgument("rig rotation has det %g (a reflection?), expected 1",
                           static_cast<double>(det));
  }
  Eigen::Isometry3f out = Eigen::Isometry3f::Identity();
  out.linear() = r;
  out.translation() = t.topRightCorner<3, 1>();
  return out;
}

Result<Eigen::Isometry3f> FromPositionQuaternion(const Eigen::Vector3f& position,
                                                 const Eigen::Quaternionf& q) {
  if (!position.allFinite() || !q.coeffs().allFinite()) {
    return InvalidArgument("rig position/quaternion is not finite");
  }
  const float norm = q.norm();
  if (std::abs(norm - 1.0f) > 1e-3f) {
    return InvalidArgument("rig quaternion norm %g, expected 1", static_cast<double>(norm));
  }
  Eigen::Isometry3f out = Eigen::Isometry3f::Identity();
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = position;
  return out;
}

Eigen::Isometry3f ComposeArmRig(const Eigen::Isometry3f& camera_T_robot,
                                const Eigen::Isometry3f& robot_T_endeffector,
                                const Eigen::Isometry3f& endeffector_T_base) {
  return camera_T_robot * robot_T_endeffector * endeffector_T_base;
}

}  // namespace gw
