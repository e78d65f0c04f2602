#include "tracking/pose_particle_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "tracking/pose_refiner.h"
#include "tracking/rotation_vector.h"

namespace gw {
namespace {

bool Finite(double x) { return std::isfinite(x); }

// Calls f with the frame's depth reader (metres at a pixel index): the float frame's, or the raw
// frame's scaled.
template <typename F>
decltype(auto) WithDepthReader(const DepthFrame& frame, F&& f) {
  if (!frame.depth_m.empty()) {
    const float* d = frame.depth_m.data();
    return f([d](std::size_t i) { return d[i]; });
  }
  const std::uint16_t* d = frame.depth_raw.data();
  const float inv = 1.0f / frame.depth_scale;
  return f([d, inv](std::size_t i) { return static_cast<float>(d[i]) * inv; });
}

// The bilinear depth between four pixel centres (a, b: the offsets from the top-left one), and
// whether the four are one smooth surface (all read, none on the hand, spread below `band`). One
// function each for both of the likelihood's paths (the cache and the frame), so they agree bit
// for bit.
inline float Bilinear(float z00, float z10, float z01, float z11, float a, float b) {
  return (1.0f - b) * ((1.0f - a) * z00 + a * z10) + b * ((1.0f - a) * z01 + a * z11);
}
inline bool SmoothBlock(float z00, float z10, float z01, float z11, bool on_hand, float band) {
  const float lo = std::min(std::min(z00, z10), std::min(z01, z11));
  const float hi = std::max(std::max(z00, z10), std::max(z01, z11));
  return lo > 0.0f && hi - lo < band && !on_hand;
}

}  // namespace

Status TrackerConfig::Validate() const {
  if (max_particles < 1 || max_particles > (1u << 20))
    return InvalidArgument("tracker.max_particles must be in [1, 2^20], got %u", max_particles);
  if (min_particles < 1 || min_particles > max_particles)
    return InvalidArgument("tracker.min_particles must be in [1, max_particles = %u], got %u",
                           max_particles, min_particles);
  if (!(epsilon > 0.0 && epsilon < 1.0))
    return InvalidArgument("tracker.epsilon must be in (0, 1), got %g", epsilon);
  if (!(delta > 0.0 && delta < 1.0))
    return InvalidArgument("tracker.delta must be in (0, 1), got %g", delta);
  if (z_mode != KldZMode::kFox && z_mode != KldZMode::kPcl)
    return InvalidArgument("tracker.z_mode must be fox or pcl, got %d", static_cast<int>(z_mode));
  if (!(bin_position_m > 0.0) || !Finite(bin_position_m))
    return InvalidArgument("tracker.bin_position_m must be finite and > 0, got %g", bin_position_m);
  if (!(bin_rotation_rad > 0.0) || !Finite(bin_rotation_rad))
    return InvalidArgument("tracker.bin_rotation_rad must be finite and > 0, got %g",
                           bin_rotation_rad);
  if (!(process_noise_position_m >= 0.0) || !Finite(process_noise_position_m))
    return InvalidArgument("tracker.process_noise_position_m must be finite and >= 0, got %g",
                           process_noise_position_m);
  if (!(process_noise_rotation_rad >= 0.0) || !Finite(process_noise_rotation_rad))
    return InvalidArgument("tracker.process_noise_rotation_rad must be finite and >= 0, got %g",
                           process_noise_rotation_rad);
  if (!(velocity_share >= 0.0 && velocity_share <= 1.0))
    return InvalidArgument("tracker.velocity_share must be in [0, 1], got %g", velocity_share);
  if (reference_points < 3 || reference_points > (1u << 16))
    return InvalidArgument("tracker.reference_points must be in [3, 65536], got %u",
                           reference_points);
  if (!(likelihood_sigma_m > 0.0) || !Finite(likelihood_sigma_m))
    return InvalidArgument("tracker.likelihood_sigma_m must be finite and > 0, got %g",
                           likelihood_sigma_m);
  if (!(inlier_sigmas > 0.0) || !Finite(inlier_sigmas))
    return InvalidArgument("tracker.inlier_sigmas must be finite and > 0, got %g", inlier_sigmas);
  if (!(likelihood_gain > 0.0) || !Finite(likelihood_gain))
    return InvalidArgument("tracker.likelihood_gain must be finite and > 0, got %g",
                           likelihood_gain);
  if (!(lost_inlier_fraction >= 0.0 && lost_inlier_fraction <= 1.0))
    return InvalidArgument("tracker.lost_inlier_fraction must be in [0, 1], got %g",
                           lost_inlier_fraction);
  if (lost_frames < 1)
    return InvalidArgument("tracker.lost_frames must be >= 1, got %u", lost_frames);
  if (!(tracking_inlier_fraction >= 0.0 && tracking_inlier_fraction <= 1.0))
    return InvalidArgument("tracker.tracking_inlier_fraction must be in [0, 1], got %g",
                           tracking_inlier_fraction);
  if (!(max_noise_scale >= 1.0 && max_noise_scale <= 1000.0))
    return InvalidArgument("tracker.max_noise_scale must be in [1, 1000], got %g", max_noise_scale);
  if (refine_iterations > 20)
    return InvalidArgument("tracker.refine_iterations must be in [0, 20], got %u", refine_iterations);
  return Status::Ok();
}

Status PoseParticleFilter::Init(const TrackerConfig& config, Arena& arena, std::size_t cache_pixels) {
  static_assert(std::is_trivially_destructible_v<Particle>);
  initialised_ = false;
  GW_RETURN_IF_ERROR(config.Validate());
  const std::size_t n = config.max_particles, m = config.reference_points;
  std::span<Particle> a, b;
  std::span<double> w;
  std::span<Eigen::Vector3f> ref, prev, scratch;
  GW_RETURN_IF_ERROR(arena.Allocate(n, a));
  GW_RETURN_IF_ERROR(arena.Allocate(n, b));
  GW_RETURN_IF_ERROR(arena.Allocate(n, w));
  GW_RETURN_IF_ERROR(alias_.Init(n, arena));
  GW_RETURN_IF_ERROR(bins_.Init(n, arena));
  GW_RETURN_IF_ERROR(arena.Allocate(m, ref));
  GW_RETURN_IF_ERROR(arena.Allocate(m, prev));
  GW_RETURN_IF_ERROR(arena.Allocate(m, scratch));
  std::span<Eigen::Vector3f> normals;
  std::span<std::uint32_t> order;
  GW_RETURN_IF_ERROR(arena.Allocate(m, normals));
  GW_RETURN_IF_ERROR(arena.Allocate(m, order));
  std::span<float> cols[8];
  for (auto& col : cols) GW_RETURN_IF_ERROR(arena.Allocate(m, col));
  std::span<CachedPixel> cache;
  GW_RETURN_IF_ERROR(arena.Allocate(cache_pixels, cache));
  config_ = config;
  z_ = KldZ(config.delta, config.z_mode);
  rng_.Seed(config.seed);
  pool_a_ = a;
  pool_b_ = b;
  current_ = pool_a_;
  next_ = pool_b_;
  current_n_ = 0;
  weights_ = w;
  reference_ = ref;
  ref_n_ = 0;
  previous_cloud_ = prev;
  previous_n_ = 0;
  scratch_ = scratch;
  normals_ = normals;
  order_ = order;
  ref_x_ = cols[0];
  ref_y_ = cols[1];
  ref_z_ = cols[2];
  col_u_ = cols[3];
  col_v_ = cols[4];
  col_z_ = cols[5];
  col_inv_z_ = cols[6];
  col_np_ = cols[7];
  cache_ = cache;
  cache_box_ = PixelBox{};
  pose_ = TrackedPose();
  has_velocity_ = false;
  gamma_stats_.Reset();
  collapsed_ = 0;
  lost_ = false;
  noise_scale_ = 1.0;
  initialised_ = !arena.sizing();
  return Status::Ok();
}

std::size_t PoseParticleFilter::Subsample(std::span<const Point> cloud,
                                          std::span<Eigen::Vector3f> out) const {
  std::size_t valid = 0;
  for (const Point& p : cloud)
    if (p.valid != kPointInvalid) ++valid;
  const std::size_t m = valid < out.size() ? valid : out.size();
  if (m == 0) return 0;
  // Keep the floor(i·valid/m)-th valid point for i = 0..m-1: an even stride in index order.
  std::size_t i = 0, seen = 0, next_pick = 0;
  for (const Point& p : cloud) {
    if (p.valid == kPointInvalid) continue;
    if (seen == next_pick) {
      out[i++] = p.p;
      if (i == m) break;
      next_pick = i * valid / m;
    }
    ++seen;
  }
  return i;
}

void PoseParticleFilter::UpdateNormals(const Eigen::Vector3f& camera) {
  if (config_.refine_iterations == 0) return;  // only the refinement reads them
  // Cannot fail: both buffers hold reference_points entries.
  if (!EstimateReferenceNormals(reference_.first(ref_n_), camera, order_, normals_).ok())
    std::fill(normals_.begin(), normals_.end(), Eigen::Vector3f::Zero());
}

void PoseParticleFilter::AdoptReference(std::size_t n, const Eigen::Vector3f& camera) {
  ref_n_ = n;
  for (std::size_t i = 0; i < ref_n_; ++i) {
    ref_x_[i] = reference_[i].x();
    ref_y_[i] = reference_[i].y();
    ref_z_[i] = reference_[i].z();
  }
  UpdateNormals(camera);
}

void PoseParticleFilter::ResetParticles(const TrackedPose& pose) {
  current_[0].pose = pose;
  weights_[0] = 1.0;
  current_n_ = 1;
  pose_ = pose;
  has_velocity_ = false;
  velocity_t_.setZero();
  velocity_q_.setIdentity();
  collapsed_ = 0;
  lost_ = false;
  noise_scale_ = 1.0;
}

Status PoseParticleFilter::SetTarget(std::span<const Point> object_cloud) {
  if (!initialised_) return FailedPrecondition("tracker: SetTarget before Init");
  const std::size_t m = Subsample(object_cloud, scratch_);
  if (m < 3) return InvalidArgument("tracker: the target has %zu valid points, need 3", m);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < m; ++i) c += scratch_[i].cast<double>();
  c /= static_cast<double>(m);
  const Eigen::Vector3f cf = c.cast<float>();
  for (std::size_t i = 0; i < m; ++i) reference_[i] = scratch_[i] - cf;
  AdoptReference(m, -cf);
  TrackedPose pose;
  pose.t = c;
  ResetParticles(pose);
  previous_n_ = 0;
  gamma_stats_.Reset();
  return Status::Ok();
}

