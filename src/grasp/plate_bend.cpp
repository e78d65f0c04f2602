#include "grasp/plate_bend.h"

#include <algorithm>
#include <cmath>

#include "core/small_median.h"
#include "geometry/solve_augmented.h"
#include "grasp/shape_features.h"

namespace gw {

Status ValidatePlateBendConfig(const PlateBendConfig& c) {
  if (!(c.threshold >= 0.0f && c.threshold <= 0.05f)) {
    return InvalidArgument("plate.bend must be in [0, 0.05] m, got %g", static_cast<double>(c.threshold));
  }
  return Status::Ok();
}

bool PlateBend::Fit(std::span<const Point> points, std::span<const Eigen::Vector3f> tips,
                    float exclusion, Quadratic& q) const {
  // Normal equations of z = a0 + a1 x + a2 x²: the moments of x up to 4 and of z x^k up to 2.
  std::array<double, 5> sx{};
  std::array<double, 3> sz{};
  std::size_t n = 0;
  const float ex2 = exclusion * exclusion;
  for (const Point& pt : points) {
    if (pt.valid == 0 || !pt.p.allFinite()) continue;
    bool near_tip = false;
    for (const Eigen::Vector3f& t : tips) near_tip = near_tip || (pt.p - t).squaredNorm() < ex2;
    if (near_tip) continue;
    const Eigen::Vector3d r = pt.p.cast<double>() - centre_;
    const double x = e2_.dot(r), z = e0_.dot(r);
    double xk = 1.0;
    for (std::size_t k = 0; k < 5; ++k) {
      sx[k] += xk;
      if (k < 3) sz[k] += z * xk;
      xk *= x;
    }
    ++n;
  }
  if (n < kMinPlatePoints) return false;
  double a[3][4];
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) a[i][k] = sx[static_cast<std::size_t>(i + k)];
    a[i][3] = sz[static_cast<std::size_t>(i)];
  }
  // Singular: every point at (nearly) one or two x (a plate seen edge-on, a sliver).
  double x[3] = {};
  if (!SolveAugmented<3>(a, 3, 1e-14 * static_cast<double>(n), x)) return false;
  for (std::size_t k = 0; k < 3; ++k) {
    if (!std::isfinite(x[k])) return false;
    q[k] = x[k];
  }
  return true;
}

void PlateBend::FixFrame(std::span<const Point> points, const Eigen::Vector3f& viewpoint) {
  ObjectFrame f;
  // Too few points, collinear ones or a non-finite one: no frame from this frame.
  if (!ComputeObjectFrame(points, viewpoint, kMinPlatePoints, f).ok()) return;
  centre_ = f.centroid;
  e0_ = f.e0;
  e2_ = f.e2;
  plate_ = std::sqrt(std::max(0.0, f.eigenvalues(0))) < kPlateRatio * std::sqrt(f.eigenvalues(1));
  x_min_ = 0.0;
  x_max_ = 0.0;
  have_frame_ = true;
}

void PlateBend::Push(float d) {
  window_[static_cast<std::size_t>(window_head_)] = d;
  window_head_ = (window_head_ + 1) % 3;
  if (window_count_ < 3) ++window_count_;
  std::array<float, 3> v = window_;  // the first window_count_ entries are the frames seen
  displacement_ = SmallMedian(v.data(), window_count_);
}

void PlateBend::Update(std::span<const Point> points, std::span<const Eigen::Vector3f> tips,
                       const Eigen::Vector3f& viewpoint, bool frozen) {
  if (!have_frame_) {
    if (frozen) return;  // the frame and the reference are from before the latch only
    FixFrame(points, viewpoint);
    if (!have_frame_) return;
  }
  if (!plate_) return;
  if (!frozen) {
    for (const Point& pt : points) {
      if (pt.valid == 0 || !pt.p.allFinite()) continue;
      const double x = e2_.dot(pt.p.cast<double>() - centre_);
      x_min_ = std::min(x_min_, x);
      x_max_ = std::max(x_max_, x);
    }
    Quadratic q{};
    if (!Fit(points, {}, 0.0f, q)) return;
    for (std::size_t k = 0; k < 3; ++k) reference_sum_[k] += q[k];
    ++reference_count_;
    return;
  }
  if (reference_count_ == 0) return;
  Quadratic q{};
  if (!Fit(points, tips, kTipExclusion, q)) return;
  Quadratic d{};
  for (std::size_t k = 0; k < 3; ++k) d[k] = q[k] - reference_sum_[k] / reference_count_;
  const auto at = [&d](double x) { return std::fabs(d[0] + x * (d[1] + x * d[2])); };
  double worst = std::max(at(x_min_), at(x_max_));
  if (d[2] != 0.0) {
    const double vertex = -d[1] / (2.0 * d[2]);
    if (vertex > x_min_ && vertex < x_max_) worst = std::max(worst, at(vertex));
  }
  Push(static_cast<float>(worst));
}

}  // namespace gw
