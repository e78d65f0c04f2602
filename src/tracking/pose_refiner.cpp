#include "tracking/pose_refiner.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "geometry/sym_eigen3.h"
#include "tracking/rotation_vector.h"

namespace gw {
namespace {

constexpr float kMaxTiltSlope = 3.0f;  // tan 71.6°

template <typename DepthAt>
RefineResult Refine(std::span<const Eigen::Vector3f> reference, std::span<const Eigen::Vector3f> normals,
                    const TrackedPose& start, const DepthFrame& frame, const RefinerConfig& cfg,
                    const Eigen::Matrix<double, 6, 6>* prior, DepthAt depth_at) {
  Eigen::Matrix<double, 6, 1> offset = Eigen::Matrix<double, 6, 1>::Zero();  // ξ: (ω, υ) from start
  const bool has_normals = !normals.empty();
  const Intrinsics& k = frame.intrinsics;
  const int w = static_cast<int>(k.width), h = static_cast<int>(k.height);
  const float band = static_cast<float>(cfg.band_m);
  const double inv_s2 = 1.0 / (cfg.sigma_m * cfg.sigma_m);
  const float ifx = 1.0f / k.fx, ify = 1.0f / k.fy;
  const bool has_hand = !frame.hand_mask.empty(), has_object = !frame.object_mask.empty();
  auto back = [&](int u, int v, float z) {
    return Eigen::Vector3f((static_cast<float>(u) - k.cx) * ifx * z, (static_cast<float>(v) - k.cy) * ify * z, z);
  };
  // A neighbour on the same surface: read, not the hand's, and within kMaxTilt of the pixel's
  // depth for its lateral distance (a face at up to ~72° to the view; a silhouette's step to
  // the background is centimetres).
  auto read = [&](int u, int v, float z0, float jump, float* z) {
    const std::size_t i = static_cast<std::size_t>(v) * k.width + static_cast<std::size_t>(u);
    *z = depth_at(i);
    return *z > 0.0f && std::abs(*z - z0) < jump && !(has_hand && frame.hand_mask[i] != 0);
  };
  RefineResult out;
  out.pose = start;
  out.pose.q.normalize();
  for (std::uint32_t it = 0; it < cfg.iterations; ++it) {
    const Eigen::Matrix3f r = out.pose.q.toRotationMatrix().cast<float>();
    const Eigen::Vector3f t = out.pose.t.cast<float>();
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    std::uint32_t used = 0;
    for (std::size_t p = 0; p < reference.size(); ++p) {
      const Eigen::Vector3f x = r * reference[p] + t;
      Eigen::Vector3f m = Eigen::Vector3f::Zero();
      if (has_normals) {
        m = r * normals[p];
        if (!(m.dot(x) < 0.0f)) continue;  // turned away from the camera (or no normal)
      }
      if (!(x.z() > 1e-3f)) continue;
      const float fu = k.fx * x.x() / x.z() + k.cx, fv = k.fy * x.y() / x.z() + k.cy;
      if (!(fu >= 0.5f && fv >= 0.5f && fu < static_cast<float>(w) - 1.5f && fv < static_cast<float>(h) - 1.5f))
        continue;
      const int u = static_cast<int>(fu + 0.5f), v = static_cast<int>(fv + 0.5f);
      const std::size_t i = static_cast<std::size_t>(v) * k.width + static_cast<std::size_t>(u);
      if (has_hand && frame.hand_mask[i] != 0) continue;
      if (has_object && frame.object_mask[i] == 0) continue;
      const float z0 = depth_at(i);
      if (!(z0 > 0.0f) || !(std::abs(z0 - x.z()) < band)) continue;
      const int s = std::max(1, static_cast<int>(kNormalBaselineM * k.fx / z0 + 0.5f));
      if (u - s < 0 || v - s < 0 || u + s >= w || v + s >= h) continue;
      const float jump = kMaxTiltSlope * static_cast<float>(s) * z0 * ifx;
      float zl, zr, zu, zd;
      if (!read(u - s, v, z0, jump, &zl) || !read(u + s, v, z0, jump, &zr) || !read(u, v - s, z0, jump, &zu) ||
          !read(u, v + s, z0, jump, &zd))
        continue;
      const Eigen::Vector3f q = back(u, v, z0);
      Eigen::Vector3f n = (back(u + s, v, zr) - back(u - s, v, zl)).cross(back(u, v + s, zd) - back(u, v - s, zu));
      const float len = n.norm();
      if (!(len > 0.0f)) continue;
      n /= len;
      if (n.dot(q) > 0.0f) n = -n;
      if (has_normals && !(m.dot(n) >= kMaxNormalAngleCos)) continue;
      const double rho = static_cast<double>(n.dot(x - q));
      Eigen::Matrix<double, 6, 1> j;
      j.head<3>() = (x - t).cross(n).cast<double>();
      j.tail<3>() = n.cast<double>();
      const double wt = 1.0 / (1.0 + rho * rho * inv_s2);  // Cauchy
      a.noalias() += wt * j * j.transpose();
      b.noalias() += wt * rho * j;
      ++used;
    }
    out.used = used;
    if (used < kMinRefinePoints) break;
    a *= inv_s2;
    b *= inv_s2;
    if (prior != nullptr) {
      a += *prior;
      b.noalias() += *prior * offset;
    }
    const double mu = kRefineDamping * a.trace() / 6.0;
    a.diagonal().array() += mu;
    const Eigen::Matrix<double, 6, 1> delta = -a.ldlt().solve(b);
    if (!delta.allFinite()) break;
    offset += delta;
    out.pose.q = (QuatFromRotationVector(delta.head<3>()) * out.pose.q).normalized();
    out.pose.t += delta.tail<3>();
    ++out.iterations;
    if (delta.head<3>().norm() < 1e-6 && delta.tail<3>().norm() < 1e-6) break;
  }
  return out;
}

}  // namespace

Result<RefineResult> RefinePose(std::span<const Eigen::Vector3f> reference, std::span<const Eigen::Vector3f> normals,
                                const TrackedPose& start, const DepthFrame& frame, const RefinerConfig& config,
                                const Eigen::Matrix<double, 6, 6>* prior) {
  GW_RETURN_IF_ERROR(ValidateDepthFrame(frame));
  if (!normals.empty() && normals.size() != reference.size())
    return InvalidArgument("refiner: %zu normals for %zu reference points", normals.size(), reference.size());
  if (config.iterations > 20) return InvalidArgument("refiner: iterations must be in [0, 20], got %u", config.iterations);
  if (!(config.band_m > 0.0) || !std::isfinite(config.band_m))
    return InvalidArgument("refiner: band_m must be finite and > 0, got %g", config.band_m);
  if (!(config.sigma_m > 0.0) || !std::isfinite(config.sigma_m))
    return InvalidArgument("refiner: sigma_m must be finite and > 0, got %g", config.sigma_m);
  if (!start.t.allFinite() || !start.q.coeffs().allFinite() || !(start.q.norm() > 0.0))
    return InvalidArgument("refiner: the start pose is not finite");
  if (prior != nullptr && !prior->allFinite()) return InvalidArgument("refiner: the prior is not finite");
  if (!frame.depth_m.empty()) {
    const float* d = frame.depth_m.data();
    return Refine(reference, normals, start, frame, config, prior, [d](std::size_t i) { return d[i]; });
  }
  const std::uint16_t* d = frame.depth_raw.data();
  const float inv = 1.0f / frame.depth_scale;
  return Refine(reference, normals, start, frame, config, prior, [d, inv](std::size_t i) { return static_cast<float>(d[i]) * inv; });
}

Status EstimateReferenceNormals(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& camera,
                                std::span<std::uint32_t> order, std::span<Eigen::Vector3f> normals) {
  const std::size_t m = points.size();
  if (order.size() < m || normals.size() < m)
    return InvalidArgument("refiner: normals of %zu points need %zu slots (order %zu, normals %zu)", m, m, order.size(),
                           normals.size());
  for (std::size_t i = 0; i < m; ++i) order[i] = static_cast<std::uint32_t>(i);
  // By x, ties by index: the sweep and so the normals do not depend on the sort's algorithm.
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m), [&](std::uint32_t a, std::uint32_t b) {
    return points[a].x() < points[b].x() || (points[a].x() == points[b].x() && a < b);
  });
  constexpr std::size_t kk = kNormalNeighbours;
  for (std::size_t j = 0; j < m; ++j) {
    const Eigen::Vector3f& p = points[order[j]];
    // The k nearest so far, ascending squared distance (ties: the earlier found stays first).
    float best_d[kk];
    std::uint32_t best_i[kk];
    std::size_t nb = 0;
    auto offer = [&](std::uint32_t i) {
      const float d = (points[i] - p).squaredNorm();
      if (nb == kk && !(d < best_d[kk - 1])) return;
      std::size_t at = nb < kk ? nb++ : kk - 1;
      while (at > 0 && best_d[at - 1] > d) {
        best_d[at] = best_d[at - 1];
        best_i[at] = best_i[at - 1];
        --at;
      }
      best_d[at] = d;
      best_i[at] = i;
    };
    auto far = [&](float dx) { return nb == kk && dx * dx >= best_d[kk - 1]; };
    for (std::size_t l = j; l-- > 0;) {
      if (far(p.x() - points[order[l]].x())) break;
      offer(order[l]);
    }
    for (std::size_t l = j + 1; l < m; ++l) {
      if (far(points[order[l]].x() - p.x())) break;
      offer(order[l]);
    }
    Eigen::Vector3f& n = normals[order[j]];
    if (nb < 2) {
      n.setZero();
      continue;
    }
    Eigen::Vector3d mean = p.cast<double>();
    for (std::size_t b = 0; b < nb; ++b) mean += points[best_i[b]].cast<double>();
    mean /= static_cast<double>(nb + 1);
    Eigen::Matrix3d cov = (p.cast<double>() - mean) * (p.cast<double>() - mean).transpose();
    for (std::size_t b = 0; b < nb; ++b) {
      const Eigen::Vector3d d = points[best_i[b]].cast<double>() - mean;
      cov.noalias() += d * d.transpose();
    }
    n = SmallestEigenvector3(cov).cast<float>();
    if (n.dot(p - camera) > 0.0f) n = -n;
  }
  return Status::Ok();
}

}  // namespace gw
