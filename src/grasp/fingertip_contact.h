#pragma once
/// \file
/// FingertipContact: does a fingertip touch the object? The gap between each fingertip sphere
/// and the object hull O(t) = conv(P^O) (Sec. 4.1), as the contact test that gates deformation.
///
/// Why not I/O: I = vol(H ∩ O), H the hull of the palm, fingertips and finger link solids
/// (HandHull, object_hull.h), is large long before contact for an object that reaches into the
/// hand's hull (a 10 cm glass is inside the hull of the open hand's tips and palm while the
/// open fingers are still centimetres away: I/O ≈ 0.2–0.3 with no finger touching).
/// The hull O spans the holes the fingers cut into P^O (hand points are not object points), so
/// near a fingertip it is the object's surface even where the finger hides it.
///
/// Per fingertip t with centre p_t and sphere radius r_t: gap_t = max_f (n_f·p_t + o_f) − r_t
/// over the hull facets f (outward planes). For a point outside a convex hull the largest facet
/// distance is a lower bound of the Euclidean distance, equal to it where the nearest hull
/// feature is a facet; inside, it is minus the depth (so a fingertip pressing in reads < 0).
/// r_t is the radius of the model's sphere centred on the tip origin (within 1 mm), else
/// `fallback_radius`.
/// The hand filter's hole (Configure's hand_margin m > 0, the pipeline passes
/// hand_filter.margin): every point within r_t + m of a tip centre is marked as the hand's, so
/// P^O has a hole there. Where the surface beyond the hole is seen (the middle of a face, an
/// edge continuing past it) the hull spans it; at a corner, or near a silhouette where the face
/// beyond is not seen, the hull bevels across it with facets whose three vertices all lie on
/// the hole's rim (within r_t + m + kHoleTolerance of the tip), and such a bevel read a
/// touching finger's gap as ~6 mm (the latch frames late). Those rim facets are the edge of the hole, not the object's surface: the gap is
/// the max over the other facets (their planes extended under the finger); if every facet is
/// on the rim, over all.
/// touching = min_t gap_t <= touch_gap, or a tip within touch_gap of the surface remembered
/// before contact (Update's `remembered`), this frame; touched() latches
/// after `touch_frames` consecutive touching frames and holds until Reset (one grasp): it marks
/// the paper's t0, the moment the hand starts acting on the object.
///
/// What the fingertips' depth past the object's remembered surface says (the indentation
/// channel) is FingertipIndentation's (fingertip_indentation.h), which reads these gaps.
/// Memory: inline (kMaxTips floats a few times). Complexity O(tips × hull facets). Never
/// allocates.

#include <array>
#include <cstddef>
#include <span>

#include "core/status.h"
#include "geometry/point.h"
#include "kinematics/forward_kinematics.h"
#include "grasp/object_hull.h"

namespace gw {

struct FingertipContactConfig {
  /// m: a fingertip whose sphere is within this of O(t) touches. Covers the hull's outward bias
  /// (its facets lie on the outermost noisy points, ~2σ of the depth noise ≈ 2 mm at 0.8 m).
  /// Wider, the latch (t0) comes frames before the fingertip touches and view changes of the
  /// last approach frames pulse as deformation (docs/decisions.md).
  float touch_gap = 0.003f;
  float fallback_radius = 0.012f;  ///< m: tip radius when the model has no tip sphere
  int touch_frames = 2;  ///< consecutive touching frames that latch touched(), 1..100
  /// m: FingertipIndentation::indenting() when a fingertip reaches this far past the object's
  /// remembered surface (fingertip_indentation.h); 0 = off. In the contact section because it
  /// is measured at the contacts; checked here with the rest of the section. 3 mm: the same
  /// physical threshold as deformation.threshold_mm (a rigid tip this far past where the
  /// surface was means the surface under it moved that far).
  float indent_depth = 0.003f;
};

/// m: a hull vertex within (tip radius + hand margin + this) of a tip centre lies on the rim of
/// the hole the hand filter cut around that tip (the rim's points are voxel centroids, ~2 mm
/// apart, just outside r + margin).
inline constexpr float kHoleTolerance = 0.003f;
/// kInvalidArgument naming the bad field (touch_gap in [-0.05, 0.05] m, fallback_radius in
/// [0, 0.1] m, touch_frames in [1, 100], indent_depth: ValidateIndentDepth).
[[nodiscard]] Status ValidateFingertipContactConfig(const FingertipContactConfig& config);
/// kInvalidArgument "contact.indent_depth ..." unless in [0, 0.05] m (also FingertipIndentation's).
[[nodiscard]] Status ValidateIndentDepth(float indent_depth);

class FingertipContact {
 public:
  /// Validates and stores the config and the hand filter's margin (m, in [0, 0.1]; 0 = no
  /// hole rule, see the file comment), then Resets. On error the previous config is kept.
  [[nodiscard]] Status Configure(const FingertipContactConfig& config, float hand_margin = 0.0f);
  /// A new grasp: no contact latched.
  void Reset();
  /// Measures the gaps of `pose`'s fingertips to `object` and updates the latch. A degenerate
  /// or empty hull gives no contact (every gap +inf). `remembered` (optional, one per tip, m):
  /// each tip's gap to the object's surface as remembered before contact
  /// (FingertipIndentation::RememberedGaps; kNoGap where none): a tip within touch_gap of it
  /// touches too — where the hand filter's hole and the hull's chord across a curved wall put
  /// the hull millimetres inside the surface under a finger (a 28 mm cup's chord across a 20 mm
  /// hole lies 8 mm in). Always succeeds.
  void Update(const HandPose& pose, const ObjectHull& object, std::span<const float> remembered = {});
  /// A frame without an object: no gaps, not touching, the touching run restarts (the latch
  /// is kept).
  void NoObject();

  [[nodiscard]] bool touching() const { return touching_; }
  /// Latched contact (see the file comment).
  [[nodiscard]] bool touched() const { return touched_; }
  /// Smallest gap (m; +inf without a hull or fingertips), and the fingertip that has it (-1).
  [[nodiscard]] float min_gap() const { return min_gap_; }
  [[nodiscard]] int nearest_tip() const { return nearest_; }
  [[nodiscard]] float gap(std::size_t tip) const {
    return tip < tips_ ? gaps_[tip] : kNoGap;
  }
  [[nodiscard]] std::size_t tips() const { return tips_; }
  /// This frame's hull had facets (gaps were measured).
  [[nodiscard]] bool measured() const { return measured_; }
  /// The tip's sphere radius this frame (m: the model's sphere at the tip, else fallback).
  [[nodiscard]] float radius(std::size_t tip) const { return tip < tips_ ? radii_[tip] : 0.0f; }
  /// The smaller of the tip's gap over all facets and its gap() (the hole rule's): how near it
  /// is to the object's hull by either reading (m; kNoGap without a hull).
  [[nodiscard]] float surface_gap(std::size_t tip) const { return tip < tips_ ? surface_gaps_[tip] : kNoGap; }
  [[nodiscard]] const FingertipContactConfig& config() const { return config_; }

  static constexpr float kNoGap = 1e30f;

 private:
  FingertipContactConfig config_;
  float hand_margin_ = 0.0f;
  std::array<float, kMaxTips> gaps_{};
  std::array<float, kMaxTips> surface_gaps_{};
  std::array<float, kMaxTips> radii_{};
  std::size_t tips_ = 0;
  float min_gap_ = kNoGap;
  int nearest_ = -1;
  bool measured_ = false;
  bool touching_ = false;
  bool touched_ = false;
  int run_ = 0;
};

}  // namespace gw
