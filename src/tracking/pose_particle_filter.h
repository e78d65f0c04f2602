#pragma once
/// \file
/// The paper's tracker (Mateo, Gil, Torres, Sensors 2016, Sec. 3.4): a KLD-sampling adaptive
/// particle filter (Fox 2001, 2003) over the 6-DoF pose of the object cloud P^O.
///
/// State: the pose T = (t, q) that maps the reference cloud (P^O subsampled to at most
/// `reference_points`, in its own frame) into the camera frame: x_cam = R(q)·r + t. SetTarget
/// puts the reference frame's origin at the cloud's centroid with the camera's axes, so the
/// first pose is (centroid, identity).
///
/// One Update per depth frame:
///  1. KLD sampling (Fox 2003, Table 1): draw a parent from the previous weighted set (Vose alias
///     table), propagate it by the motion model, put it in the new pool and its 6-D bin in the
///     bin set, until n >= max(min_particles, KldBound(k)) or n == max_particles. γ(t) = n.
///     Motion model: with probability velocity_share the constant-velocity step (the last
///     estimated frame-to-frame motion) is applied first; then Gaussian noise, position per axis
///     σ = process_noise_position_m, rotation a camera-frame rotation vector per axis
///     σ = process_noise_rotation_rad, about the reference origin (R' = exp(ω)·R); both σ
///     times the noise scale s (below).
///     Noise scale: s = 1 while the estimate explains the frame; after a frame whose estimate
///     has observed points but an inlier fraction below tracking_inlier_fraction (the object
///     moved beyond the particles' reach: a slip, a lift), s doubles for the next frame, up to
///     max_noise_scale, and halves back towards 1 once the estimate explains the frame again.
///     The KLD bound then draws more particles by itself (more bins are occupied); the
///     rotation σ grows with √s only (a slip is mostly a translation, and a wide rotation draw
///     leaves the quaternion average a poor estimate), and the target rule (step 2) waits until
///     s is back to 1 (γ is high because the draw is wide, and the estimate that would map
///     P^O(t-1) is the one that lost the object). Without it
///     (max_noise_scale 1) a box that starts to slide at 9 mm per frame is left behind within
///     three frames and never found again (the test); PCL's tutorial instead draws with
///     σ = 15 mm every frame.
///     Bins: floor(t / bin_position_m) per camera axis; floor(ω / bin_rotation_rad) per
///     component of the rotation vector of q·q̂⁻¹, q̂ the previous estimate (relative to the
///     estimate, so the bins do not wrap at π while the object turns).
///  2. The paper's target rule: Γ(t-1) = μ + σ of γ(1..t-1) (RunningStats, once two counts
///     exist); when Γ(t-1) < γ(t), replace_target and s = 1, the reference becomes P^O(t-1), the cloud
///     passed to the previous Update, mapped into the reference frame by the pose estimated then
///     (so the pose stays continuous). Then γ(t) joins the statistics.
///  3. Likelihood, no kd-tree: each reference point, moved by the particle, is projected with the
///     pinhole intrinsics to its nearest pixel; z_observed is that pixel's depth, or the
///     bilinear depth of the four pixel centres around the projection when they are one surface
///     (all read, none on the hand, spread below inlier_sigmas·σ). With d = z_observed -
///     z_predicted (the depth difference along the optical axis) the per-point term is
///     ℓ = -min(d²/(2σ²), c), c = inlier_sigmas²/2 (a truncated quadratic: a Gaussian inlier
///     model with a constant outlier floor), σ = likelihood_sigma_m. A point that falls on a
///     hand pixel (mask non-zero), off the image or behind the camera is occluded: it scores
///     ℓ = -1/2, as an inlier at one σ would, so covering the object neither rewards nor
///     punishes a pose. A pixel without a reading (depth 0, NaN or < 0) is an outlier (ℓ = -c),
///     and so is a pixel that sees the frame's background plane (the table) where the point
///     does not lie on it (DepthFrame::background_plane), and, when the frame has an object
///     mask (the pixels of P^O(t)), a pixel outside it. log w = likelihood_gain · mean(ℓ); the
///     weights are exp(log w - max log w) (normalised by the maximum before exponentiating).
///     Per frame the pixels around the last estimate are read once into a cache (depth, verdict,
///     smooth block: kLikelihoodCachePixels); a point whose pixel is there reads one entry, any
///     other reads the frame. The terms are the same bit for bit either way. Each point moved
///     by the pose is computed by coordinate column (Eigen's packets) before the per-point pass.
///  4. Estimate: the weighted mean of t and the weighted quaternion average (Markley et al.
///     2007: the principal eigenvector of Σ w q qᵀ), sign-aligned with the previous estimate.
///     The inlier fraction is that of the estimate: points with |d| < inlier_sigmas·σ over the
///     points that are neither occluded nor off the image.
/// 4b. Refinement (refine_iterations > 0; not in the paper, off by default): the estimate is
///     aligned to the frame's surface by RefinePose (pose_refiner.h: point-to-plane
///     Gauss–Newton, band inlier_sigmas·σ, Cauchy scale σ, the reference's normals, and as its
///     prior the information of the weighted particles about the estimate, floored by one
///     frame's process noise), and the refined pose replaces it when the likelihood above of
///     the refined pose is not lower. The particles are left as drawn; the velocity and the
///     inlier fraction are the refined pose's. Measured on the tests' box (300 frames, six scene
///     seeds): worst frame 1.3-2.0 mm and 1.7-2.7° (without: 1.8-3.0 mm, 2.2-4.0°), rms
///     0.46-0.59 mm and 0.54-0.64° (0.62-0.74 mm, 0.81-1.14°). Off by default because it
///     weakens the paper's cue: γ(t) under the tests' dent is then not higher than for the
///     rigid control (the estimate follows the dented surface; the weights' spread no longer
///     grows).
///  5. Lost: a frame whose estimate has observed points but an inlier fraction below
///     lost_inlier_fraction is a collapse; lost_frames collapses in a row make the filter lost
///     (a frame with every point occluded neither counts nor resets). A lost filter refuses
///     Update (kFailedPrecondition) until Reinitialize.
///
/// Limits, measured on the tests' ray-cast box (QVGA, 0.75 m, Kinect noise, 3 mm and 1° per
/// frame): with a fixed target, rms error 0.6-0.8 mm and 0.7-1.1°, worst frame 1.8-3.2 mm and
/// 2.5-5° (rotation about the viewing axis is seen only through the silhouette); with the paper's
/// target rule every replacement bakes that frame's estimate error into the reference, and the
/// pose drifts (rms 2-3 mm, 4-7° over 300 frames).
///
/// Deterministic: the same config (seed included) and inputs give bit-identical outputs;
/// single-threaded. Memory: everything from the Arena at Init (see Init), none per Update; 0
/// heap allocations after Init.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/arena.h"
#include "core/status.h"
#include "geometry/point.h"
#include "tracking/alias_sampler.h"
#include "tracking/depth_frame.h"
#include "tracking/bin_set.h"
#include "tracking/kld_bound.h"
#include "tracking/rng.h"
#include "tracking/running_stats.h"

