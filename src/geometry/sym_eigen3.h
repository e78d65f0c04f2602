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

}  // namespace gw
