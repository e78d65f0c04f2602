#pragma once
/// \file
/// camera_T_board from detected AprilTag corners (paper Eq. 3: C_T_MA), optionally constrained
/// by the board's plane as the depth image sees it.
///
/// Method (all fixed-size, no heap; see board_pose.cpp for the reasoning):
///  1. correspondences: every corner of every detected tag, board point X = board_T_tag ·
///     TagCorner(i) against its pixel;
///  2. initial pose: the DLT homography (Hartley-normalised) from the board's best-fit plane to
///     normalised image coordinates, decomposed into [r1 r2 t] and orthonormalised;
///  3. a second candidate: the first's board plane reflected about the line of sight to the
///     corners' centroid. This is the two-fold ambiguity of a small planar target that IPPE
///     (Collins & Bartoli 2014) solves in closed form; here the mirror (exact under weak
///     perspective) is only a starting point, and both candidates are refined;
///  4. Levenberg–Marquardt on SE(3) (left perturbation) minimising the squared reprojection
///     error in pixels; the candidate with the lower error wins, unless a depth plane is given:
///     then the candidate whose normal agrees with the depth plane wins and is refined again with
///     the plane as a prior (residuals: the corners' distances to the depth plane);
///  5. covariance σ²(JᵀJ)⁻¹ at the optimum, σ² = Σr² / (2N − 6) from the pixel residuals.
///
/// Frames: camera x right, y down, z forward (pixels u = fx x/z + cx, v = fy y/z + cy, no
/// distortion: pass undistorted corners). Tag and board frames: "calibration/marker_board.h".

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "calibration/marker_board.h"
#include "core/status.h"
#include "geometry/point.h"

namespace gw::calib {

/// One detected tag: its id and its four corners in pixels, in AprilTag 3's order
/// (`apriltag_detection_t::p[0..3]`, see marker_board.h).
struct TagDetection {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners{};
};

/// A depth image registered to the colour camera: same intrinsics, k.width x k.height raw
/// values, row-major; raw 0 = no measurement; metres = raw / depth_scale.
struct DepthView {
  std::span<const std::uint16_t> depth;
  float depth_scale = 1000.0f;
};

struct BoardPoseOptions {
  /// Levenberg–Marquardt iterations per candidate.
  int max_iterations = 50;
  /// Also refine the mirrored candidate (step 3). Off: the homography's pose only.
  bool try_mirrored = true;
  /// How well the depth plane is trusted, metres (σ of the board's distance along its normal);
  /// covers the sensor's noise and bias at the board. Only with a DepthView.
  double plane_sigma_m = 0.002;
  /// Fewest valid depth pixels inside the tags for the plane to be used.
  std::size_t min_plane_points = 50;
};

struct BoardPose {
  /// C_T_MA: board coordinates into the camera frame.
  Eigen::Isometry3d camera_T_board = Eigen::Isometry3d::Identity();
  /// Covariance of [ω; t] (rad, m): ω a rotation vector applied on the left in the camera frame
  /// (R_true ≈ Exp(ω) R), t the board origin in the camera frame.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// Per-corner reprojection error |measured − projected|, px, in the order the detections
  /// and their corners were given; corner_count = 4 · tags used.
  std::array<double, kMaxBoardCorners> corner_error_px{};
  std::size_t corner_count = 0;
  /// RMS of the corner errors, px; σ (px) estimated from them (√(Σr² / (2N − 6))).
  double rms_px = 0.0;
  double sigma_px = 0.0;
  /// The other local minimum (step 3) after refinement, and its RMS error (px); infinity if it
  /// was not tried or did not converge to a distinct pose.
  Eigen::Isometry3d alternative = Eigen::Isometry3d::Identity();
  double alternative_rms_px = std::numeric_limits<double>::infinity();
  /// The depth plane was used (fit from plane_points pixels, RMS plane_rms_m about it).
  bool used_depth_plane = false;
  std::size_t plane_points = 0;
  double plane_rms_m = 0.0;
  /// Normal (unit, pointing away from the camera) and offset of the depth plane n·p = d.
  Eigen::Vector3d plane_normal = Eigen::Vector3d::Zero();
  double plane_offset_m = 0.0;
};

/// Estimates camera_T_board from `tags` (any order, each id at most once, every id on the
/// board). With `depth`, the board plane fitted to the depth pixels inside the detected tags
/// chooses between the two minima and constrains the pose (step 4); with too few depth points
/// the pose is the image-only one and used_depth_plane is false.
/// Errors (kInvalidArgument): no tags (fewer than 4 corners); more than kMaxBoardTags; an id
/// not on the board or given twice; a non-finite corner; corners collinear in the image or on
/// the board (no homography); intrinsics not finite / fx, fy <= 0; an invalid board
/// (ValidateBoard); a depth span not k.width·k.height or depth_scale <= 0. kFailedPrecondition
/// if the homography puts the board behind the camera or the optimisation diverges (non-finite).
/// Complexity O(tags · iterations), plus O(pixels inside the tags) with depth. Memory: about 30 KB of
/// stack (the correspondences, 9x9 eigen-solver); no heap.
[[nodiscard]] Result<BoardPose> EstimateBoardPose(const Intrinsics& k, const MarkerBoard& board,
                                                  std::span<const TagDetection> tags,
                                                  const BoardPoseOptions& options = {},
                                                  const DepthView* depth = nullptr);

/// Pixel of camera point p (p.z() > 0 assumed). O(1).
[[nodiscard]] Eigen::Vector2d ProjectPinhole(const Intrinsics& k, const Eigen::Vector3d& p);

/// Paper Eq. 3 up to the hand base: camera_T_base = C_T_MA · MA_T_FA. O(1).
[[nodiscard]] Eigen::Isometry3d CameraTBase(const BoardPose& pose, const MarkerBoard& board);

}  // namespace gw::calib
