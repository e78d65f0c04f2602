#pragma once
/// \file
/// Eigen-decomposition of a symmetric 3x3 matrix in double precision (cyclic Jacobi).
///
/// Jacobi rotations keep high relative accuracy for the small eigenvalues the curvature
/// (paper Eq. 9-11) and plane fits depend on; the float closed form does not (~1e-3 relative).
/// Errors: none (a non-finite input gives non-finite output). Complexity: O(1), at most
/// kMaxSweeps sweeps of 3 rotations (typically 4-6 sweeps). No memory.

#include <Eigen/Core>

namespace gw {

struct SymEigen3 {
  /// Ascending: values(0) <= values(1) <= values(2).
  Eigen::Vector3d values = Eigen::Vector3d::Zero();
  /// Column i: unit eigenvector of values(i).
  Eigen::Matrix3d vectors = Eigen::Matrix3d::Identity();
};

/// Eigenvalues (ascending) and orthonormal eigenvectors of the symmetric matrix `a` (only its
/// upper triangle is read).
[[nodiscard]] SymEigen3 SymmetricEigen3(const Eigen::Matrix3d& a);

/// Eigenvalues only (ascending); same algorithm without accumulating the rotations.
[[nodiscard]] Eigen::Vector3d SymmetricEigenvalues3(const Eigen::Matrix3d& a);

/// The unit eigenvector of the smallest eigenvalue of the symmetric matrix `a` (upper triangle
/// read): a normal by PCA, where only the direction matters. Closed form: the eigenvalues from
/// the trigonometric solution of the characteristic cubic (Smith 1961), then the largest of the
/// three cross products of the rows of a − λ_min·I. Where that product is tiny against the
/// matrix's scale (λ_min not separated from λ_mid by ~1e-6 of the spread: the direction is
/// ill-conditioned) it falls back to SymmetricEigen3, so the result is always an eigenvector of
/// λ_min to within what the gap allows (near a repeated root the closed form's λ_min is good to
/// ~sqrt(ε) of the spread: |a·v − λ_min·v| ≤ 1e-7·λ_max, tested). Sign: arbitrary. About a third
/// of SymmetricEigen3's cost.
/// Errors: none (a non-finite input gives non-finite output). O(1), no memory.
[[nodiscard]] Eigen::Vector3d SmallestEigenvector3(const Eigen::Matrix3d& a);

}  // namespace gw
