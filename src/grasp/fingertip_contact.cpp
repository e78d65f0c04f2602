#include "grasp/fingertip_contact.h"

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
  return ValidateIndentDepth(c.indent_depth);
}

Status ValidateIndentDepth(float indent_depth) {
  if (!(indent_depth >= 0.0f && indent_depth <= 0.05f)) {
    return InvalidArgument("contact.indent_depth must be in [0, 0.05] m, got %g", static_cast<double>(indent_depth));
  }
  return Status::Ok();
}

Status FingertipContact::Configure(const FingertipContactConfig& config, float hand_margin) {
  GW_RETURN_IF_ERROR(ValidateFingertipContactConfig(config));
  if (!(hand_margin >= 0.0f && hand_margin <= 0.1f)) {
    return InvalidArgument("contact: hand margin must be in [0, 0.1] m, got %g",
                           static_cast<double>(hand_margin));
  }
  config_ = config;
  hand_margin_ = hand_margin;
  Reset();
  return Status::Ok();
}

void FingertipContact::Reset() {
  touched_ = false;
  NoObject();
}

void FingertipContact::NoObject() {
  touching_ = false;
  measured_ = false;
  run_ = 0;
  min_gap_ = kNoGap;
  nearest_ = -1;
  tips_ = 0;
}

void FingertipContact::Update(const HandPose& pose, const ObjectHull& object,
                              std::span<const float> remembered) {
  tips_ = std::min<std::size_t>(pose.fingertips.size(), kMaxTips);
  min_gap_ = kNoGap;
  nearest_ = -1;
  touching_ = false;
  const std::span<const HullFacet> facets = object.hull().facets();
  const std::span<const Eigen::Vector3f> vertices = object.hull().points();
  const bool hull = !object.degenerate() && !facets.empty();
  measured_ = hull;
  for (std::size_t t = 0; t < tips_; ++t) {
    const Eigen::Vector3f& tip = pose.fingertips[t];
    float radius = config_.fallback_radius;
    for (const PosedShape& s : pose.shapes) {
      if (s.type == ShapeType::kSphere && (s.a - tip).squaredNorm() < 1e-6f) {
        radius = s.radius;
        break;
      }
    }
    radii_[t] = radius;
    float gap = kNoGap;
    float contact_gap = kNoGap;
    if (hull) {
      const Eigen::Vector3d p = tip.cast<double>();
      double d = -1e30;
      double d_open = -1e30;  // over the facets that are not the edge of this tip's hole
      const double hole2 = hand_margin_ > 0.0f
          ? static_cast<double>(radius + hand_margin_ + kHoleTolerance) *
                static_cast<double>(radius + hand_margin_ + kHoleTolerance)
          : -1.0;
      for (const HullFacet& f : facets) {
        const double e = f.normal.dot(p) + f.offset;
        if (e > d) d = e;
        if (e > d_open) {
          bool cut = hole2 > 0.0;
          for (int k = 0; k < 3 && cut; ++k) {
            cut = (vertices[f.v[k]] - tip).squaredNorm() <= static_cast<float>(hole2);
          }
          if (!cut) d_open = e;
        }
      }
      gap = static_cast<float>(d) - radius;
      contact_gap = d_open > -1e29 ? static_cast<float>(d_open) - radius : gap;
    }
    gaps_[t] = contact_gap;
    surface_gaps_[t] = std::min(gap, contact_gap);
    if (contact_gap < min_gap_) {
      min_gap_ = contact_gap;
      nearest_ = static_cast<int>(t);
    }
  }
  touching_ = hull && min_gap_ <= config_.touch_gap;
  // A tip that reaches where the surface was seen before (the remembered surface: not cut by
  // the hand filter, not bevelled across by the hull) touches as well.
  if (hull) {
    for (std::size_t t = 0; t < tips_ && t < remembered.size(); ++t) {
      if (remembered[t] <= config_.touch_gap) touching_ = true;
    }
  }
  run_ = touching_ ? std::min(run_ + 1, config_.touch_frames) : 0;
  if (run_ >= config_.touch_frames) touched_ = true;
}

}  // namespace gw