namespace gw {

struct TrackerConfig {
  std::uint32_t max_particles = 500;          ///< Pool size (both buffers); the cap on γ(t).
  std::uint32_t min_particles = 50;           ///< Fewest particles KLD sampling draws per frame.
  double epsilon = 0.2;                       ///< KLD error bound (Fox's ε), in (0, 1).
  double delta = 0.99;                        ///< KLD confidence 1 - δ of Fox's paper, in (0, 1).
  KldZMode z_mode = KldZMode::kFox;           ///< How z is computed from delta (kld_bound.h).
  double bin_position_m = 0.004;              ///< KLD bin width of each position axis (4 σ).
  double bin_rotation_rad = 0.03;             ///< KLD bin width per rotation-vector axis (3.75 σ).
  double process_noise_position_m = 0.001;    ///< σ per axis of the position noise per frame.
  double process_noise_rotation_rad = 0.008;  ///< σ per axis of the rotation noise per frame.
  double velocity_share = 0.7;                ///< Fraction of particles moved by the last motion.
  std::uint32_t reference_points = 256;       ///< Most reference points kept from P^O.
  double likelihood_sigma_m = 0.003;          ///< σ of the depth-difference inlier model.
  double inlier_sigmas = 3.0;          ///< |d| below this many σ is an inlier; the term's cap.
  double likelihood_gain = 40.0;       ///< log w = gain · mean per-point term.
  double lost_inlier_fraction = 0.05;  ///< Below this inlier fraction a frame is a collapse.
  std::uint32_t lost_frames = 10;      ///< Collapses in a row that make the filter lost.
  double tracking_inlier_fraction = 0.8;  ///< Below this the noise scale grows (in [0, 1]).
  double max_noise_scale = 16.0;          ///< Largest noise scale s, in [1, 1000] (1: fixed noise).
  bool replace_target = true;          ///< The paper's Γ(t-1) < γ(t) target replacement.
  /// Gauss–Newton steps that bring the estimate onto the frame's surface (step 4b), 0..20;
  /// 0 (the default): the particles' mean alone, as the paper.
  std::uint32_t refine_iterations = 0;
  std::uint64_t seed = 2016;           ///< Seed of the filter's Pcg32.