Status PoseParticleFilter::ReplaceTarget(std::span<const Point> object_cloud) {
  if (!initialised_) return FailedPrecondition("tracker: ReplaceTarget before Init");
  if (ref_n_ == 0) return FailedPrecondition("tracker: ReplaceTarget before SetTarget");
  const std::size_t m = Subsample(object_cloud, scratch_);
  if (m < 3) return InvalidArgument("tracker: the target has %zu valid points, need 3", m);
  const Eigen::Matrix3f rt = pose_.q.toRotationMatrix().transpose().cast<float>();
  const Eigen::Vector3f t = pose_.t.cast<float>();
  for (std::size_t i = 0; i < m; ++i) reference_[i] = rt * (scratch_[i] - t);
  AdoptReference(m, rt * -t);
  return Status::Ok();
}

Status PoseParticleFilter::Reinitialize(const TrackedPose& pose) {
  if (!initialised_ || ref_n_ == 0)
    return FailedPrecondition("tracker: Reinitialize before SetTarget");
  TrackedPose p = pose;
  p.q.normalize();
  ResetParticles(p);
  return Status::Ok();
}

BinKey PoseParticleFilter::KeyOf(const TrackedPose& pose) const {
  BinKey k;
  for (int i = 0; i < 3; ++i) k.c[i] = BinIndex(pose.t[i], config_.bin_position_m);
  const Eigen::Vector3d w = RotationVectorOf(pose.q * pose_.q.conjugate());
  for (int i = 0; i < 3; ++i) k.c[3 + i] = BinIndex(w[i], config_.bin_rotation_rad);
  return k;
}

