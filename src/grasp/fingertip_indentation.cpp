#include "grasp/fingertip_indentation.h"

#include <algorithm>

namespace gw {

Status FingertipIndentation::Configure(float indent_depth) {
  GW_RETURN_IF_ERROR(ValidateIndentDepth(indent_depth));
  indent_depth_ = indent_depth;
  Reset();
  return Status::Ok();
}

void FingertipIndentation::Reset() {
  for (SurfaceMemory& m : memory_) m.Clear();
  NoObject();
}

void FingertipIndentation::NoObject() {
  depths_.fill(0.0f);
  indentation_ = 0.0f;
}

std::size_t FingertipIndentation::RememberedGaps(const HandPose& pose, const FingertipContact& contact,
                                                 float fallback_radius, const Eigen::Vector3f& viewpoint,
                                                 std::span<float> out) const {
  const std::size_t n = std::min({pose.fingertips.size(), out.size(), kMaxTips});
  for (std::size_t t = 0; t < n; ++t) {
    const float r = t < contact.tips() ? contact.radius(t) : fallback_radius;
    const float d = memory_[t].SurfaceDistance(pose.fingertips[t], viewpoint);
    out[t] = d >= SurfaceMemory::kNone ? FingertipContact::kNoGap : d - r;
  }
  return n;
}

void FingertipIndentation::Update(const HandPose& pose, const FingertipContact& contact, bool latched,
                                  std::span<const Point> points, const Eigen::Vector3f& viewpoint) {
  depths_.fill(0.0f);
  float depth = 0.0f;
  if (contact.measured()) {
    for (std::size_t t = 0; t < contact.tips(); ++t) {
      const Eigen::Vector3f& tip = pose.fingertips[t];
      // Surfaces are remembered until the latch (file comment).
      if (!latched) {
        if (contact.gap(t) <= kSurfaceRange) memory_[t].Add(points, tip, kRememberRadius);
        continue;
      }
      if (contact.surface_gap(t) > kNearSurface) continue;
      const float surface = memory_[t].SurfaceDistance(tip, viewpoint);
      if (surface < contact.radius(t)) {
        depths_[t] = contact.radius(t) - surface;
        depth = std::max(depth, depths_[t]);
      }
    }
  }
  indentation_ = depth;
}

}  // namespace gw