  /// kInvalidArgument naming the first bad field (e.g. "tracker.epsilon must be in (0, 1)").
  [[nodiscard]] Status Validate() const;
};

struct TrackerOutput {
  TrackedPose pose;                    ///< The estimate (step 4).
  std::uint32_t particles = 0;         ///< γ(t).
  double gamma_threshold = 0.0;        ///< Γ(t) = μ + σ of γ(1..t).
  std::uint32_t bins = 0;              ///< Occupied KLD bins k.
  bool target_replaced = false;        ///< The reference became P^O(t-1) this frame.
  double inlier_fraction = 0.0;        ///< Of the estimate (step 4).
  std::uint32_t collapsed_frames = 0;  ///< Collapses in a row so far.
  double noise_scale = 1.0;            ///< The noise scale s this frame's particles were drawn with.
  bool refined = false;                ///< The estimate is the refined one (step 4b).
  bool lost = false;                   ///< This frame made the filter lost.
};

/// The likelihood's pixel cache (Update): per frame, the pixels in a box around the object's
/// last pose, each with its depth, its verdict (hand, not the object's, or the object's) and
/// whether the 2×2 block it starts is one smooth surface for the bilinear depth, so a point
/// there reads one 8-byte entry, not the depth, hand and object masks at five pixels. A point
/// outside the box reads the frame as without it: the scores are the same bit for bit either
/// way (tested); the box only decides the speed. 192×192 pixels covers a 14 cm object at 0.5 m
/// (fx 525) with its particles' spread; a larger one is cut to it around its centre.
inline constexpr std::size_t kLikelihoodCachePixels = 192 * 192;

class PoseParticleFilter {
 public:
  /// Validates `config` and carves every buffer from `arena` (a sizing arena only counts): two
  /// particle pools (64 bytes a particle each) and the weights (8), the alias table (20), the
  /// bin set (28 bytes a slot, slots the power of two >= 2·max_particles), four point buffers
  /// (12·reference_points bytes each: the reference, its normals, the previous cloud, a scratch),
  /// the normals' sweep order (4·reference_points) and the likelihood's columns (32·reference_points:
  /// the reference by coordinate, and per point its projection, depth, inverse depth and plane
  /// term): 128,176 bytes at the defaults (500 particles, 256 points); and the likelihood's
  /// pixel cache, 8·cache_pixels bytes (294,912 at kLikelihoodCachePixels; 0: no cache, every
  /// point reads the frame). Errors: Validate's kInvalidArgument; kResourceExhausted from the
  /// arena. On error the filter stays uninitialised.
  [[nodiscard]] Status Init(const TrackerConfig& config, Arena& arena,
                            std::size_t cache_pixels = kLikelihoodCachePixels);

  /// Sets the reference from `object_cloud` (points with valid != 0, subsampled evenly in
  /// index order to at most reference_points), the pose to (centroid, identity), all particles
  /// to that pose; resets Γ, the velocity, the previous cloud and the lost state.
  /// Errors: kFailedPrecondition (not initialised), kInvalidArgument (fewer than 3 valid
  /// points); nothing changes on error. O(cloud size + max_particles).
  [[nodiscard]] Status SetTarget(std::span<const Point> object_cloud);

  /// Replaces the reference by `object_cloud` (camera frame), mapped into the reference frame
  /// by the current estimate; particles, pose and statistics are kept. Errors as SetTarget, and
  /// kFailedPrecondition before SetTarget. O(cloud size).
  [[nodiscard]] Status ReplaceTarget(std::span<const Point> object_cloud);

  /// One filter step (steps 1-5 above) on `frame`; `object_cloud` is P^O(t), kept (subsampled)
  /// for the target rule of the next frame (may be empty: then no replacement next frame).
  /// Errors, nothing changed: kFailedPrecondition (not initialised, no target, or lost),
  /// kInvalidArgument (neither or both depth forms, depth or mask size not width·height, width
  /// or height 0, fx/fy not > 0, depth_scale not > 0),
  /// kInternal (a bug: the alias table refused the previous weights).
  /// Complexity O(γ·reference_points) for the likelihood plus O(γ) sampling; no heap.
  Result<TrackerOutput> Update(const DepthFrame& frame, std::span<const Point> object_cloud);

  /// Restarts tracking around `pose` (all particles there, velocity zero, not lost); the
  /// reference and Γ are kept. kFailedPrecondition before SetTarget.
  [[nodiscard]] Status Reinitialize(const TrackedPose& pose);
  /// Reinitialize around the last estimate.
  [[nodiscard]] Status ReinitializeAtLastPose() { return Reinitialize(pose_); }

  [[nodiscard]] const TrackedPose& pose() const { return pose_; }
  [[nodiscard]] bool lost() const { return lost_; }
  [[nodiscard]] bool has_target() const { return reference_.size() > 0 && ref_n_ > 0; }
  /// The reference cloud in its own frame (for tests and display).
  [[nodiscard]] std::span<const Eigen::Vector3f> reference() const {
    return reference_.first(ref_n_);
  }
  [[nodiscard]] const TrackerConfig& config() const { return config_; }

