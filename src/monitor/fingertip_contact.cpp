#include "monitor/fingertip_contact.h"

#include <algorithm>
#include <cmath>

namespace gw {

Status ValidateFingertipContactConfig(const FingertipContactConfig& c) {
  if (!(c.touch_gap >= -0.05f && c.touch_gap <= 0.05f)) {
    return InvalidArgument("contact.touch_gap must be in [-0.05, 0.05] m, got %g",
                           static_cast<double>(c.touch_gap));
  }
  if (!(c.fallback_radius >= 0.0f && c.fallback_radius <= 0.1f)) {
    return InvalidArgument("contact.fallback_radius must be in [0, 0.1] m, got %g",
                           static_cast<double>(c.fallback_radius));
  }
  if (c.touch_frames < 1 || c.touch_frames > 100) {
    return InvalidArgument("contact.touch_frames must be in [1, 100], got %d", c.touch_frames);
  }
  return Status::Ok();
}

Status FingertipContact::Configure(const FingertipContactConfig& config) {
  GW_RETURN_IF_ERROR(ValidateFingertipContactConfig(config));
  config_ = config;
  Reset();
  return Status::Ok();
}

void FingertipContact::Reset() {
  in_contact_ = false;
  run_ = 0;
  touching_ = false;
  min_gap_ = kNoGap;
  nearest_ = -1;
  tips_ = 0;
}

void FingertipContact::NoObject() {
  touching_ = false;
  run_ = 0;
  min_gap_ = kNoGap;
  nearest_ = -1;
  tips_ = 0;
}

void FingertipContact::Update(const HandPose& pose, const ObjectHull& object) {
  tips_ = std::min<std::size_t>(pose.fingertips.size(), kMaxTips);
  min_gap_ = kNoGap;
  nearest_ = -1;
  touching_ = false;
  const std::span<const HullFacet> facets = object.hull().facets();
  const bool hull = !object.degenerate() && !facets.empty();
  for (std::size_t t = 0; t < tips_; ++t) {
    const Eigen::Vector3f& tip = pose.fingertips[t];
    float radius = config_.fallback_radius;
    for (const PosedShape& s : pose.shapes) {
      if (s.type == ShapeType::kSphere && (s.a - tip).squaredNorm() < 1e-6f) {
        radius = s.radius;
        break;
      }
    }
    float gap = kNoGap;
    if (hull) {
      const Eigen::Vector3d p = tip.cast<double>();
      double d = -1e30;
      for (const HullFacet& f : facets) d = std::max(d, f.normal.dot(p) + f.offset);
      gap = static_cast<float>(d) - radius;
    }
    gaps_[t] = gap;
    if (gap < min_gap_) {
      min_gap_ = gap;
      nearest_ = static_cast<int>(t);
    }
  }
  touching_ = hull && min_gap_ <= config_.touch_gap;
  run_ = touching_ ? std::min(run_ + 1, config_.touch_frames) : 0;
  if (run_ >= config_.touch_frames) in_contact_ = true;
}

}  // namespace gw
