#pragma once
/// \file
/// PlateBend: how far a plate-like object (an insole) has bent since before contact, in
/// metres at its far ends — the deformation measure for plates, in place of the shape
/// channel's thickness.
///
/// Why: a plate pinched near one end bends as a whole; its largest displacement is at the far
/// end, 10–20 cm from any fingertip, where no local curvature (c ≈ r²/(24R²) ≈ 4e-6 for a
/// 3 mm bend over 25 cm) and no fingertip sees it. The shape channel's thickness sees it, but
/// in units of its noise, not of displacement: the same thickness change is a 2.8 mm bend
/// with the pinch near the centre and a 3.2 mm bend with it off-centre (no σ threshold serves
/// both). A fit over the whole plate measures the displacement itself: the
/// 3 mm a deformation is defined by (issue #3's truth) becomes the threshold, in metres.
///
/// Method. Frame: the first Update with at least kMinPlatePoints valid points (all finite;
/// ComputeObjectFrame, shape_features.h, the shape channel's own frame) fixes the centre
/// (centroid), the normal e0 (smallest PCA axis, turned towards `viewpoint`) and the major axis
/// e2; plate() = that frame's thickness √λ0 is below kPlateRatio of its width √λ1 (an insole
/// seen face-on: ~0.04; a box, a cup: > 0.3). In that FIXED frame each frame's points are
/// fitted with z = a0 + a1 x + a2 x², x = e2·(p − centre), z = e0·(p − centre) (least squares,
/// normal equations in double): a bend along the major axis, the plate's only soft direction
/// at this aspect. Before the latch (`frozen` false: the object is motionless, the paper's t0)
/// the reference is the mean of the frames' coefficients and the extent [x_min, x_max] the
/// span of every point seen. From the latch on, each frame is fitted without the points within
/// kTipExclusion of a fingertip (the local dent under a tip is the indentation channel's, and
/// it would pull a quadratic), and its displacement is the largest |Δz(x)| of the difference
/// quadratic over the extent (its ends or its vertex); displacement() is the median of the last
/// 3 frames (one frame's fit never decides alone).
/// Its accuracy against the simulator's displacement: docs/decisions.md.
/// What it cannot tell: a plate moved rigidly (slid, lifted) reads as displaced by how far it
/// moved; a bend across the plate's width or a twist is not in the model (it reads its mean
/// along x only); a real insole's bend is a beam's curve, which a quadratic approximates over
/// a plate but does not equal (the simulator's bend IS a quadratic: on simulated data the model
/// is exact, on real data it is an approximation — untested here).
/// Errors: none; a frame that cannot be fitted (fewer than kMinPlatePoints points left,
/// singular) measures nothing and leaves displacement() as it was.
/// Memory: inline, < 200 bytes. Complexity: O(points × tips) per frame. Never allocates.

#include <array>
#include <span>

#include <Eigen/Core>

#include "core/status.h"
#include "geometry/point.h"

namespace gw {

/// Fewest valid points to fix the frame or fit a frame.
inline constexpr std::size_t kMinPlatePoints = 100;
/// plate(): thickness √λ0 below this fraction of the width √λ1.
inline constexpr double kPlateRatio = 0.15;
/// m: object points this close to a fingertip centre are left out of the fit after the latch
/// (about three fingertip radii: a tip's dent in a plate is a few centimetres wide).
inline constexpr float kTipExclusion = 0.04f;

struct PlateBendConfig {
  /// m: a plate whose displacement() reaches this is deforming (a deformation pulse); 0 = off.
  /// 3 mm: the displacement the suite's truth calls deformed, about what a Kinect resolves at
  /// 1 m (issue #3).
  float threshold = 0.003f;
};

/// kInvalidArgument naming `plate.bend` if threshold is not in [0, 0.05] m.
[[nodiscard]] Status ValidatePlateBendConfig(const PlateBendConfig& c);

class PlateBend {
 public:
  /// A new grasp: no frame, no reference, no displacement.
  void Reset() { *this = PlateBend(); }
  /// One frame of the object's points P^O (entries with valid == 0 skipped), the fingertip
  /// centres and the viewpoint, all in the same frame; `frozen` = the contact latch (t0) has
  /// passed. See the file comment.
  void Update(std::span<const Point> points, std::span<const Eigen::Vector3f> tips,
              const Eigen::Vector3f& viewpoint, bool frozen);
  /// The frame is fixed and plate-like.
  [[nodiscard]] bool plate() const { return have_frame_ && plate_; }
  /// m, >= 0: median of the last 3 measured frames' largest displacement since the reference
  /// (0 before the latch, or without a reference).
  [[nodiscard]] float displacement() const { return displacement_; }
  /// Frames averaged into the reference.
  [[nodiscard]] int reference_frames() const { return reference_count_; }
  /// The extent [x_min, x_max] (m) along the major axis, measured before the latch.
  [[nodiscard]] float extent_min() const { return static_cast<float>(x_min_); }
  [[nodiscard]] float extent_max() const { return static_cast<float>(x_max_); }

 private:
  using Quadratic = std::array<double, 3>;  // a0, a1, a2
  // Fits the quadratic to the valid points farther than `exclusion` from every tip.
  [[nodiscard]] bool Fit(std::span<const Point> points, std::span<const Eigen::Vector3f> tips,
                         float exclusion, Quadratic& q) const;
  void FixFrame(std::span<const Point> points, const Eigen::Vector3f& viewpoint);
  void Push(float d);

  bool have_frame_ = false;
  bool plate_ = false;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d e0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d e2_ = Eigen::Vector3d::Zero();
  double x_min_ = 0.0, x_max_ = 0.0;
  Quadratic reference_sum_{};
  int reference_count_ = 0;
  std::array<float, 3> window_{};
  int window_count_ = 0;
  int window_head_ = 0;
  float displacement_ = 0.0f;
};

}  // namespace gw
