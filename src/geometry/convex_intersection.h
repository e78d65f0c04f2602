#pragma once
/// \file
/// Exact volume of the intersection of two convex hulls, the paper's I = vol(H ∩ O) of the hand
/// hull H and the object hull O.
///
/// Method (clipping + divergence theorem): the boundary of A∩B is (∂A ∩ B) ∪ (∂B ∩ A). Every
/// triangle of A is clipped (Sutherland-Hodgman) by all facet planes of B and every triangle of B
/// by those of A; the volume is (1/6) Σ x0·(xi × xi+1) over the fan of each clipped, outward
/// oriented polygon. Where a facet of B lies in a facet plane of A with the same orientation, only
/// A's part is counted; opposite coplanar facets (touching hulls) cancel. Exact up to rounding:
/// no sampling, no approximation. Vertices within eps = 16 * DBL_EPSILON * max|coordinate| of a
/// plane count as on it. The result is clamped to [0, min(vol A, vol B)].
///
/// Complexity: O(F_A * F_B * k) (F = facet count <= 2n, k = clipped polygon size <= 3 + F,
/// typically < 10). Planes of one hull that do not cut the other's bounding box are skipped, a
/// plane with that box entirely outside returns 0 at once, and triangles outside the other's box
/// are rejected.
/// Memory: 32 bytes per facet of each hull for the shifted planes, plus polygon buffers of
/// (6 + 2 * max(max_points_a, max_points_b)) * 56 bytes: about 64 * max_a + 64 * max_b +
/// 112 * max(max_a, max_b) bytes. Nothing per call.

#include <Eigen/Core>
#include <cstddef>
#include <span>

#include "core/arena.h"
#include "core/status.h"
#include "geometry/quickhull.h"

namespace gw {

class ConvexIntersection {
 public:
  /// Sizes work memory for hulls with up to max_points_a / max_points_b input points (i.e. hulls
  /// from a Quickhull initialised with those capacities). Errors: the arena's
  /// kResourceExhausted. O(max_points_a + max_points_b).
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points_a, std::size_t max_points_b);

  /// Volume (m^3) of A∩B for two hulls already computed by Quickhull. 0 if either hull is
  /// degenerate (its last Compute failed, no facets), or if they are disjoint or only touch.
  /// Errors: kResourceExhausted if a hull has more facets than Init allowed for (a or b computed
  /// with a larger Quickhull); kFailedPrecondition if Init was not called with a real arena.
  /// Symmetric up to rounding. No allocation.
  [[nodiscard]] Result<double> Volume(const Quickhull& a, const Quickhull& b);

 private:
  struct Plane {
    Eigen::Vector3d n;
    double d;
  };
  struct Box {
    Eigen::Vector3d lo, hi;
  };

  // Adds 6 * (signed volume contribution) of src's triangles clipped by the planes `clip`.
  // `drop_same_coplanar`: discard pieces lying in a clip plane with the same orientation.
  Status Accumulate(const Quickhull& src, std::span<const Plane> clip, const Box& clip_box,
                    bool drop_same_coplanar, double& vol6);

  std::span<Plane> planes_a_, planes_b_;
  std::span<Eigen::Vector3d> poly0_, poly1_;
  std::span<double> dist_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double eps_ = 0.0;
};

}  // namespace gw
