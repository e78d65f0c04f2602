#pragma once
/// \file
/// One colour (+ depth) frame's marker-board measurement (issue #19): the per-frame part of
/// `graspwatch calibrate` (host/calibrate_job.h), shared with the drift check of `graspwatch run`
/// (host/drift_check.h), so both apply the same rules.
///
/// The board's tags are found by libapriltag (drivers/markerboard/apriltag_detector.h), the
/// pose solved by calibration/board_pose.h (image only, then with the board's plane from the
/// depth image as a prior) and camera_T_base = C_T_MA · MA_T_FA (paper Eq. 3). A frame is
/// refused, with its reason, when it shows fewer than MinBoardTags of the board's tags, when the
/// image-only pose and the depth plane put the board at distances more than 2 % + 5 mm apart (a
/// wrong tag_size), or when its reprojection RMS is over kMaxFrameRmsPx.
///
/// Not the frame path: it allocates (libapriltag, the detections); O(pixels + tags · LM).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "calibration/board_pose.h"
#include "calibration/marker_board.h"
#include "core/status.h"
#include "markerboard/apriltag_detector.h"

namespace gw::host {

/// Reprojection RMS above which a frame is refused, px.
inline constexpr double kMaxFrameRmsPx = 2.0;

/// Fewest of the board's tags a frame must show: 1 for a one-tag board, else
/// max(2, ⌈tags / 2⌉) (a board half hidden by the hand still calibrates).
[[nodiscard]] int MinBoardTags(const calib::MarkerBoard& board);

/// Why a frame was not used; the order is the order of the checks (kOutlier: calibrate's
/// comparison of frames, not a per-frame rule).
enum class BoardReject { kNone, kNoTag, kFewTags, kSolve, kScale, kReprojection, kOutlier };

/// "used", "no tag of the board seen", ...; never null.
const char* BoardRejectName(BoardReject r);

struct BoardFrame {
  int index = 0;
  BoardReject reject = BoardReject::kNone;
  std::string detail;                 ///< why it was refused, with figures
  Eigen::Isometry3d camera_T_base = Eigen::Isometry3d::Identity();
  double board_distance_m = 0.0;      ///< camera to MA's origin
  bool used_depth = false;            ///< solved with the depth plane
  std::vector<calib::TagDetection> tags;  ///< the board's tags seen
  std::vector<int> foreign;           ///< ids seen that are not on the board
  std::vector<double> corner_error_px;
};

/// What the solve needs of the camera.
struct BoardCamera {
  Intrinsics k;
  float depth_scale = 1000.0f;  ///< raw depth units per metre
};

/// Measures the board in one frame (rgb: 3·width·height bytes; depth: empty or width·height)
/// into `out` (reset first). A refused frame is OK with out.reject set. Errors: the detector's
/// (kInvalidArgument: wrong image size).
[[nodiscard]] Status MeasureBoardFrame(board::AprilTagDetector& detector, const calib::MarkerBoard& board,
                                       const BoardCamera& camera, std::span<const std::uint8_t> rgb,
                                       std::span<const std::uint16_t> depth, BoardFrame& out);

}  // namespace gw::host