void PoseParticleFilter::Propagate(TrackedPose& pose, double sigma_t, double sigma_r) {
  // One Uniform01 and six normals per particle, always drawn, so the stream does not depend on
  // which branch is taken.
  const bool with_velocity = rng_.Uniform01() < config_.velocity_share;
  Eigen::Vector3d nt, nr;
  for (int i = 0; i < 3; ++i) nt[i] = rng_.Normal();
  for (int i = 0; i < 3; ++i) nr[i] = rng_.Normal();
  if (with_velocity && has_velocity_) {
    pose.t += velocity_t_;
    pose.q = velocity_q_ * pose.q;
  }
  pose.t += sigma_t * nt;
  pose.q = QuatFromRotationVector(sigma_r * nr) * pose.q;
  pose.q.normalize();
}

PoseParticleFilter::Score PoseParticleFilter::Evaluate(const TrackedPose& pose,
                                                       const DepthFrame& frame) const {
  return WithDepthReader(frame, [&](auto depth_at) { return EvaluateWith(pose, frame, depth_at); });
}

template <typename DepthAt>
void PoseParticleFilter::BuildCache(const DepthFrame& frame, DepthAt depth_at, double sigma_t,
                                    double sigma_r) {
  cache_box_ = PixelBox{};
  if (cache_.size() < 9 || ref_n_ == 0) return;
  const Intrinsics& k = frame.intrinsics;
  const Eigen::Matrix3f r = pose_.q.toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = pose_.t.cast<float>();
  float lo_u = INFINITY, hi_u = -INFINITY, lo_v = INFINITY, hi_v = -INFINITY, z_min = INFINITY;
  float radius2 = 0.0f;
  for (std::size_t i = 0; i < ref_n_; ++i) {
    radius2 = std::max(radius2, reference_[i].squaredNorm());
    const Eigen::Vector3f p = r * reference_[i] + t;
    if (!(p.z() > 1e-3f)) continue;
    const float u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
    lo_u = std::min(lo_u, u);
    hi_u = std::max(hi_u, u);
    lo_v = std::min(lo_v, v);
    hi_v = std::max(hi_v, v);
    z_min = std::min(z_min, p.z());
  }
  if (!(lo_u <= hi_u && lo_v <= hi_v)) return;  // nothing in front of the camera
  // The particles' reach (m): 3σ of the frame's noise at the reference's farthest point, and
  // the velocity's share.
  const double radius = std::sqrt(static_cast<double>(radius2));
  double reach = 3.0 * (sigma_t + sigma_r * radius);
  if (has_velocity_) {
    reach += velocity_t_.norm() + 2.0 * std::asin(std::min(1.0, velocity_q_.vec().norm())) * radius;
  }
  const double fmax = std::max(k.fx, k.fy);
  // +2 pixels: the nearest-pixel rounding, and the ring the bilinear blocks need.
  const double margin = std::min(64.0, std::ceil(fmax * reach / static_cast<double>(z_min)) + 2.0);
  const double wd = static_cast<double>(k.width), hd = static_cast<double>(k.height);
  const double u0 = std::clamp(std::floor(static_cast<double>(lo_u) + 0.5) - margin, 0.0, wd - 1.0);
  const double u1 = std::clamp(std::floor(static_cast<double>(hi_u) + 0.5) + margin, 0.0, wd - 1.0);
  const double v0 = std::clamp(std::floor(static_cast<double>(lo_v) + 0.5) - margin, 0.0, hd - 1.0);
  const double v1 = std::clamp(std::floor(static_cast<double>(hi_v) + 0.5) + margin, 0.0, hd - 1.0);
  auto bw = static_cast<std::size_t>(u1 - u0) + 1, bh = static_cast<std::size_t>(v1 - v0) + 1;
  auto bu = static_cast<std::size_t>(u0), bv = static_cast<std::size_t>(v0);
  if (bw * bh > cache_.size()) {  // cut to the capacity around the centre
    const double s = std::sqrt(static_cast<double>(cache_.size()) / static_cast<double>(bw * bh));
    const auto nw = std::max<std::size_t>(3, static_cast<std::size_t>(static_cast<double>(bw) * s));
    const std::size_t nh = std::max<std::size_t>(3, cache_.size() / nw);
    if (nw < bw) bu += (bw - nw) / 2;
    if (nh < bh) bv += (bh - nh) / 2;
    bw = std::min(bw, nw);
    bh = std::min(bh, nh);
  }
  if (bw < 3 || bh < 3) return;

  const std::size_t w = k.width;
  const std::uint8_t* hand = frame.hand_mask.empty() ? nullptr : frame.hand_mask.data();
  const std::uint8_t* object = frame.object_mask.empty() ? nullptr : frame.object_mask.data();
  const float band = static_cast<float>(config_.inlier_sigmas * config_.likelihood_sigma_m);
  for (std::size_t y = 0; y < bh; ++y) {
    CachedPixel* row = &cache_[y * bw];
    const std::size_t base = (bv + y) * w + bu;
    for (std::size_t x = 0; x < bw; ++x) {
      const std::size_t idx = base + x;
      CachedPixel& c = row[x];
      c.z = depth_at(idx);
      c.kind = hand != nullptr && hand[idx] != 0                      ? PixelKind::kHand
             : (object != nullptr && object[idx] == 0) || !(c.z > 0.0f) ? PixelKind::kForeign
                                                                         : PixelKind::kObject;
      c.smooth = 0;  // the last row and column keep 0: no block starts there
      c.pad = 0;
    }
    if (y == 0) continue;
    // The row above is complete with this one: the 2×2 blocks it starts.
    CachedPixel* above = row - bw;
    for (std::size_t x = 0; x + 1 < bw; ++x) {
      const bool on_hand = above[x].kind == PixelKind::kHand || above[x + 1].kind == PixelKind::kHand ||
                           row[x].kind == PixelKind::kHand || row[x + 1].kind == PixelKind::kHand;
      above[x].smooth = SmoothBlock(above[x].z, above[x + 1].z, row[x].z, row[x + 1].z, on_hand, band) ? 1 : 0;
    }
  }
  cache_box_ = PixelBox{static_cast<std::uint32_t>(bu), static_cast<std::uint32_t>(bv),
                        static_cast<std::uint32_t>(bw), static_cast<std::uint32_t>(bh)};
}

