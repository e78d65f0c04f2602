#pragma once
/// \file
/// FingertipContact: does a fingertip touch the object? The gap between each fingertip sphere
/// and the object hull O(t) = conv(P^O) (Sec. 4.1), as the contact test that gates deformation.
///
/// Why not I/O: I = vol(H ∩ O) with H = conv(fingertips ∪ palm) is large long before contact
/// for an object that reaches into the hand's hull (a 10 cm glass is inside conv(tips, palm)
/// while the open fingers are still centimetres away: I/O ≈ 0.2–0.3 with no finger touching).
/// The hull O spans the holes the fingers cut into P^O (hand points are not object points), so
/// near a fingertip it is the object's surface even where the finger hides it.
///
/// Per fingertip t with centre p_t and sphere radius r_t: gap_t = max_f (n_f·p_t + o_f) − r_t
/// over the hull facets f (outward planes). For a point outside a convex hull the largest facet
/// distance is a lower bound of the Euclidean distance, equal to it where the nearest hull
/// feature is a facet; inside, it is minus the depth (so a fingertip pressing in reads < 0).
/// r_t is the radius of the model's sphere centred on the tip origin (within 1 mm), else
/// `fallback_radius`. touching = min_t gap_t <= touch_gap (this frame); in_contact() latches
/// after `touch_frames` consecutive touching frames and holds until Reset (one grasp): it marks
/// the paper's t0, the moment the hand starts acting on the object.
/// Memory: inline (kMaxTips floats). Complexity O(tips × hull facets). Never allocates.

#include <array>
#include <cstddef>

#include "core/status.h"
#include "kinematics/forward_kinematics.h"
#include "monitor/object_hull.h"

namespace gw {

struct FingertipContactConfig {
  /// m: a fingertip whose sphere is within this of O(t) touches. Covers the hull's outward bias
  /// (its facets lie on the outermost noisy points, ~2σ of the depth noise ≈ 2 mm at 0.8 m).
  /// 3 mm (was 4): at 4 mm the latch (t0) came up to 7 frames before the fingertip touched
  /// (sponge, glass), so view changes of the last approach frames pulsed as deformation; on the
  /// dev sessions (seeds 1–9) 3 mm removed both false alarms and raised every object's
  /// specificity (brick 0.989 -> 0.997) with no loss of sensitivity.
  float touch_gap = 0.003f;
  float fallback_radius = 0.012f;  ///< m: tip radius when the model has no tip sphere
  int touch_frames = 2;  ///< consecutive touching frames that latch in_contact(), 1..100
};

/// kInvalidArgument naming the bad field (touch_gap in [-0.05, 0.05] m, fallback_radius in
/// [0, 0.1] m, touch_frames in [1, 100]).
[[nodiscard]] Status ValidateFingertipContactConfig(const FingertipContactConfig& config);

class FingertipContact {
 public:
  /// Validates and stores the config, then Resets. On error the previous config is kept.
  [[nodiscard]] Status Configure(const FingertipContactConfig& config);
  /// A new grasp: no contact latched.
  void Reset();
  /// Measures the gaps of `pose`'s fingertips to `object`. A degenerate or empty hull gives no
  /// contact (every gap +inf). Always succeeds.
  void Update(const HandPose& pose, const ObjectHull& object);
  /// A frame without an object: no gaps, not touching, the touching run restarts (the latch
  /// is kept).
  void NoObject();

  [[nodiscard]] bool touching() const { return touching_; }
  /// Latched contact (see the file comment).
  [[nodiscard]] bool in_contact() const { return in_contact_; }
  /// Smallest gap (m; +inf without a hull or fingertips), and the fingertip that has it (-1).
  [[nodiscard]] float min_gap() const { return min_gap_; }
  [[nodiscard]] int nearest_tip() const { return nearest_; }
  [[nodiscard]] float gap(std::size_t tip) const {
    return tip < tips_ ? gaps_[tip] : kNoGap;
  }
  [[nodiscard]] std::size_t tips() const { return tips_; }
  [[nodiscard]] const FingertipContactConfig& config() const { return config_; }

  static constexpr float kNoGap = 1e30f;

 private:
  FingertipContactConfig config_;
  std::array<float, kMaxTips> gaps_{};
  std::size_t tips_ = 0;
  float min_gap_ = kNoGap;
  int nearest_ = -1;
  bool touching_ = false;
  bool in_contact_ = false;
  int run_ = 0;
};

}  // namespace gw
