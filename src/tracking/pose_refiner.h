#pragma once
/// \file
/// PoseRefiner: the particle filter's estimate brought onto the depth frame's surface by a few
/// Gauss–Newton steps of point-to-plane alignment with projective association (the alignment
/// KinectFusion tracks with; Newcombe et al. 2011, after Chen & Medioni 1992).
///
/// Why: the filter's estimate is a weighted mean of particles drawn with the process noise, so
/// its error is of the order of the noise and the bin widths (mm, degrees), and the rotation
/// about the viewing axis, seen only through the silhouette in the depth difference the
/// likelihood scores, wanders by degrees. Aligning the reference's points to the observed
/// surface's tangent planes uses every face's normal: on the tests' box (three faces seen) it
/// holds every frame of a 300-frame trajectory within the 2 mm and 1°.
///
/// One step, with the pose T = (R, t) (x = R·r + t, the reference origin at the object's
/// centroid, so rotations act about the object and not about the camera):
///  - each reference point's x is projected to its nearest pixel (u, v) (1 pixel inside the
///    border); skipped when the pixel is the hand's (hand_mask), not the object's (object_mask,
///    when given), has no reading, or its depth is farther than `band_m` from x's (the same
///    surface: the filter's inlier band);
///  - the observed point q = depth·K⁻¹(u, v, 1) and its normal n from the back-projected pixels
///    s pixels left/right and up/down, s the pixels of kNormalBaselineM at that depth (at least
///    1): n = (q₊ᵤ − q₋ᵤ) × (q₊ᵥ − q₋ᵥ), normalised, facing the camera; skipped unless all four
///    neighbours read, none on the hand, each within 3× its lateral distance of q's depth
///    (one surface up to ~72° to the view; no silhouette step);
///  - residual ρ = n·(x − q), Jacobian [(x − t) × n, n] for the update (ω, υ):
///    R ← exp(ω)·R, t ← t + υ; weight 1 / (1 + (ρ/σ)²) (Cauchy, σ = `sigma_m`);
///  - (JᵀWJ/σ² + Λ + μI) δ = −(JᵀWρ/σ² + Λξ), Λ the start's information (`prior`, 0 without),
///    ξ the offset from the start so far, μ = kRefineDamping·trace/6 (without a prior a
///    direction the surface does not constrain, e.g. sliding along a single plane, keeps the
///    start), solved by LDLT (6×6, on the stack).
/// Stops after `iterations` steps, or when the step is below 1 µm and 1 µrad. Fewer than
/// kMinPoints associated points: the pose is returned unchanged (used = that count).
///
/// The caller decides whether the refined pose is better (the filter keeps it when its own
/// likelihood of the frame does not fall). Deterministic; no heap; O(iterations ·
/// reference points) with seven depth reads a point.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "tracking/depth_frame.h"

namespace gw {

/// m: the half-baseline of the image-space normal (left/right, up/down neighbours): the axial
/// noise of one Kinect point at 0.75 m (~0.8 mm) over 2 × 5 mm tilts a normal by ~6°, over the
/// adjacent pixels (2 × 1.5 mm in VGA) by ~20°.
inline constexpr float kNormalBaselineM = 0.005f;
/// Associated points below which no step is taken (six unknowns, and a few points of a sliver
/// constrain nothing).
inline constexpr std::uint32_t kMinRefinePoints = 12;
/// Levenberg damping, a share of the mean diagonal of JᵀWJ.
inline constexpr double kRefineDamping = 1e-4;

struct RefinerConfig {
  std::uint32_t iterations = 3;  ///< Gauss–Newton steps, 0..20 (0: the pose as given)
  double band_m = 0.009;         ///< association: |z_observed − z_point| below this, > 0
  double sigma_m = 0.003;        ///< Cauchy scale of the residual, > 0
};

struct RefineResult {
  TrackedPose pose;              ///< the refined pose (the start when nothing was associated)
  std::uint32_t used = 0;        ///< points associated in the last step
  std::uint32_t iterations = 0;  ///< steps taken
};

/// Refines `start` so that `reference` (object frame: x = R(q)·r + t) lies on `frame`'s surface.
/// `normals`: empty, or one unit normal per reference point (object frame, facing the camera it
/// was seen from: EstimateReferenceNormals); then a point is associated only where its normal,
/// rotated, faces the camera (R·m·x < 0: a face the motion turned away is not matched to the
/// face in front of it) and lies within kMaxNormalAngle of the observed normal (an edge's
/// point is not matched to the neighbouring face).
/// Errors: kInvalidArgument for a bad frame (ValidateDepthFrame's) or config (iterations > 20,
/// band_m or sigma_m not finite > 0, a non-finite start, a normals span of another size than
/// the reference). Never allocates.
/// `prior`: null, or the information (inverse covariance) of `start` in the step's coordinates
/// (ω, υ) about start (rad, m; the particle filter passes its particles' spread): the step then
/// minimises Σ w·ρ²/σ² + ξᵀ·prior·ξ, ξ the pose's offset from start (first order), so where the
/// surface constrains the pose (a face's normal) the frame decides and where it does not
/// (sliding along the faces seen, when one face of a box turns edge-on) the start does.
[[nodiscard]] Result<RefineResult> RefinePose(std::span<const Eigen::Vector3f> reference,
                                              std::span<const Eigen::Vector3f> normals, const TrackedPose& start,
                                              const DepthFrame& frame, const RefinerConfig& config,
                                              const Eigen::Matrix<double, 6, 6>* prior = nullptr);

/// Neighbours the reference normals are fitted to (the point and its kNormalNeighbours nearest).
inline constexpr std::size_t kNormalNeighbours = 8;
/// The largest angle between a reference point's normal and the observed one it is matched to.
inline constexpr float kMaxNormalAngleCos = 0.7071f;  // 45°

/// The normal of each of `points` (any frame): the least-variance direction of it and its
/// kNormalNeighbours nearest points (exact, by a sweep along x over `order`, which the call
/// fills), oriented towards `camera` (the same frame). A point with fewer than 2 neighbours
/// gets (0, 0, 0), which RefinePose never associates. Errors: kInvalidArgument when `order` or
/// `normals` is smaller than `points`. O(m · the points within the k-th neighbour's x-distance)
/// after an O(m log m) sort: ~20 µs for 256 points on a 10 cm object; no heap.
[[nodiscard]] Status EstimateReferenceNormals(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& camera,
                                              std::span<std::uint32_t> order, std::span<Eigen::Vector3f> normals);

}  // namespace gw
