#include "grasp/shape_features.h"

#include <algorithm>
#include <cmath>

#include "geometry/solve_augmented.h"
#include "geometry/sym_eigen3.h"

namespace gw {

Status ComputeObjectFrame(std::span<const Point> points, const Eigen::Vector3f& viewpoint,
                          std::size_t min_points, ObjectFrame& out) {
  // Pass 1: centroid (double: object coordinates are ~1 m from the camera, extents ~1 cm).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const Point& pt : points) {
    if (pt.valid == 0) continue;
    if (!pt.p.allFinite()) return InvalidArgument("shape term: non-finite point");
    sum += pt.p.cast<double>();
    ++n;
  }
  if (n < min_points) {
    return Unavailable("shape term: %zu points, need %zu", n, min_points);
  }
  const Eigen::Vector3d c = sum / static_cast<double>(n);
  // Pass 2: covariance.
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point& pt : points) {
    if (pt.valid == 0) continue;
    const Eigen::Vector3d q = pt.p.cast<double>() - c;
    cov.noalias() += q * q.transpose();
  }
  cov /= static_cast<double>(n);
  const SymEigen3 eig = SymmetricEigen3(cov);
  if (!(eig.values(1) > 1e-12)) return Unavailable("shape term: degenerate (collinear) points");
  out.centroid = c;
  out.eigenvalues = eig.values;
  out.e0 = eig.vectors.col(0);
  out.e2 = eig.vectors.col(2);
  if (out.e0.dot(viewpoint.cast<double>() - c) < 0.0) out.e0 = -out.e0;
  out.e1 = out.e0.cross(out.e2);
  out.points = n;
  return Status::Ok();
}

Status ComputeShapeFeatures(std::span<const Point> points, const Eigen::Vector3f& viewpoint,
                            ShapeFeatures& out) {
  ObjectFrame f;
  GW_RETURN_IF_ERROR(ComputeObjectFrame(points, viewpoint, kMinShapePoints, f));
  const Eigen::Vector3d& c = f.centroid;
  const Eigen::Vector3d &e0 = f.e0, &e1 = f.e1, &e2 = f.e2;
  const std::size_t n = f.points;

  // Pass 3: normal equations of the quadric (Vandermonde rows [1 x y x² xy y²]).
  constexpr int kM = 6;
  double a[kM][kM + 1] = {};
  for (const Point& pt : points) {
    if (pt.valid == 0) continue;
    const Eigen::Vector3d q = pt.p.cast<double>() - c;
    const double x = e2.dot(q), y = e1.dot(q), z = e0.dot(q);
    const double row[kM] = {1.0, x, y, x * x, x * y, y * y};
    for (int r = 0; r < kM; ++r) {
      for (int k = r; k < kM; ++k) a[r][k] += row[r] * row[k];
      a[r][kM] += row[r] * z;
    }
  }
  for (int r = 0; r < kM; ++r) {
    for (int k = 0; k < r; ++k) a[r][k] = a[k][r];
  }
  // x, y are ~0.01–0.1 m, so the x²-terms' diagonal is ~1e-8–1e-4 of n: a relative test.
  double coef[kM] = {};
  if (!SolveAugmented<kM>(a, kM, 1e-14 * static_cast<double>(n), coef)) {
    return Unavailable("shape term: singular quadric fit");
  }
  const double bend = coef[3] + coef[5];
  const double twist = std::sqrt((coef[3] - coef[5]) * (coef[3] - coef[5]) + coef[4] * coef[4]);
  const double thickness = std::sqrt(std::max(0.0, f.eigenvalues(0)));
  if (!std::isfinite(bend) || !std::isfinite(twist)) {
    return Unavailable("shape term: singular quadric fit");
  }
  out.values = {static_cast<float>(bend), static_cast<float>(twist),
                static_cast<float>(thickness)};
  out.points = n;
  return Status::Ok();
}

}  // namespace gw
