#pragma once
/// \file
/// LinkTouch: which hand links (bones, fingertips) a point touches as seen from the camera — the
/// merge rule the segmenters share. A link touches p when, scaled onto the plane z = p.z through
/// the camera centre, it passes within touch_distance of p, and lies in front of (or at) p: a
/// finger pressing on the object touches it in 3-D and in this view; a finger hovering over it
/// still covers the gap it cuts into the visible surface.
///
/// Errors: none (links behind the camera never touch). Complexity: Prepare O(links); Touch
/// O(bones + tips) per point, most point–bone pairs culled by the bone's box seen from the camera.
/// Memory: 1.3 KiB inline (64 bone boxes); no allocation.

#include <cstdint>

#include "perception/object_segmenter.h"

namespace gw {

class LinkTouch {
 public:
  static constexpr std::size_t kMaxLinks = 64;  ///< bones and, separately, fingertips

  /// The first kMaxLinks bones and fingertips of `hints` (which must outlive the Touch calls).
  void Prepare(const SegmentationHints& hints, float touch_distance);
  /// False when no link can touch anything (touch_distance 0 or no links).
  [[nodiscard]] bool active() const { return t2_ > 0.0f && (bones_ > 0 || tips_ > 0); }
  /// ORs into touch[0] bit b the bones b, into touch[1] bit t the fingertips t that p touches;
  /// links whose bit is set already are skipped.
  void Touch(const Eigen::Vector3f& p, std::uint64_t touch[2]) const;

 private:
  struct BoneBox {
    float x_lo, x_hi, y_lo, y_hi, scale;  // scale = 1 + max |x/z|, |y/z| of the ends
  };
  const SegmentationHints* hints_ = nullptr;
  float d_ = 0.0f, t2_ = 0.0f;
  std::size_t bones_ = 0, tips_ = 0;
  BoneBox box_[kMaxLinks];
};

}  // namespace gw
