#pragma once
/// \file
/// Dominant-plane fit (e.g. the table under the object) by seeded RANSAC plus least squares.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "geometry/point.h"

namespace gw {

/// normal·p + d = 0, |normal| = 1.
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0;
};

struct RansacConfig {
  int iterations = 100;
  float threshold = 0.01f;  ///< inlier band half-width (m)
  std::uint32_t seed = 1;
  std::size_t min_inliers = 50;
  /// Hypotheses are scored, and the least-squares refits computed, on an evenly strided subset
  /// of at most this many points (0 = all); the reported inlier count uses every point. 2048
  /// points rank candidate planes by inlier fraction to about 1 % and fix the refit plane far
  /// more tightly than the inlier band.
  std::size_t max_score_points = 2048;
  /// Adaptive termination: stop once an all-inlier sample has been drawn with this probability
  /// given the best inlier fraction so far (`iterations` stays the maximum). 0 = always run
  /// `iterations`. A table holding 80 % of the crop needs 10 samples at 0.999.
  float confidence = 0.999f;
};

/// Deterministic (seeded xorshift) RANSAC on valid points, then least-squares refit on the
/// inliers (smallest eigenvector of the inlier covariance, double). kUnavailable if fewer than
/// min_inliers inliers or < 3 points; kInvalidArgument for bad config. *inliers (may be null) =
/// inlier count of the refit plane.
///
/// Usable points: valid != 0 and finite. Inlier: |normal·p + d| <= threshold. Each iteration
/// samples 3 distinct usable points (rejection sampling over indices, capped, so a mostly-invalid
/// organized cloud costs O(n / n_usable) per draw); collinear samples are skipped. The best
/// hypothesis (most inliers, first on ties) is refitted, and the refit is repeated on its own
/// inliers (at most 3 rounds in all) while that does not lose inliers. The returned normal is
/// oriented toward the camera origin (d >= 0). The seed is mixed (splitmix) so seed 0 is fine.
/// Errors: kInvalidArgument for iterations < 1 or threshold not finite and > 0; kUnavailable as
/// above or when every sample was degenerate (e.g. all points collinear). *inliers is written
/// (0 if no plane) whenever the config is valid.
/// Complexity O((iterations + 9) * n); no memory.
[[nodiscard]] Result<Plane> FitPlaneRansac(std::span<const Point> pts, const RansacConfig& cfg,
                                           std::size_t* inliers);

}  // namespace gw
