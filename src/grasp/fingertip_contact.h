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
/// on the rim, over all.
/// touching = min_t gap_t <= touch_gap (this frame); in_contact() latches
/// after `touch_frames` consecutive touching frames and holds until Reset (one grasp): it marks
/// the paper's t0, the moment the hand starts acting on the object.
///
/// Indentation (a deformation signal next to the detector's): a rigid fingertip cannot reach
/// past a surface that has not moved, so a tip whose sphere reaches d past where the object's
/// surface WAS says that surface has given way by about d — also where the dent is hidden under
/// the finger and no point of it is seen. "Where it was" is remembered per tip before contact
/// (the object is motionless until the hand acts on it, the paper's t0): while in_contact() is
/// not latched, every frame in which a tip is within kSurfaceRange of O(t), the object points
/// within kRememberRadius of its centre go into the tip's SurfaceMemory (surface_memory.h:
/// 3 mm cells, each the mean of its points over the frames, which averages the depth noise
/// down). From the latch on the memories are frozen, and a tip's depth is r_t − the distance
/// from its centre to the remembered surface (SurfaceMemory::SurfaceDistance: the plane of the
/// cells under it, not the nearest cell, which noise biases towards the tip), counted while the
/// tip is on the object now (its gap to O(t), all facets or the hole rule's, at most
/// kNearSurface: a tip that has left the object says nothing). After the
/// latch the depth uses no current depth pixels, only the joint angles (forward kinematics)
/// and the averaged memory, so it has little noise: no temporal filter is needed. A tip on the
/// unseen back of the object has no memory there and reads nothing. indentation() = the
/// largest such depth over the tips (0 if none, or before the latch); indenting() =
/// indent_depth > 0 and indentation() > indent_depth. Only the Update with the object's points
/// remembers. What it cannot tell: an object pushed or slid rigidly by a tip reads as a dent of
/// the distance it moved (the pipeline ends deformation at contact loss).
/// Memory: inline, a SurfaceMemory per tip (kMaxTips × 10 KB). Complexity O(tips × (hull
/// facets + points + kSurfaceCells)). Never allocates.

#include <array>
#include <cstddef>
#include <span>

#include "core/status.h"
#include "geometry/point.h"
#include "kinematics/forward_kinematics.h"
#include "grasp/object_hull.h"
#include "grasp/surface_memory.h"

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
  /// m: indenting() when a fingertip reaches this far past the object's remembered surface
  /// (file comment); 0 = off. 2 mm: below the 3 mm the simulator's truth calls deformed, as a
  /// pulse is one frame old when the FSM confirms it. Simulated dev sessions (seeds 1–9),
  /// sensitivity sponge / brick / insole: 1.5 mm 0.990 / 0.990 / 1.000 (insole specificity
  /// 0.927 -> 0.924), 2 mm 0.986 / 0.988 / 0.997, 3 mm 0.978 / 0.962 / 0.991; the face-mean
  /// depth this replaced (the current frame's face around the tip, which the sponge's wide
  /// dent moves too) gave 0.951 / 0.959 / 0.989.
  float indent_depth = 0.002f;
};

/// m: a hull vertex within (tip radius + hand margin + this) of a tip centre lies on the rim of
/// the hole the hand filter cut around that tip (the rim's points are voxel centroids, ~2 mm
/// apart, just outside r + margin).
inline constexpr float kHoleTolerance = 0.003f;
/// m: before contact a tip within this of O(t) (its gap) remembers the surface around it.
inline constexpr float kSurfaceRange = 0.03f;
/// m: the points within this of a tip centre are remembered (its 12 mm sphere plus the surface
/// it will touch, seen from up to kSurfaceRange away).
inline constexpr float kRememberRadius = 0.04f;
/// m: after contact a tip counts while its gap to O(t) is at most this (a pressing tip reads a
/// few mm outside the hull where a facet bevels across the hole around it, ~6 mm at most).
inline constexpr float kNearSurface = 0.012f;

/// kInvalidArgument naming the bad field (touch_gap in [-0.05, 0.05] m, fallback_radius in
/// [0, 0.1] m, touch_frames in [1, 100], indent_depth in [0, 0.05] m).
[[nodiscard]] Status ValidateFingertipContactConfig(const FingertipContactConfig& config);

class FingertipContact {
 public:
  /// Validates and stores the config and the hand filter's margin (m, in [0, 0.1]; 0 = no
  /// hole rule, see the file comment), then Resets. On error the previous config is kept.
  [[nodiscard]] Status Configure(const FingertipContactConfig& config, float hand_margin = 0.0f);
  /// A new grasp: no contact latched, no surface remembered.
  void Reset();
  /// Measures the gaps of `pose`'s fingertips to `object`, and after the latch the tips'
  /// depths past their remembered surfaces (file comment). `viewpoint` (same frame as the pose;
  /// the pipeline's camera is the origin) orients the remembered planes. A degenerate or empty
  /// hull gives no contact (every gap +inf, indentation 0 this frame). Always succeeds.
  void Update(const HandPose& pose, const ObjectHull& object,
              const Eigen::Vector3f& viewpoint = Eigen::Vector3f::Zero());
  /// The same with the object's points (P^O, whose hull `object` is): before the latch they are
  /// remembered around the tips near the object. O(tips × (facets + points + kSurfaceCells)).
  void Update(const HandPose& pose, const ObjectHull& object, std::span<const Point> points,
              const Eigen::Vector3f& viewpoint);
  /// A frame without an object: no gaps, not touching, the touching run restarts (the latch
  /// and the remembered surfaces are kept), indentation 0 this frame.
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
  /// The surface remembered around tip (empty for tip >= kMaxTips), and the tip's depth past
  /// it this frame (m; 0 while it does not count, see the file comment).
  [[nodiscard]] const SurfaceMemory& memory(std::size_t tip) const {
    return memory_[tip < kMaxTips ? tip : 0];
  }
  [[nodiscard]] float depth(std::size_t tip) const { return tip < tips_ ? depths_[tip] : 0.0f; }
  /// m, >= 0: the largest tip depth past its remembered surface this frame (0 before the latch).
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
  std::array<float, kMaxTips> gaps_{};
  std::array<float, kMaxTips> depths_{};
  std::array<SurfaceMemory, kMaxTips> memory_{};
  float indentation_ = 0.0f;
  std::size_t tips_ = 0;
  float min_gap_ = kNoGap;
  int nearest_ = -1;
  bool touching_ = false;
  bool in_contact_ = false;
  int run_ = 0;
};

}  // namespace gw
