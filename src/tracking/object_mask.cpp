#include "tracking/object_mask.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gw {

Status BuildObjectMask(std::span<const Point> points, const Intrinsics& k, float footprint_m,
                       std::span<std::uint8_t> mask) {
  const std::size_t w = k.width, h = k.height;
  if (w == 0 || h == 0) return InvalidArgument("object mask: frame is %zux%zu", w, h);
  if (mask.size() != w * h) return InvalidArgument("object mask: %zu bytes for a %zux%zu frame", mask.size(), w, h);
  if (!(k.fx > 0.0f) || !(k.fy > 0.0f) || !std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) ||
      !std::isfinite(k.cy))
    return InvalidArgument("object mask: focal lengths must be finite and > 0");
  if (!(footprint_m >= 0.0f && footprint_m <= 0.05f))
    return InvalidArgument("object mask: footprint %g m not in [0, 0.05]", static_cast<double>(footprint_m));
  std::memset(mask.data(), 0, mask.size());
  const float fmax = std::max(k.fx, k.fy);
  for (const Point& q : points) {
    if (q.valid == kPointInvalid) continue;
    const Eigen::Vector3f& p = q.p;
    if (!(p.z() > 1e-3f) || !p.allFinite()) continue;
    const float inv_z = 1.0f / p.z();
    const float u = k.fx * p.x() * inv_z + k.cx, v = k.fy * p.y() * inv_z + k.cy;
    // The nearest pixel (centres at integers), as the tracker projects its points.
    const float uf = std::floor(u + 0.5f), vf = std::floor(v + 0.5f);
    const int r = static_cast<int>(std::min(static_cast<float>(kObjectMaskMaxRadius), std::ceil(footprint_m * fmax * inv_z)));
    if (uf + static_cast<float>(r) < 0.0f || vf + static_cast<float>(r) < 0.0f ||
        uf - static_cast<float>(r) >= static_cast<float>(w) || vf - static_cast<float>(r) >= static_cast<float>(h))
      continue;
    const int iu = static_cast<int>(uf), iv = static_cast<int>(vf);
    const int u0 = std::max(0, iu - r), u1 = std::min(static_cast<int>(w) - 1, iu + r);
    const int v0 = std::max(0, iv - r), v1 = std::min(static_cast<int>(h) - 1, iv + r);
    for (int y = v0; y <= v1; ++y) {
      std::memset(mask.data() + static_cast<std::size_t>(y) * w + static_cast<std::size_t>(u0), 1,
                  static_cast<std::size_t>(u1 - u0 + 1));
    }
  }
  return Status::Ok();
}

}  // namespace gw
