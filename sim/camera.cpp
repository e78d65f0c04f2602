#include "sim/camera.h"

namespace gw::sim {

Camera Camera::LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                      const Eigen::Vector3f& right_hint, const Intrinsics& k) {
  const Eigen::Vector3f z = (target - eye).normalized();
  const Eigen::Vector3f x = (right_hint - right_hint.dot(z) * z).normalized();
  const Eigen::Vector3f y = z.cross(x);
  Camera cam;
  cam.k = k;
  Eigen::Matrix3f r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  cam.world_T_camera.linear() = r;
  cam.world_T_camera.translation() = eye;
  return cam;
}

Camera Camera::Resized(int width, int height) const {
  Camera c = *this;
  const float sx = static_cast<float>(width) / static_cast<float>(k.width);
  const float sy = static_cast<float>(height) / static_cast<float>(k.height);
  c.k.fx = k.fx * sx;
  c.k.fy = k.fy * sy;
  // Pixel centres: continuous coordinate (c + 0.5) scales, then back to the centre convention.
  c.k.cx = (k.cx + 0.5f) * sx - 0.5f;
  c.k.cy = (k.cy + 0.5f) * sy - 0.5f;
  c.k.width = static_cast<std::uint16_t>(width);
  c.k.height = static_cast<std::uint16_t>(height);
  return c;
}

}  // namespace gw::sim
