#pragma once
/// \file
/// FingertipIndentation: how far a fingertip reaches past where the object's surface was (a
/// deformation channel next to the detector's, deformation_decision.h). A rigid fingertip cannot reach
/// past a surface that has not moved, so a tip whose sphere reaches d past where the object's
/// surface WAS says that surface has given way by about d — also where the dent is hidden under
/// the finger and no point of it is seen. "Where it was" is remembered per tip before contact
/// (the object is motionless until the hand acts on it, the paper's t0): while the contact
/// latch (FingertipContact::touched) is not set, every frame in which a tip is within kSurfaceRange of O(t), the object points
/// within kRememberRadius of its centre go into the tip's SurfaceMemory (surface_memory.h:
/// 3 mm cells, each the mean of its points over the frames, which averages the depth noise
/// down). From the latch on the memories are frozen, and a tip's depth is r_t − the distance
/// from its centre to the remembered surface (SurfaceMemory::SurfaceDistance: the plane of the
/// cells under it, not the nearest cell, which noise biases towards the tip), counted while the
/// tip is on the object now (FingertipContact::surface_gap at most kNearSurface: a tip that has left the object says nothing). After the
/// latch the depth uses no current depth pixels, only the joint angles (forward kinematics)
/// and the averaged memory, so it has little noise: no temporal filter is needed. A tip on the
/// unseen back of the object has no memory there and reads nothing. indentation() = the
/// largest such depth over the tips (0 if none, or before the latch); indenting() =
/// indent_depth > 0 and indentation() > indent_depth. What it cannot tell: an object pushed or slid rigidly by a tip reads as a dent of
/// the distance it moved (the pipeline ends deformation at contact loss).
/// Memory: inline, a SurfaceMemory per tip (kMaxTips × 10 KB). Complexity O(tips × (points +
/// kSurfaceCells)). Never allocates.

#include <array>
#include <cstddef>
#include <span>

#include "core/status.h"
#include "geometry/point.h"
#include "grasp/fingertip_contact.h"
#include "grasp/surface_memory.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

/// m: before contact a tip within this of O(t) (its gap) remembers the surface around it.
inline constexpr float kSurfaceRange = 0.03f;
/// m: the points within this of a tip centre are remembered (its 12 mm sphere plus the surface
/// it will touch, seen from up to kSurfaceRange away).
inline constexpr float kRememberRadius = 0.04f;
/// m: after contact a tip counts while its gap to O(t) is at most this (a pressing tip reads a
/// few mm outside the hull where a facet bevels across the hole around it, ~6 mm at most).
inline constexpr float kNearSurface = 0.012f;


class FingertipIndentation {
 public:
  /// `indent_depth` (m, in [0, 0.05]; 0 = measured, never indenting), then Resets.
  /// kInvalidArgument out of range (the previous value is kept).
  [[nodiscard]] Status Configure(float indent_depth);
  /// A new grasp: no surface remembered.
  void Reset();
  /// One frame, after `contact` was updated with it. `latched`: the contact latch as it was
  /// before that update (the frame that latches still remembers). Before the latch the object's
  /// points (P^O) around the tips near the object are remembered; after it, each tip's depth
  /// past its remembered surface is measured. `viewpoint` (the pose's frame; the pipeline's
  /// camera is the origin) orients the remembered planes. Always succeeds.
  void Update(const HandPose& pose, const FingertipContact& contact, bool latched, std::span<const Point> points,
              const Eigen::Vector3f& viewpoint);
  /// A frame without an object: indentation 0 this frame (the memories are kept).
  void NoObject();
  /// Per tip of `pose` (at most out.size()): the gap (m) between its sphere (radius from
  /// `contact`'s last Update, else `fallback_radius`) and its remembered surface
  /// (SurfaceMemory::SurfaceDistance − radius), FingertipContact::kNoGap where nothing is
  /// remembered. Writes min(tips, out.size()) values and returns that count. O(tips × kSurfaceCells).
  std::size_t RememberedGaps(const HandPose& pose, const FingertipContact& contact, float fallback_radius,
                             const Eigen::Vector3f& viewpoint, std::span<float> out) const;

  /// The surface remembered around tip (tip >= kMaxTips: tip 0's).
  [[nodiscard]] const SurfaceMemory& memory(std::size_t tip) const { return memory_[tip < kMaxTips ? tip : 0]; }
  /// The tip's depth past its remembered surface this frame (m; 0 while it does not count).
  [[nodiscard]] float depth(std::size_t tip) const { return tip < kMaxTips ? depths_[tip] : 0.0f; }
  /// m, >= 0: the largest tip depth this frame (0 before the latch).
  [[nodiscard]] float indentation() const { return indentation_; }
  /// indent_depth > 0 and indentation() > indent_depth.
  [[nodiscard]] bool indenting() const { return indent_depth_ > 0.0f && indentation_ > indent_depth_; }
  [[nodiscard]] float indent_depth() const { return indent_depth_; }

 private:
  float indent_depth_ = 0.002f;
  std::array<float, kMaxTips> depths_{};
  std::array<SurfaceMemory, kMaxTips> memory_{};
  float indentation_ = 0.0f;
};

}  // namespace gw
