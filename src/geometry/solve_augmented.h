#pragma once
/// \file
/// Small dense linear systems in double: Gaussian elimination with partial pivoting on an
/// augmented matrix [A | b] held in a fixed-size array — the normal equations of the project's
/// least-squares fits (Signature's polynomial, ShapeFeatures' quadric, PlateBend's quadratic).
/// Errors: none; a pivot not above `min_pivot` in magnitude means singular at that scale
/// (returns false). Complexity O(m³). Memory: none beyond the caller's arrays; never allocates.

#include <cmath>

namespace gw {

/// Solves the m×m system in the first m rows of `a` (columns 0..m−1 are A, column m is b), in
/// place (a is overwritten), into x[0..m). Returns false, x untouched, if a column's largest
/// remaining entry is not above `min_pivot` in magnitude; 1 <= m <= N.
template <int N>
[[nodiscard]] bool SolveAugmented(double (&a)[N][N + 1], int m, double min_pivot, double (&x)[N]) {
  for (int col = 0; col < m; ++col) {
    int piv = col;
    for (int r = col + 1; r < m; ++r) {
      if (std::fabs(a[r][col]) > std::fabs(a[piv][col])) piv = r;
    }
    if (!(std::fabs(a[piv][col]) > min_pivot)) return false;
    if (piv != col) {
      for (int c = 0; c <= m; ++c) {
        const double t = a[col][c];
        a[col][c] = a[piv][c];
        a[piv][c] = t;
      }
    }
    for (int r = col + 1; r < m; ++r) {
      const double f = a[r][col] / a[col][col];
      for (int c = col; c <= m; ++c) a[r][c] -= f * a[col][c];
    }
  }
  for (int r = m - 1; r >= 0; --r) {
    double s = a[r][m];
    for (int c = r + 1; c < m; ++c) s -= a[r][c] * x[c];
    x[r] = s / a[r][r];
  }
  return true;
}

}  // namespace gw