  /// A box of pixels: columns [u0, u0 + w), rows [v0, v0 + h); empty when w = 0.
  struct PixelBox {
    std::uint32_t u0 = 0, v0 = 0, w = 0, h = 0;
  };
  /// The likelihood's pixel cache of the last Update (empty without one: capacity 0, no
  /// target point in front of the camera, or a box under 3×3 pixels).
  [[nodiscard]] const PixelBox& cache_box() const { return cache_box_; }

 private:
  struct Particle {
    TrackedPose pose;
  };
  struct Score {
    double sum = 0.0;  // Σ ℓ over the reference points
    std::uint32_t inliers = 0;
    std::uint32_t observed = 0;
  };
  // One pixel of the likelihood's cache: depth as Evaluate reads it, the verdict, and whether
  // the 2×2 block with this pixel at its top left is one smooth surface (all read, none on the
  // hand, spread below the inlier band).
  // kForeign: not the object's pixel (the object mask), or no depth reading.
  enum class PixelKind : std::uint8_t { kObject, kHand, kForeign };
  struct CachedPixel {
    float z;
    PixelKind kind;
    std::uint8_t smooth;
    std::uint16_t pad;
  };

  Score Evaluate(const TrackedPose& pose, const DepthFrame& frame) const;
  template <typename DepthAt>
  Score EvaluateWith(const TrackedPose& pose, const DepthFrame& frame, DepthAt depth_at) const;
  // The cache's box for this frame: the reference's pixels under the last estimate, widened by
  // the particles' reach (3σ of the frame's noise and the velocity), clipped to the image and
  // cut to the capacity; then fills it from `frame`.
  template <typename DepthAt>
  void BuildCache(const DepthFrame& frame, DepthAt depth_at, double sigma_t, double sigma_r);
  // The first n points of reference_ become the reference: copied into the coordinate columns
  // ref_x_, ref_y_, ref_z_, and their normals estimated as seen from `camera` (reference frame).
  // Every change of the reference goes through here.
  void AdoptReference(std::size_t n, const Eigen::Vector3f& camera);
  BinKey KeyOf(const TrackedPose& pose) const;
  // Draws the pose's next state with the frame's process noise (sigma_t m, sigma_r rad).
  void Propagate(TrackedPose& pose, double sigma_t, double sigma_r);
  // Subsamples the valid points of `cloud` into `out` (camera frame); returns the count kept.
  std::size_t Subsample(std::span<const Point> cloud, std::span<Eigen::Vector3f> out) const;
  void ResetParticles(const TrackedPose& pose);
  // The reference's normals (pose_refiner.h), seen from `camera` in the reference frame.
  void UpdateNormals(const Eigen::Vector3f& camera);
  TrackedPose Estimate(std::size_t n) const;
  // The information (inverse covariance) of the estimate from the weighted particles.
  Eigen::Matrix<double, 6, 6> Information(std::size_t n, const TrackedPose& est) const;

  TrackerConfig config_;
  bool initialised_ = false;
  double z_ = 0.0;
  Pcg32 rng_;
  std::span<Particle> pool_a_, pool_b_;
  std::span<Particle> current_;  // the weighted set of the last frame
  std::span<Particle> next_;
  std::size_t current_n_ = 0;
  std::span<double> weights_;
  AliasSampler alias_;
  BinSet bins_;
  std::span<Eigen::Vector3f> reference_;
  std::size_t ref_n_ = 0;
  std::span<Eigen::Vector3f> previous_cloud_;  // P^O(t-1), camera frame
  std::size_t previous_n_ = 0;
  TrackedPose previous_pose_;  // the estimate when P^O(t-1) was seen
  std::span<Eigen::Vector3f> scratch_;
  std::span<Eigen::Vector3f> normals_;  // of the reference, its frame
  std::span<std::uint32_t> order_;      // EstimateReferenceNormals' sweep order
  // The likelihood's columns (Evaluate): the reference by coordinate, and per point the pixel
  // coordinates, depth, inverse depth and plane term n·p of the pose being scored. The second
  // group is scratch, written by every Evaluate through the views.
  std::span<float> ref_x_, ref_y_, ref_z_;
  std::span<float> col_u_, col_v_, col_z_, col_inv_z_, col_np_;
  std::span<CachedPixel> cache_;  // the likelihood's pixel cache, cache_box_ row-major
  PixelBox cache_box_;
  TrackedPose pose_;
  bool has_velocity_ = false;
  Eigen::Vector3d velocity_t_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond velocity_q_ = Eigen::Quaterniond::Identity();
  RunningStats gamma_stats_;
  std::uint32_t collapsed_ = 0;
  bool lost_ = false;
  double noise_scale_ = 1.0;
};

}  // namespace gw