template <typename DepthAt>
PoseParticleFilter::Score PoseParticleFilter::EvaluateWith(const TrackedPose& pose, const DepthFrame& frame,
                                                           DepthAt depth_at) const {
  const Eigen::Matrix3f r = pose.q.toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = pose.t.cast<float>();
  const Intrinsics& k = frame.intrinsics;
  const Eigen::Vector3f plane_n = frame.background_plane.head<3>();
  const float plane_d = frame.background_plane[3];
  const bool has_plane = plane_n.squaredNorm() > 0.0f;

  // Pass 1, by column (Eigen's packets: SSE2 / NEON): each point moved by the pose, its depth,
  // inverse depth, pixel coordinates and plane term. A depth <= 0 gives inf or NaN here: pass 2
  // clamps u and v before it converts them and scores no such point.
  const std::size_t n = ref_n_;
  constexpr float kMinZ = 1e-3f;  // m: a point nearer than this is behind the camera
  {
    using Col = Eigen::Map<Eigen::ArrayXf>;
    using ConstCol = Eigen::Map<const Eigen::ArrayXf>;
    const auto m = static_cast<Eigen::Index>(n);
    const ConstCol x(ref_x_.data(), m), y(ref_y_.data(), m), z(ref_z_.data(), m);
    Col u(col_u_.data(), m), v(col_v_.data(), m), pz(col_z_.data(), m), inv_z(col_inv_z_.data(), m),
        np(col_np_.data(), m);
    // Sums grouped as Eigen's fixed-size product and dot group them (a + (b + c)), so a pose
    // scores bit for bit as r·x + t and n·p would.
    pz = r(2, 0) * x + (r(2, 1) * y + r(2, 2) * z) + t.z();
    inv_z = pz.inverse();
    // u, v hold the camera-frame x, y until they are projected.
    u = r(0, 0) * x + (r(0, 1) * y + r(0, 2) * z) + t.x();
    v = r(1, 0) * x + (r(1, 1) * y + r(1, 2) * z) + t.y();
    if (has_plane) np = plane_n.x() * u + (plane_n.y() * v + plane_n.z() * pz);
    u = k.fx * u * inv_z + k.cx;
    v = k.fy * v * inv_z + k.cy;
  }

  // Pass 2, by point: the pixel's verdict.
  const float inv_2s2 =
      static_cast<float>(0.5 / (config_.likelihood_sigma_m * config_.likelihood_sigma_m));
  const float cap = static_cast<float>(0.5 * config_.inlier_sigmas * config_.inlier_sigmas);
  const float band = static_cast<float>(config_.inlier_sigmas * config_.likelihood_sigma_m);
  const float max_u = static_cast<float>(k.width) - 0.5f,
              max_v = static_cast<float>(k.height) - 0.5f;
  const std::size_t w = k.width;
  const std::uint8_t* hand = frame.hand_mask.empty() ? nullptr : frame.hand_mask.data();
  const std::uint8_t* object = frame.object_mask.empty() ? nullptr : frame.object_mask.data();
  const float plane_tol = frame.background_tolerance_m;
  constexpr float kOccluded = -0.5f;  // the term of an inlier at one σ
  float sum = 0.0f;  // float: the terms are bounded by cap and at most 65536 of them
  std::uint32_t inliers = 0, observed = 0;
  // The cache's inner box (one pixel in from its edge): a nearest pixel there has its bilinear
  // block inside the cache.
  const CachedPixel* cache = cache_box_.w > 0 ? cache_.data() : nullptr;
  const std::size_t cw = cache_box_.w;
  const std::size_t inner_u = cache_box_.u0 + 1, inner_v = cache_box_.v0 + 1;
  const std::size_t inner_w = cw > 2 ? cw - 2 : 0, inner_h = cache_box_.h > 2 ? cache_box_.h - 2 : 0;
  const std::size_t origin = static_cast<std::size_t>(cache_box_.v0) * cw + cache_box_.u0;  // pixel (u0, v0)'s index
  // The end of every path that reached an observed depth zo: the background plane's test, then
  // the truncated Gaussian term. One function for both paths, so they agree bit for bit.
  auto score_depth = [&](std::size_t i, float pz, float zo) {
    // The pixel sees the background plane (the observed point, p scaled along its ray to the
    // observed depth, lies on it) where the point itself does not: an outlier.
    if (has_plane) {
      const float np = col_np_[i];
      if (std::abs(np * (zo * col_inv_z_[i]) + plane_d) < plane_tol && !(std::abs(np + plane_d) < plane_tol)) {
        sum -= cap;
        return;
      }
    }
    const float d = zo - pz;
    const float e = d * d * inv_2s2;
    sum -= std::min(e, cap);  // selects: inlier or outlier is the data's coin, not predictable
    inliers += e < cap ? 1u : 0u;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const float pz = col_z_[i];
    const float u = col_u_[i], v = col_v_[i];
    // The cache: a point in front of the camera whose nearest pixel lies in the cache's inner
    // box (one pixel in from its edge), which is most of them. u and v are clamped first (NaN ->
    // -1 by the max's operand order), so the conversion to int is defined for every value; the
    // clamp changes no coordinate that passes the box test (those are >= 0.5). Such a point is
    // inside the image, and its bilinear block (top-left at floor(u), floor(v), which is the
    // nearest pixel or the one before it) lies in the cache: neither needs a test here. One
    // branch for the test (no cache: inner_w is 0), one for the pixel's verdict.
    const float uc = std::min(std::max(-1.0f, u), 1.0e6f), vc = std::min(std::max(-1.0f, v), 1.0e6f);
    const auto fu = static_cast<std::size_t>(static_cast<int>(uc + 0.5f));
    const auto fv = static_cast<std::size_t>(static_cast<int>(vc + 0.5f));
    if ((pz > kMinZ) & (fu - inner_u < inner_w) & (fv - inner_v < inner_h)) {
      const CachedPixel& c = cache[fv * cw + fu - origin];
      if (c.kind != PixelKind::kObject) {
        if (c.kind == PixelKind::kHand) {
          sum += kOccluded;
        } else {
          ++observed;
          sum -= cap;
        }
        continue;
      }
      ++observed;
      const int u0i = static_cast<int>(u), v0i = static_cast<int>(v);
      const CachedPixel* b = &cache[static_cast<std::size_t>(v0i) * cw + static_cast<std::size_t>(u0i) - origin];
      const float zb = Bilinear(b[0].z, b[1].z, b[cw].z, b[cw + 1].z, u - static_cast<float>(u0i),
                                v - static_cast<float>(v0i));
      score_depth(i, pz, b[0].smooth != 0 ? zb : c.z);  // a select, not a branch
      continue;
    }
    // Every other point: the image's bounds, then the frame's pixels.
    if (!(pz > kMinZ) || !(u >= -0.5f && u < max_u && v >= -0.5f && v < max_v)) {
      sum += kOccluded;
      continue;
    }
    // u + 0.5 >= 0: truncation is floor (via int: a float -> unsigned 64 conversion is slow).
    const auto iu = static_cast<std::size_t>(static_cast<int>(u + 0.5f));
    const auto iv = static_cast<std::size_t>(static_cast<int>(v + 0.5f));
    // Bilinear depth between the four surrounding pixel centres where they are one smooth
    // surface (all read, none on the hand, spread below the inlier band): nearest-pixel depth
    // is piecewise constant in the pose, and on a face tilted by θ it is off by up to half a
    // pixel times tan θ, more than the sensor noise at 0.75 m.
    // u, v >= -0.5 here: truncation is floor for the non-negative ones (std::floor is a libm
    // call on baseline x86-64), and a negative one has no left/upper neighbour.
    const bool interior = u >= 0.0f && v >= 0.0f && u + 1.0f < static_cast<float>(k.width) &&
                          v + 1.0f < static_cast<float>(k.height);
    // The frame: the cache did not hold the pixel.
    const std::size_t idx = iv * w + iu;
    if (hand != nullptr && hand[idx] != 0) {
      sum += kOccluded;
      continue;
    }
    ++observed;
    if (object != nullptr && object[idx] == 0) {
      sum -= cap;
      continue;
    }
    float zo = depth_at(idx);
    if (!(zo > 0.0f)) {
      sum -= cap;
      continue;
    }
    if (interior) {
      const int u0i = static_cast<int>(u), v0i = static_cast<int>(v);
      const std::size_t i00 = static_cast<std::size_t>(v0i) * w + static_cast<std::size_t>(u0i);
      const float z00 = depth_at(i00), z10 = depth_at(i00 + 1);
      const float z01 = depth_at(i00 + w), z11 = depth_at(i00 + w + 1);
      const bool on_hand =
          hand != nullptr && (hand[i00] | hand[i00 + 1] | hand[i00 + w] | hand[i00 + w + 1]) != 0;
      const float zb = Bilinear(z00, z10, z01, z11, u - static_cast<float>(u0i), v - static_cast<float>(v0i));
      zo = SmoothBlock(z00, z10, z01, z11, on_hand, band) ? zb : zo;  // a select, not a branch
    }
    score_depth(i, pz, zo);
  }
  Score s;
  s.sum = sum;
  s.inliers = inliers;
  s.observed = observed;
  return s;
}

