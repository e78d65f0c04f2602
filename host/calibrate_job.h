#pragma once
/// \file
/// graspwatch calibrate (issue #19): camera_T_base measured with the marker board on the hand
/// base (paper Eq. 3: C_T_f = C_T_MA · MA_T_FA · FA_T_f, up to FA).
///
/// Frames: camera x right, y down, z forward (calibration/board_pose.h); MA the board frame and
/// FA the hand base (board.yaml, calibration/marker_board.h); camera_T_base maps hand-base
/// coordinates into the camera frame (rig.yaml's key, row-major 4x4, metres). Per frame:
/// camera_T_base_i = C_T_MA,i · MA_T_FA, C_T_MA,i from EstimateBoardPose over the detected
/// corners, with the board's plane from the depth image as a prior.
///
/// Frame rules (each rejected frame is counted with its reason):
///  - tags: at least MinBoardTags(board) of the board's tags detected (ids not on the board are
///    ignored and named if nothing else is seen);
///  - scale: the image-only pose's distance to the board plane within 2 % (+ 5 mm) of the depth
///    plane's (a wrong tag_size moves the image pose, not the depth); only with the depth plane;
///  - reprojection RMS at most kMaxFrameRmsPx;
///  - outliers (RejectPoseOutliers): translation farther from the per-axis median than
///    max(1 mm, 3 · 1.4826 · MAD), or rotation farther from the medoid rotation than
///    max(0.2°, 3 · 1.4826 · MAD).
/// The result needs at least max(3, ⌈N/2⌉) frames of the N read, else nothing is printed as a
/// result and nothing written. Averaging: translation mean; rotation the quaternion average
/// (Markley et al. 2007: the principal eigenvector of Σ q qᵀ).
///
/// Not the frame path: it reads files, allocates (a frame's images, the detections, O(N) per-frame
/// results) and runs libapriltag. Complexity: O(N · (detection + EstimateBoardPose)) for N frames,
/// plus O(N²) for the medoid rotation.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "calibration/marker_board.h"
#include "core/status.h"
#include "host/board_frame.h"  // MinBoardTags, kMaxFrameRmsPx: the per-frame rules

namespace gw::host {

struct CalibrateJobOptions {
  std::string session;  ///< TUM-style folder or FILE.gwrec; or empty with `sensor`
  std::string sensor;   ///< OpenNI2 URI (graspwatch://PATH serves a session as a device)
  bool use_sensor = false;
  std::string board;    ///< board.yaml; default: the session's own
  int frames = 30;
  std::string write;    ///< rig.yaml or graspwatch.yaml whose camera_T_base is replaced
  bool quiet = false;
};

/// Runs the command; the result on stdout, errors on stderr ("graspwatch calibrate: ...").
/// Returns 0 (calibrated; written if asked), 1 (the frames do not give a calibration: board
/// not seen, too few tags, wrong size, frames disagree; or the write failed), 2 (an input that
/// cannot be used: session, sensor, board file, rig.yaml). Nothing is written unless 0.
int CalibrateJob(const CalibrateJobOptions& o);

/// Which of `poses` are outliers by the rule above (true = rejected). O(n²) (the medoid).
[[nodiscard]] std::vector<bool> RejectPoseOutliers(std::span<const Eigen::Isometry3d> poses);

/// Mean translation and quaternion-averaged rotation of `poses` (not empty).
[[nodiscard]] Eigen::Isometry3d AveragePoses(std::span<const Eigen::Isometry3d> poses);

/// Per-axis sample standard deviation of `poses` about `mean`: [ωx ωy ωz tx ty tz] with ω the
/// rotation vector of R_i · R_meanᵀ (rad, about the camera axes) and t in metres.
[[nodiscard]] Eigen::Matrix<double, 6, 1> PoseSpread(std::span<const Eigen::Isometry3d> poses,
                                                     const Eigen::Isometry3d& mean);

/// The text of a session's rig.yaml (top-level `camera_T_base`) or of a deployment's
/// graspwatch.yaml (`hand: camera_T_base`, indented) with that key's value replaced by `m`
/// (row-major, 10 significant digits, rows on lines aligned under the `[`); every other byte
/// (comments, other keys, the line endings, a comment after the `]`) kept. `name` names the file
/// in messages (and its folder resolves a graspwatch.yaml's relative paths). Errors
/// (kInvalidArgument, naming the file and line): neither file kind parses; no such key, or it
/// appears twice; its value not a flow sequence `[...]` or one holding a comment (that would be
/// lost). kInternal if the result does not read back with the new matrix (and, for a rig.yaml,
/// every other field unchanged).
[[nodiscard]] Result<std::string> ReplaceCameraTBase(std::string_view rig_text, const Eigen::Matrix4d& m,
                                                     std::string_view name = "rig.yaml");

/// Replaces the file at `path` with `text` atomically: a temporary file in the same folder
/// (the original's permissions), written and fsync'ed, the previous contents `previous` kept as
/// `path`.bak (written the same way), then renamed onto `path` and the folder fsync'ed.
/// Errors: kUnavailable naming the file and the OS's reason; on error `path` is untouched and
/// no temporary file is left.
[[nodiscard]] Status ReplaceFileKeepingBackup(const std::string& path, std::string_view text,
                                              std::string_view previous);

}  // namespace gw::host
