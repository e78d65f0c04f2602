#pragma once
/// \file
/// ShapeFeatures: whole-object shape features of P^O in the object's own frame, the detector's
/// second channel next to the curvature-histogram signature (deformation_detector.h).
///
/// Why: the histogram of LOCAL PCA curvature (Eq. 9–10, r = 2.5 cm) cannot see a deformation
/// whose curvature is far below the sensor noise at that radius, e.g. a 25 cm plate bent by
/// 3 mm at its ends (radius ~2.6 m: c ≈ r²/(24R²) ≈ 4e-6 against a noise of ~2.5e-3). Over the
/// whole object the same bend is large: fitted as a quadric it is ~10x the fit's noise.
///
/// Object frame: centroid and PCA of P^O (covariance eigenvectors e0 ≤ e1 ≤ e2); the normal
/// axis e0 is turned towards `viewpoint` (the camera, the origin of the camera frame), e2 is the
/// major axis, e1 = e0 × e2. In that frame (x, y, z) = (e2·q, e1·q, e0·q), q = p − centroid,
/// the least-squares quadric  z = a0 + a1 x + a2 y + a3 x² + a4 xy + a5 y²  is fitted (normal
/// equations in double, partial-pivot elimination). Features (all invariant to a rigid motion
/// of the object and to the sign and in-plane rotation of the axes):
///   [0] bend        a3 + a5                         (1/m; trace of the quadric's Hessian / 2)
///   [1] twist       sqrt((a3 − a5)² + a4²)          (1/m; anisotropic part of the Hessian / 2)
///   [2] thickness   sqrt(λ0)                         (m; RMS extent along the normal axis)
/// For a plate w(x) = A (x/h)² sampled uniformly on [−h, h] × [−b, b]: bend = twist = A/h²,
/// thickness² = A²·4/45 (the variance of A u², u uniform on [−1, 1]) when the plate is thin.
/// Memory: none (a few hundred bytes of stack). Complexity O(n). Allocation-free.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <span>

#include "core/status.h"
#include "geometry/point.h"

namespace gw {

inline constexpr int kShapeFeatures = 3;

struct ShapeFeatures {
  std::array<float, kShapeFeatures> values{};
  std::size_t points = 0;  ///< points used (valid points of the input)
};

/// Minimum number of points for a quadric fit (6 unknowns, with margin).
inline constexpr std::size_t kMinShapePoints = 24;

/// The object frame above: centroid c, covariance eigenvalues λ0 <= λ1 <= λ2 and axes (e0
/// turned towards the viewpoint, e2 the major axis, e1 = e0 × e2), in double.
struct ObjectFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Vector3d e0 = Eigen::Vector3d::Zero(), e1 = Eigen::Vector3d::Zero(), e2 = Eigen::Vector3d::Zero();
  std::size_t points = 0;  ///< valid points used
};

/// The object frame of `points` (valid == 0 skipped) seen from `viewpoint`. Errors:
/// kInvalidArgument for a non-finite valid point; kUnavailable for fewer than `min_points`
/// valid points or collinear ones (λ1 <= 1e-12). `out` is written only on success. Two passes,
/// O(n); allocation-free. Shared by ComputeShapeFeatures and PlateBend.
[[nodiscard]] Status ComputeObjectFrame(std::span<const Point> points, const Eigen::Vector3f& viewpoint,
                                        std::size_t min_points, ObjectFrame& out);

/// Computes the features of `points` (entries with valid == 0 are skipped) seen from
/// `viewpoint` (same frame as the points). Errors: kUnavailable for fewer than kMinShapePoints
/// valid points or a degenerate set (collinear: no plane, or a singular quadric system);
/// kInvalidArgument for a non-finite point. `out` is written only on success.
[[nodiscard]] Status ComputeShapeFeatures(std::span<const Point> points,
                                          const Eigen::Vector3f& viewpoint, ShapeFeatures& out);

}  // namespace gw
