#pragma once
/// \file
/// PCA surface-variation curvature (paper Eq. 9-11): covariance C of a neighbourhood, its
/// eigenvalues l0 <= l1 <= l2, curvature c = l0 / (l0 + l1 + l2) in [0, 1/3].

#include <Eigen/Core>
#include <cstddef>
#include <span>

#include "core/status.h"
#include "geometry/radius_search.h"

namespace gw {

/// Curvature of a neighbourhood given as points; covariance accumulated in double around the
/// mean; eigenvalues by a Jacobi symmetric 3x3 solver in double. Returns NaN for < 3 points.
/// Also NaN when all points coincide (l0 + l1 + l2 == 0) or a coordinate is non-finite.
/// Complexity O(pts.size()) (two passes); no memory.
[[nodiscard]] float PcaCurvature(std::span<const Eigen::Vector3f> pts);

/// For each point of index.points(): curvature over neighbours within r (including itself).
/// Points with fewer than min_neighbors neighbours get NaN in out. out.size() must equal
/// index.size(). Returns the number of finite values through *n_valid (may be null).
/// O(sum of neighbourhood sizes).
///
/// Points the index did not index (valid == 0 / non-finite) get NaN. The covariance is
/// accumulated in one pass in double on offsets from the query point (sum and sum of outer
/// products), which keeps it accurate for neighbourhoods far from the origin.
/// Errors (kInvalidArgument, out untouched): out.size() != index.size(); r not finite or < 0;
/// min_neighbors < 3 is treated as 3 (fewer points never define a curvature). No memory.
[[nodiscard]] Status ComputeCurvature(const RadiusSearch& index, float r, int min_neighbors,
                                      std::span<float> out, std::size_t* n_valid);

/// As ComputeCurvature, at arbitrary query points (e.g. a coarser subset of the indexed cloud):
/// out[i] = curvature of the indexed points within r of queries[i] (NaN: fewer than
/// min_neighbors, or queries[i] not valid/finite). out.size() must equal queries.size().
[[nodiscard]] Status ComputeCurvatureAt(const RadiusSearch& index, std::span<const Point> queries,
                                        float r, int min_neighbors, std::span<float> out,
                                        std::size_t* n_valid);

/// The curvature of a symmetric covariance matrix (only the upper triangle is read):
/// l0 / (l0 + l1 + l2) with a double Jacobi solver; NaN if the trace is not > 0.
[[nodiscard]] double CovarianceCurvature(const Eigen::Matrix3d& cov);

}  // namespace gw