TrackedPose PoseParticleFilter::Estimate(std::size_t n) const {
  double wsum = 0.0;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weights_[i];
    wsum += w;
    t += w * next_[i].pose.t;
    const Eigen::Vector4d q = next_[i].pose.q.coeffs();
    m.noalias() += w * q * q.transpose();
  }
  TrackedPose out;
  out.t = t / wsum;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(m);
  Eigen::Vector4d q = es.eigenvectors().col(3);  // eigenvalues ascending: the largest is last
  if (q.dot(pose_.q.coeffs()) < 0.0) q = -q;
  out.q.coeffs() = q;
  out.q.normalize();
  return out;
}

Eigen::Matrix<double, 6, 6> PoseParticleFilter::Information(std::size_t n, const TrackedPose& est) const {
  // The weighted spread of the particles about the estimate, in the refiner's (ω, υ).
  double wsum = 0.0;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Quaterniond inv = est.q.conjugate();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weights_[i];
    Eigen::Matrix<double, 6, 1> x;
    x.head<3>() = RotationVectorOf(next_[i].pose.q * inv);
    x.tail<3>() = next_[i].pose.t - est.t;
    cov.noalias() += w * x * x.transpose();
    wsum += w;
  }
  cov /= wsum;
  // Floors: a collapsed set (one particle, or all on one pose) is no certainty below the
  // process noise of one frame.
  const double st = config_.process_noise_position_m, sr = config_.process_noise_rotation_rad;
  for (int i = 0; i < 3; ++i) {
    cov(i, i) += sr * sr;
    cov(3 + i, 3 + i) += st * st;
  }
  return cov.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

