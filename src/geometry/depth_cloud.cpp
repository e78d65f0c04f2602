#include "geometry/depth_cloud.h"

#include <cmath>
#include <cstddef>

namespace gw {

namespace {
bool PositiveFinite(float v) { return std::isfinite(v) && v > 0.0f; }
}  // namespace

Status DepthToCloud(std::span<const std::uint16_t> depth, std::span<const std::uint8_t> rgb,
                    const Intrinsics& k, float depth_scale, std::span<Point> out, float min_z,
                    float max_z) {
  const std::size_t w = k.width;
  const std::size_t h = k.height;
  const std::size_t n = w * h;
  if (n == 0) return InvalidArgument("DepthToCloud: empty image %zux%zu", w, h);
  if (depth.size() != n) {
    return InvalidArgument("DepthToCloud: depth has %zu pixels, intrinsics say %zux%zu",
                           depth.size(), w, h);
  }
  if (out.size() != n) {
    return InvalidArgument("DepthToCloud: out has %zu points, need %zu", out.size(), n);
  }
  if (!rgb.empty() && rgb.size() != 3 * n) {
    return InvalidArgument("DepthToCloud: rgb has %zu bytes, need 0 or %zu", rgb.size(), 3 * n);
  }
  if (!PositiveFinite(depth_scale)) {
    return InvalidArgument("DepthToCloud: depth_scale must be > 0, got %g",
                           static_cast<double>(depth_scale));
  }
  if (!PositiveFinite(k.fx) || !PositiveFinite(k.fy) || !std::isfinite(k.cx) ||
      !std::isfinite(k.cy)) {
    return InvalidArgument("DepthToCloud: bad intrinsics fx=%g fy=%g cx=%g cy=%g",
                           static_cast<double>(k.fx), static_cast<double>(k.fy),
                           static_cast<double>(k.cx), static_cast<double>(k.cy));
  }
  if (!std::isfinite(min_z) || !std::isfinite(max_z) || min_z > max_z) {
    return InvalidArgument("DepthToCloud: bad depth range [%g, %g]", static_cast<double>(min_z),
                           static_cast<double>(max_z));
  }

  const float inv_scale = 1.0f / depth_scale;
  const float inv_fx = 1.0f / k.fx;
  const float inv_fy = 1.0f / k.fy;
  const bool colour = !rgb.empty();
  for (std::size_t v = 0; v < h; ++v) {
    const float ny = (static_cast<float>(v) - k.cy) * inv_fy;
    for (std::size_t u = 0; u < w; ++u) {
      const std::size_t i = v * w + u;
      Point& pt = out[i];
      const std::uint16_t raw = depth[i];
      const float z = static_cast<float>(raw) * inv_scale;
      if (raw != 0 && z >= min_z && z <= max_z) {
        const float nx = (static_cast<float>(u) - k.cx) * inv_fx;
        pt.p = Eigen::Vector3f(nx * z, ny * z, z);
        pt.valid = 1;
      } else {
        pt.p.setZero();
        pt.valid = 0;
      }
      if (colour) {
        pt.r = rgb[3 * i];
        pt.g = rgb[3 * i + 1];
        pt.b = rgb[3 * i + 2];
      } else {
        pt.r = pt.g = pt.b = 0;
      }
    }
  }
  return Status::Ok();
}

}  // namespace gw
