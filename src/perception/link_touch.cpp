#include "perception/link_touch.h"

#include <algorithm>
#include <cmath>

#include "perception/hand_link_filter.h"

namespace gw {

void LinkTouch::Prepare(const SegmentationHints& hints, float touch_distance) {
  hints_ = &hints;
  d_ = touch_distance;
  t2_ = touch_distance * touch_distance;
  bones_ = std::min<std::size_t>(hints.hand_segments.size(), kMaxLinks);
  tips_ = std::min<std::size_t>(hints.fingertips.size(), kMaxLinks);
  // A cull before the exact test: seen from the camera a bone spans [x_lo, x_hi] x [y_lo, y_hi]
  // in x/z, y/z, so at depth pz its points lie in pz times that box. A point farther than
  // touch_distance + slack from the box cannot pass the exact test; the slack (1e-4 of the
  // coordinates' magnitude, plus 0.1 mm) is far above the test's float rounding.
  for (std::size_t b = 0; b < bones_; ++b) {
    const LinkSegment& sg = hints.hand_segments[b];
    const float ax = sg.a.x() / sg.a.z(), ay = sg.a.y() / sg.a.z();
    const float bx = sg.b.x() / sg.b.z(), by = sg.b.y() / sg.b.z();
    box_[b] = BoneBox{std::min(ax, bx), std::max(ax, bx), std::min(ay, by), std::max(ay, by),
                      1.0f + std::max(std::max(std::fabs(ax), std::fabs(bx)), std::max(std::fabs(ay), std::fabs(by)))};
  }
}

void LinkTouch::Touch(const Eigen::Vector3f& p, std::uint64_t touch[2]) const {
  const float pz = p.z();
  for (std::size_t b = 0; b < bones_; ++b) {
    if ((touch[0] >> b) & 1u) continue;
    const LinkSegment& sg = hints_->hand_segments[b];
    if (!(sg.a.z() > 0.0f) || !(sg.b.z() > 0.0f) || std::min(sg.a.z(), sg.b.z()) > pz + d_) continue;
    if (pz > 0.0f) {
      const BoneBox& bb = box_[b];
      const float reach = d_ + 1e-4f + 1e-4f * (std::fabs(p.x()) + std::fabs(p.y()) + pz * bb.scale);
      if (p.x() < bb.x_lo * pz - reach || p.x() > bb.x_hi * pz + reach || p.y() < bb.y_lo * pz - reach ||
          p.y() > bb.y_hi * pz + reach) {
        continue;
      }
    }
    if (SegmentDistanceSquared(p, sg.a * (pz / sg.a.z()), sg.b * (pz / sg.b.z())) <= t2_) {
      touch[0] |= std::uint64_t{1} << b;
    }
  }
  for (std::size_t t = 0; t < tips_; ++t) {
    if ((touch[1] >> t) & 1u) continue;
    const Eigen::Vector3f& tip = hints_->fingertips[t];
    if (!(tip.z() > 0.0f) || tip.z() > pz + d_) continue;
    if ((tip * (pz / tip.z()) - p).squaredNorm() <= t2_) touch[1] |= std::uint64_t{1} << t;
  }
}

}  // namespace gw
