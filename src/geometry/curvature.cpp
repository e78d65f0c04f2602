#include "geometry/curvature.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "geometry/sym_eigen3.h"

namespace gw {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}  // namespace

double CovarianceCurvature(const Eigen::Matrix3d& cov) {
  const Eigen::Vector3d l = SymmetricEigenvalues3(cov);
  // Eq. 11; rounding can leave l0 slightly negative for a perfect plane: clamp to 0.
  const double l0 = l(0) > 0.0 ? l(0) : 0.0;
  const double sum = l0 + (l(1) > 0.0 ? l(1) : 0.0) + (l(2) > 0.0 ? l(2) : 0.0);
  if (!(sum > 0.0) || !std::isfinite(sum)) return std::numeric_limits<double>::quiet_NaN();
  return l0 / sum;
}

float PcaCurvature(std::span<const Eigen::Vector3f> pts) {
  if (pts.size() < 3) return kNaN;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : pts) mean += p.cast<double>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // Eq. 9 (the 1/n factor cancels in Eq. 11)
  for (const Eigen::Vector3f& p : pts) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  return static_cast<float>(CovarianceCurvature(cov));
}

Status ComputeCurvature(const RadiusSearch& index, float r, int min_neighbors,
                        std::span<float> out, std::size_t* n_valid) {
  if (out.size() != index.size()) {
    return InvalidArgument("ComputeCurvature: out has %zu values, index has %zu points",
                           out.size(), index.size());
  }
  return ComputeCurvatureAt(index, index.points(), r, min_neighbors, out, n_valid);
}

Status ComputeCurvatureAt(const RadiusSearch& index, std::span<const Point> queries, float r,
                          int min_neighbors, std::span<float> out, std::size_t* n_valid) {
  if (out.size() != queries.size()) {
    return InvalidArgument("ComputeCurvatureAt: out has %zu values, %zu queries", out.size(),
                           queries.size());
  }
  if (!std::isfinite(r) || r < 0.0f) {
    return InvalidArgument("ComputeCurvature: r must be finite and >= 0, got %g",
                           static_cast<double>(r));
  }
  const std::size_t min_n = min_neighbors < 3 ? 3 : static_cast<std::size_t>(min_neighbors);
  const std::span<const Point> pts = index.points();
  std::size_t finite = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    out[i] = kNaN;
    if (queries[i].valid == 0 || !queries[i].p.allFinite()) continue;
    const Eigen::Vector3f q = queries[i].p;
    std::size_t n = 0;
    double s[3] = {0, 0, 0};
    double ss[6] = {0, 0, 0, 0, 0, 0};  // xx xy xz yy yz zz
    index.ForEachNeighbor(q, r, [&](std::uint32_t j, float) {
      const Eigen::Vector3f& p = pts[j].p;
      const double dx = static_cast<double>(p.x()) - static_cast<double>(q.x());
      const double dy = static_cast<double>(p.y()) - static_cast<double>(q.y());
      const double dz = static_cast<double>(p.z()) - static_cast<double>(q.z());
      s[0] += dx;
      s[1] += dy;
      s[2] += dz;
      ss[0] += dx * dx;
      ss[1] += dx * dy;
      ss[2] += dx * dz;
      ss[3] += dy * dy;
      ss[4] += dy * dz;
      ss[5] += dz * dz;
      ++n;
    });
    if (n < min_n) continue;
    // n * C = sum d d^T - (sum d)(sum d)^T / n, d = p - q (shift-invariant, Eq. 9).
    const double inv_n = 1.0 / static_cast<double>(n);
    Eigen::Matrix3d c;
    c(0, 0) = ss[0] - s[0] * s[0] * inv_n;
    c(0, 1) = ss[1] - s[0] * s[1] * inv_n;
    c(0, 2) = ss[2] - s[0] * s[2] * inv_n;
    c(1, 1) = ss[3] - s[1] * s[1] * inv_n;
    c(1, 2) = ss[4] - s[1] * s[2] * inv_n;
    c(2, 2) = ss[5] - s[2] * s[2] * inv_n;
    c(1, 0) = c(0, 1);
    c(2, 0) = c(0, 2);
    c(2, 1) = c(1, 2);
    const double curv = CovarianceCurvature(c);
    if (std::isfinite(curv)) {
      out[i] = static_cast<float>(curv);
      ++finite;
    }
  }
  if (n_valid != nullptr) *n_valid = finite;
  return Status::Ok();
}

}  // namespace gw
