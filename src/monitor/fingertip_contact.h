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
/// `fallback_radius`.
/// The hand filter's hole (Configure's hand_margin m > 0, the pipeline passes
/// hand_filter.margin): every point within r_t + m of a tip centre is marked as the hand's, so
/// P^O has a hole there. Where the surface beyond the hole is seen (the middle of a face, an
/// edge continuing past it) the hull spans it; at a corner, or near a silhouette where the face
/// beyond is not seen, the hull bevels across it with facets whose three vertices all lie on
/// the hole's rim (within r_t + m + kHoleTolerance of the tip), and such a bevel read a
/// touching finger's gap as ~6 mm (dev sessions: the sponge latch ~8 frames after the true
/// contact). Those rim facets are the edge of the hole, not the object's surface: the gap is
/// the max over the other facets (their planes extended under the finger); if every facet is
/// on the rim, over all. The indentation below keeps the all-facet distance.
/// touching = min_t gap_t <= touch_gap (this frame); in_contact() latches
/// after `touch_frames` consecutive touching frames and holds until Reset (one grasp): it marks
/// the paper's t0, the moment the hand starts acting on the object.
///
/// Indentation (a deformation signal next to the detector's): a fingertip sphere cannot be
/// inside a surface that has not moved, so a tip reading gap_t = −d < 0 says the object's
/// surface under it has given way by about d. The hull O spans the hole the finger's own
/// points leave in P^O (they are hand points), so near the tip it is where the surface was
/// around the finger; a dent hidden under the fingertip is measured even though no point of it
/// is seen. Only tips whose nearest facet faces `viewpoint` (the camera) count: a facet facing
/// away closes the hull over the unseen back of the object (a thumb behind a thin plate reads
/// several mm "inside" it). indentation() = the per-frame largest such depth (0 if none),
/// median of the last kIndentWindow frames (one frame of delay; a single noisy hull is
/// rejected). indenting() = indent_depth > 0 and indentation() > indent_depth. The hull's facets
/// lie on the outermost noisy points, ~2–3 σ_z outside the mean surface of a large seen face
/// (a 1.5 mm pinch of a plate read 3.5–4 mm); given the points, Update measures the depth from
/// the mean of the facet's face points around the tip instead (the facet's normal, the face's
/// mean offset), which the noise does not bias.
/// Memory: inline (kMaxTips floats). Complexity O(tips × hull facets). Never allocates.

#include <array>
#include <cstddef>
#include <span>

#include "core/status.h"
#include "geometry/point.h"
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
  /// m: indenting() when a seen fingertip is this far below its face's mean surface (median
  /// of kIndentWindow frames); 0 = off. 2 mm: about 2 σ_z at 0.8 m, below the 3 mm the truth
  /// calls deformed because the face points around the tip are partly dented too (sponge,
  /// brick dents are 1.2–1.8 cm wide), so the measure under-reads. Simulated dev sessions
  /// (seeds 1–9): a brick dent hidden under the fingertip gave brick sensitivity 0.940 ->
  /// 0.961 with no change of any specificity; 3 mm gave 0.958, the facet-only depth (no
  /// points) at 3.5 mm 0.972 but insole specificity 0.974 -> 0.946 (a 1.5 mm pinch read
  /// 3.5–4 mm).
  float indent_depth = 0.002f;
};

/// m: a hull vertex within (tip radius + hand margin + this) of a tip centre lies on the rim of
/// the hole the hand filter cut around that tip (the rim's points are voxel centroids, ~2 mm
/// apart, just outside r + margin).
inline constexpr float kHoleTolerance = 0.003f;
/// Frames of the indentation median (FingertipContact).
inline constexpr int kIndentWindow = 3;
/// m: points within this of a tip centre give its face's mean surface (a 12 mm fingertip, the
/// hand filter's 8 mm margin, and a ring of surface beyond them).
inline constexpr float kIndentRadius = 0.035f;
/// m: points within this behind the tip's facet plane belong to its face.
inline constexpr float kIndentFaceBand = 0.008f;
/// Fewest face points around a tip for its depth to count.
inline constexpr std::size_t kMinIndentPoints = 8;

/// kInvalidArgument naming the bad field (touch_gap in [-0.05, 0.05] m, fallback_radius in
/// [0, 0.1] m, touch_frames in [1, 100], indent_depth in [0, 0.05] m).
[[nodiscard]] Status ValidateFingertipContactConfig(const FingertipContactConfig& config);

class FingertipContact {
 public:
  /// Validates and stores the config and the hand filter's margin (m, in [0, 0.1]; 0 = no
  /// hole rule, see the file comment), then Resets. On error the previous config is kept.
  [[nodiscard]] Status Configure(const FingertipContactConfig& config, float hand_margin = 0.0f);
  /// A new grasp: no contact latched.
  void Reset();
  /// Measures the gaps of `pose`'s fingertips to `object`, and the indentation of the tips
  /// whose nearest facet faces `viewpoint` (same frame as the pose; the pipeline's camera is
  /// the origin). A degenerate or empty hull gives no contact (every gap +inf, indentation 0
  /// this frame). Always succeeds.
  void Update(const HandPose& pose, const ObjectHull& object,
              const Eigen::Vector3f& viewpoint = Eigen::Vector3f::Zero());
  /// The same with the object's points (P^O, whose hull `object` is): a tip's depth is then
  /// measured from the mean of the points of its facet's face around it (within kIndentRadius
  /// of the tip centre and kIndentFaceBand of the facet plane), not from the facet itself; a
  /// tip with fewer than kMinIndentPoints such points does not count. O(tips × (facets +
  /// points)).
  void Update(const HandPose& pose, const ObjectHull& object, std::span<const Point> points,
              const Eigen::Vector3f& viewpoint);
  /// A frame without an object: no gaps, not touching, the touching run restarts (the latch
  /// is kept), indentation 0 this frame.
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
  /// Whether tip's nearest facet faces the viewpoint (false without a hull).
  [[nodiscard]] bool seen(std::size_t tip) const { return tip < tips_ && seen_[tip]; }
  /// m, >= 0: median over the last kIndentWindow frames of the largest seen-tip depth inside
  /// O(t) (frames since Reset when fewer).
  [[nodiscard]] float indentation() const { return indentation_; }
  /// indent_depth > 0 and indentation() > indent_depth.
  [[nodiscard]] bool indenting() const {
    return config_.indent_depth > 0.0f && indentation_ > config_.indent_depth;
  }
  [[nodiscard]] const FingertipContactConfig& config() const { return config_; }

  static constexpr float kNoGap = 1e30f;

 private:
  FingertipContactConfig config_;
  float hand_margin_ = 0.0f;
  void PushIndentation(float depth);
  std::array<float, kMaxTips> gaps_{};
  std::array<bool, kMaxTips> seen_{};
  std::array<float, kMaxTips> bias_{};  // facet offset above the face's mean surface
  std::array<float, kIndentWindow> indent_window_{};
  int indent_head_ = 0;
  int indent_count_ = 0;
  float indentation_ = 0.0f;
  std::size_t tips_ = 0;
  float min_gap_ = kNoGap;
  int nearest_ = -1;
  bool touching_ = false;
  bool in_contact_ = false;
  int run_ = 0;
};

}  // namespace gw
