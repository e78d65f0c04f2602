#pragma once
/// \file
/// The paper's three volumes (Sec. 4.1, Eq. 12–14): ObjectHull O(t) = vol(conv(P^O)),
/// HandHull H(t) = vol(conv(P^H)) of the grasping hand, Intersection I(t) = vol(H ∩ O).
/// I(t)/O(t) is the "intersection level": how much of the object lies inside the hand; it drops
/// to 0 when the object leaves the hand.
///
/// A degenerate point set (flat hand, too few object points) is not an error here: its volume
/// is 0 and `degenerate()` says so. Memory: sized by Init. Complexity: quickhull's.

#include <Eigen/Core>
#include <span>

#include "core/arena.h"
#include "core/status.h"
#include "geometry/convex_intersection.h"
#include "geometry/point.h"
#include "geometry/quickhull.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

/// O(t): hull of the object points.
class ObjectHull {
 public:
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points);
  /// Errors: kResourceExhausted if `object` exceeds the capacity; kInvalidArgument for
  /// non-finite points. Degenerate sets give volume 0 and OK.
  [[nodiscard]] Status Update(std::span<const Point> object);
  [[nodiscard]] double volume() const { return volume_; }
  [[nodiscard]] bool degenerate() const { return degenerate_; }
  [[nodiscard]] const Eigen::Vector3f& centroid() const { return centroid_; }
  [[nodiscard]] const Quickhull& hull() const { return hull_; }

 private:
  Quickhull hull_;
  std::span<Eigen::Vector3f> positions_;
  Eigen::Vector3f centroid_ = Eigen::Vector3f::Zero();
  double volume_ = 0.0;
  bool degenerate_ = true;
};

/// H(t): the volume enclosed by the grasping hand, conv(P^H) with P^H the hand's grasping
/// geometry in the camera frame (HandPose):
///  - the palm (HandPose::palm) and the fingertips (HandPose::fingertips), the paper's points;
///  - the end points of the finger bones (HandPose::segments with `finger` set);
///  - the surface of every finger solid (HandPose::shapes with `finger` set): each end of a
///    capsule contributes kRingPoints points on the circle of its radius around the axis plus
///    the point one radius beyond the end along the axis; a sphere the ring about its shape z
///    plus its two poles. (The hull of these lies inside the solids' hull, at most
///    r (1 - cos(pi / kRingPoints)) = 0.134 r inside it along a cylinder and 0.35 r at a round
///    cap, which the ring and the pole stand for: 1.5 and 3.8 mm for 11 mm links.)
/// The palm link's own solids (palm body, wrist stub) and the links above it (wrist, forearm)
/// are not the grasping hand and are left out. With three fingertips and a palm only, H is a
/// thin tetrahedron that can miss a tall object held between the fingers; the finger links
/// close it around what the fingers hold.
/// centroid() is the mean of the palm and the fingertips (the hand's centre for the fall test of
/// grasp_evaluation.h), not of all of P^H, so it does not move with how many solids a hand has.
/// Memory: one Quickhull of kMaxPoints points (Quickhull::BytesPerPoint() each, ~400 KB of the
/// arena) plus kMaxPoints positions (12 B each), all at Init; nothing per Update.
/// Complexity of Update: O(points + shapes) to gather plus quickhull's O(n log n), n <= kMaxPoints.
class HandHull {
 public:
  /// Points per capsule end (and per sphere ring).
  static constexpr std::size_t kRingPoints = 6;
  /// Capacity: palm, fingertips, both ends of every segment, 2 * (kRingPoints + 1) per solid.
  static constexpr std::size_t kMaxPoints =
      1 + kMaxTips + 2 * kMaxJoints + 2 * (kRingPoints + 1) * kMaxShapes;

  /// Errors: the arena's kResourceExhausted; Quickhull::Init's.
  [[nodiscard]] Status Init(Arena& arena);
  /// Gathers P^H from `pose` and computes H. Errors (volume 0): kInvalidArgument for a
  /// non-finite point; kFailedPrecondition before Init. Degenerate P^H (coplanar, < 4 points)
  /// is OK with volume 0 and degenerate().
  /// Boxes among the shapes contribute their 8 corners (2 * (kRingPoints + 1) >= 8).
  [[nodiscard]] Status Update(const HandPose& pose);
  [[nodiscard]] double volume() const { return volume_; }
  [[nodiscard]] bool degenerate() const { return degenerate_; }
  [[nodiscard]] const Eigen::Vector3f& centroid() const { return centroid_; }
  [[nodiscard]] const Quickhull& hull() const { return hull_; }
  /// P^H of the last Update (size <= kMaxPoints).
  [[nodiscard]] std::span<const Eigen::Vector3f> points() const { return points_.first(num_points_); }

 private:
  Quickhull hull_;
  std::span<Eigen::Vector3f> points_;
  std::size_t num_points_ = 0;
  Eigen::Vector3f centroid_ = Eigen::Vector3f::Zero();
  double volume_ = 0.0;
  bool degenerate_ = true;
};

/// I(t) = vol(H ∩ O).
class Intersection {
 public:
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_object_points);
  /// 0 when either hull is degenerate.
  [[nodiscard]] Status Update(const HandHull& hand, const ObjectHull& object);
  [[nodiscard]] double volume() const { return volume_; }

 private:
  ConvexIntersection clip_;
  double volume_ = 0.0;
};

}  // namespace gw
