#include "geometry/plane_ransac.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geometry/sym_eigen3.h"

namespace gw {

namespace {

bool Usable(const Point& p) { return p.valid != 0 && p.p.allFinite(); }

class XorShift32 {
 public:
  explicit XorShift32(std::uint32_t seed) {
    // splitmix64 finaliser: spreads any seed (including 0) to a non-zero state.
    std::uint64_t z = static_cast<std::uint64_t>(seed) + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    state_ = static_cast<std::uint32_t>(z) | 1u;
  }
  std::uint32_t Next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  /// Uniform-ish in [0, n) (multiply-shift; bias < n / 2^32).
  std::size_t Below(std::size_t n) {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(Next()) * n) >> 32);
  }

 private:
  std::uint32_t state_;
};

// Signed distances are evaluated in double from float inputs so a refit plane far from the
// origin does not lose the mm-level threshold to cancellation.
struct PlaneD {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
};

std::size_t CountInliers(std::span<const Point> pts, const PlaneD& pl, double threshold,
                         std::size_t stride = 1) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    const Point& p = pts[i];
    if (!Usable(p)) continue;
    count += std::abs(pl.n.dot(p.p.cast<double>()) + pl.d) <= threshold ? 1u : 0u;
  }
  return count;
}

constexpr int kMaxRefits = 3;

// The least-squares plane of the points within `threshold` of `band`: through their mean, normal
// = eigenvector of the smallest eigenvalue of their covariance (two passes, double). Oriented
// toward the camera origin (d >= 0). Precondition: at least one such point.
PlaneD Refit(std::span<const Point> pts, const PlaneD& band, double threshold, std::size_t stride) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t m = 0;
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    const Point& p = pts[i];
    if (!Usable(p)) continue;
    const Eigen::Vector3d x = p.p.cast<double>();
    if (std::abs(band.n.dot(x) + band.d) > threshold) continue;
    mean += x;
    ++m;
  }
  if (m == 0) return band;
  mean /= static_cast<double>(m);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    const Point& p = pts[i];
    if (!Usable(p)) continue;
    const Eigen::Vector3d x = p.p.cast<double>();
    if (std::abs(band.n.dot(x) + band.d) > threshold) continue;
    const Eigen::Vector3d dx = x - mean;
    cov.noalias() += dx * dx.transpose();
  }
  const SymEigen3 eig = SymmetricEigen3(cov);
  PlaneD out;
  out.n = eig.vectors.col(0).normalized();
  out.d = -out.n.dot(mean);
  if (out.d < 0.0) {
    out.n = -out.n;
    out.d = -out.d;
  }
  return out;
}

}  // namespace

Result<Plane> FitPlaneRansac(std::span<const Point> pts, const RansacConfig& cfg,
                             std::size_t* inliers) {
  if (cfg.iterations < 1) {
    return InvalidArgument("FitPlaneRansac: iterations must be >= 1, got %d", cfg.iterations);
  }
  if (!std::isfinite(cfg.threshold) || cfg.threshold <= 0.0f) {
    return InvalidArgument("FitPlaneRansac: threshold must be finite and > 0, got %g",
                           static_cast<double>(cfg.threshold));
  }
  if (inliers != nullptr) *inliers = 0;
  std::size_t n_usable = 0;
  for (const Point& p : pts) n_usable += Usable(p) ? 1u : 0u;
  if (n_usable < 3) return Unavailable("FitPlaneRansac: %zu usable points (< 3)", n_usable);

  const double threshold = cfg.threshold;
  // Rejection sampling of usable indices: expected pts.size()/n_usable draws; the cap makes the
  // failure probability per draw (1 - n_usable/n)^cap negligible.
  const std::size_t max_draws = 64 * (pts.size() / n_usable + 1);
  XorShift32 rng(cfg.seed);
  auto draw = [&](std::size_t* out) {
    for (std::size_t k = 0; k < max_draws; ++k) {
      const std::size_t i = rng.Below(pts.size());
      if (Usable(pts[i])) {
        *out = i;
        return true;
      }
    }
    return false;
  };

  const std::size_t stride =
      cfg.max_score_points == 0
          ? 1
          : std::max<std::size_t>(1, (pts.size() + cfg.max_score_points - 1) / cfg.max_score_points);
  const double scored = static_cast<double>((pts.size() + stride - 1) / stride);
  PlaneD best{};
  std::size_t best_count = 0;
  bool found = false;
  int needed = cfg.iterations;  // shrinks with the best inlier fraction (adaptive RANSAC)
  for (int it = 0; it < cfg.iterations && it < needed; ++it) {
    std::size_t a, b, c;
    if (!draw(&a) || !draw(&b) || !draw(&c)) continue;
    if (a == b || a == c || b == c) continue;
    const Eigen::Vector3d pa = pts[a].p.cast<double>();
    const Eigen::Vector3d ab = pts[b].p.cast<double>() - pa;
    const Eigen::Vector3d ac = pts[c].p.cast<double>() - pa;
    Eigen::Vector3d nrm = ab.cross(ac);
    const double len = nrm.norm();
    // Collinear (or coincident) sample: |ab x ac| tiny against |ab| |ac|.
    if (!(len > 1e-9 * ab.norm() * ac.norm())) continue;
    nrm /= len;
    const PlaneD h{nrm, -nrm.dot(pa)};
    const std::size_t count = CountInliers(pts, h, threshold, stride);
    if (!found || count > best_count) {
      best = h;
      best_count = count;
      found = true;
      // Hartley & Zisserman: N = log(1 - p) / log(1 - w^3) samples find an all-inlier triple
      // with probability p, for inlier fraction w (here: the best one seen so far).
      const double w = std::min(1.0, static_cast<double>(count) / scored);
      const double p = static_cast<double>(cfg.confidence);
      if (p > 0.0 && p < 1.0 && w > 0.0) {
        const double miss = 1.0 - w * w * w;
        const double n = miss <= 0.0 ? 1.0 : std::ceil(std::log(1.0 - p) / std::log(miss));
        if (n < static_cast<double>(needed)) needed = std::max(1, static_cast<int>(n));
      }
    }
  }
  if (!found || (best_count < 3 && stride == 1)) {
    return Unavailable("FitPlaneRansac: no non-degenerate plane in %d iterations", cfg.iterations);
  }

  // Least-squares refit on the inliers of the best hypothesis, repeated on the inliers of the
  // refit while that does not lose inliers (the band then centres on the data rather than on a
  // 3-point guess, removing its tilt bias); at most kMaxRefits rounds.
  // The refits use the same strided subset as the scoring (2048 points pin a plane down far
  // below the inlier band); only the final inlier count visits every point.
  PlaneD plane = Refit(pts, best, threshold, stride);
  std::size_t count = CountInliers(pts, plane, threshold, stride);
  for (int k = 1; k < kMaxRefits; ++k) {
    const PlaneD next = Refit(pts, plane, threshold, stride);
    const std::size_t next_count = CountInliers(pts, next, threshold, stride);
    if (next_count < count) break;
    const bool converged = next_count == count;
    plane = next;
    count = next_count;
    if (converged) break;
  }
  if (stride > 1) count = CountInliers(pts, plane, threshold);
  if (inliers != nullptr) *inliers = count;
  if (count < cfg.min_inliers || count < 3) {
    return Unavailable("FitPlaneRansac: %zu inliers, need %zu", count, cfg.min_inliers);
  }
  Plane out;
  out.normal = plane.n.cast<float>();
  out.d = static_cast<float>(plane.d);
  return out;
}

}  // namespace gw
