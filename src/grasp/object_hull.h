#pragma once
/// \file
/// The paper's three volumes (Sec. 4.1, Eq. 12–14): ObjectHull O(t) = vol(conv(P^O)),
/// HandHull H(t) = vol(conv(fingertips ∪ palm)), Intersection I(t) = vol(H ∩ O).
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

/// H(t): hull of the fingertips and the palm.
class HandHull {
 public:
  [[nodiscard]] Status Init(Arena& arena);
  [[nodiscard]] Status Update(const HandPose& pose);
  [[nodiscard]] double volume() const { return volume_; }
  [[nodiscard]] bool degenerate() const { return degenerate_; }
  [[nodiscard]] const Eigen::Vector3f& centroid() const { return centroid_; }
  [[nodiscard]] const Quickhull& hull() const { return hull_; }

 private:
  Quickhull hull_;
  Eigen::Vector3f points_[kMaxTips + 1];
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