Result<TrackerOutput> PoseParticleFilter::Update(const DepthFrame& frame,
                                                 std::span<const Point> object_cloud) {
  if (!initialised_) return FailedPrecondition("tracker: Update before Init");
  if (ref_n_ == 0) return FailedPrecondition("tracker: Update before SetTarget");
  if (lost_) return FailedPrecondition("tracker: tracking lost; Reinitialize first");
  GW_RETURN_IF_ERROR(ValidateDepthFrame(frame));

  // 1. KLD sampling (Fox 2003, Table 1).
  Status built = alias_.Build(weights_.first(current_n_));
  if (!built.ok()) return Internal("tracker: %s", built.message());
  bins_.Clear();
  std::size_t n = 0;
  double bound = 0.0;
  const std::size_t max_n = config_.max_particles, min_n = config_.min_particles;
  // The frame's process noise: position by the scale s, rotation by sqrt(s).
  const double sigma_t = noise_scale_ * config_.process_noise_position_m;
  const double sigma_r = std::sqrt(noise_scale_) * config_.process_noise_rotation_rad;
  // The likelihood's pixel cache around the last estimate, for every Evaluate of this frame.
  WithDepthReader(frame, [&](auto depth_at) { BuildCache(frame, depth_at, sigma_t, sigma_r); });
  while (n < max_n) {
    TrackedPose p = current_[alias_.Sample(rng_)].pose;
    Propagate(p, sigma_t, sigma_r);
    next_[n++].pose = p;
    if (bins_.Insert(KeyOf(p)) == BinInsert::kNew)
      bound = KldBound(bins_.size(), config_.epsilon, z_);
    if (n >= min_n && static_cast<double>(n) >= bound) break;
  }
  TrackerOutput out;
  out.noise_scale = noise_scale_;
  out.particles = static_cast<std::uint32_t>(n);
  out.bins = static_cast<std::uint32_t>(bins_.size());

  // 2. The paper's rule: Γ(t-1) < γ(t) -> the target becomes P^O(t-1).
  // Not while the noise is widened (s > 1): γ is then high because the draw is wide, and the
  // estimate of t-1 that would map P^O(t-1) into the reference is the one that lost the object.
  if (config_.replace_target && noise_scale_ == 1.0 && gamma_stats_.count() >= 2 && previous_n_ >= 3 &&
      gamma_stats_.mean() + gamma_stats_.stddev() < static_cast<double>(n)) {
    const Eigen::Matrix3f rt = previous_pose_.q.toRotationMatrix().transpose().cast<float>();
    const Eigen::Vector3f t = previous_pose_.t.cast<float>();
    for (std::size_t i = 0; i < previous_n_; ++i) reference_[i] = rt * (previous_cloud_[i] - t);
    AdoptReference(previous_n_, rt * -t);
    out.target_replaced = true;
  }
  gamma_stats_.Add(static_cast<double>(n));
  out.gamma_threshold = gamma_stats_.mean() + gamma_stats_.stddev();

  // 3. Weights, normalised by the maximum log-likelihood.
  const double gain = config_.likelihood_gain / static_cast<double>(ref_n_);
  double max_log = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    weights_[i] = gain * Evaluate(next_[i].pose, frame).sum;
    if (weights_[i] > max_log) max_log = weights_[i];
  }
  for (std::size_t i = 0; i < n; ++i) weights_[i] = std::exp(weights_[i] - max_log);

  // 4. Estimate, velocity, inlier fraction.
  const TrackedPose last = pose_;
  TrackedPose est = Estimate(n);
  Score s = Evaluate(est, frame);
  // The estimate onto the observed surface (pose_refiner.h), kept when the frame's likelihood
  // does not fall.
  if (config_.refine_iterations > 0) {
    RefinerConfig rc;
    rc.iterations = config_.refine_iterations;
    rc.band_m = config_.inlier_sigmas * config_.likelihood_sigma_m;
    rc.sigma_m = config_.likelihood_sigma_m;
    const Eigen::Matrix<double, 6, 6> prior = Information(n, est);
    const Result<RefineResult> refined =
        RefinePose(reference_.first(ref_n_), normals_.first(ref_n_), est, frame, rc, &prior);
    if (refined.ok() && refined->iterations > 0) {
      const Score rs = Evaluate(refined->pose, frame);
      if (rs.sum >= s.sum) {
        est = refined->pose;
        s = rs;
        out.refined = true;
      }
    }
  }
  velocity_t_ = est.t - last.t;
  velocity_q_ = (est.q * last.q.conjugate()).normalized();
  has_velocity_ = true;
  pose_ = est;
  out.pose = est;
  out.inlier_fraction = s.observed > 0 ? static_cast<double>(s.inliers) / s.observed : 0.0;

  // 5. Lost.
  if (s.observed > 0) {
    if (out.inlier_fraction < config_.lost_inlier_fraction) {
      ++collapsed_;
    } else {
      collapsed_ = 0;
    }
  }
  out.collapsed_frames = collapsed_;
  // The noise scale of the next frame: wider while the estimate leaves the frame unexplained.
  if (s.observed > 0 && out.inlier_fraction < config_.tracking_inlier_fraction) {
    noise_scale_ = std::min(config_.max_noise_scale, 2.0 * noise_scale_);
  } else if (s.observed > 0) {
    noise_scale_ = std::max(1.0, 0.5 * noise_scale_);
  }
  if (collapsed_ >= config_.lost_frames) {
    lost_ = true;
    out.lost = true;
  }

  // P^O(t) for the next frame's rule, and swap the pools.
  previous_n_ = Subsample(object_cloud, previous_cloud_);
  previous_pose_ = est;
  std::span<Particle> tmp = current_;
  current_ = next_;
  next_ = tmp;
  current_n_ = n;
  return out;
}

}  // namespace gw
