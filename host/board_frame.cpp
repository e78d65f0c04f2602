#include "host/board_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gw::host {
namespace {

// A wrong tag_size moves the image-only pose along the line of sight (by the size ratio when the
// tags' spacing scales too; less when it does not: 50 mm stated for the simulator's 40 mm tags
// puts the board 7 % too far); the depth plane does not move. With the right size the two agree
// within 0.25 % on the simulated sessions (0.5-0.8 m); 2 % + 5 mm leaves room for the depth's bias.
constexpr double kScaleTolerance = 0.02;
constexpr double kScaleSlackM = 0.005;

std::string IdList(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < 8; ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > 8) s += ", ...";
  return s;
}

void Solve(const calib::MarkerBoard& board, const BoardCamera& cam, std::span<const std::uint16_t> depth,
           BoardFrame& r) {
  const Result<calib::BoardPose> image = calib::EstimateBoardPose(cam.k, board, r.tags);
  if (!image.ok()) {
    r.reject = BoardReject::kSolve;
    r.detail = image.status().message();
    return;
  }
  calib::BoardPose pose = *image;
  if (!depth.empty()) {
    const calib::DepthView view{depth, cam.depth_scale};
    const Result<calib::BoardPose> with = calib::EstimateBoardPose(cam.k, board, r.tags, {}, &view);
    if (with.ok() && with->used_depth_plane) {
      // The board origin lies on its plane: its distance along the depth plane's normal is what
      // the image says the plane's distance is.
      const double image_d = with->plane_normal.dot(image->camera_T_board.translation());
      const double depth_d = with->plane_offset_m;
      if (std::abs(image_d - depth_d) > kScaleTolerance * depth_d + kScaleSlackM) {
        r.reject = BoardReject::kScale;
        char buf[160];
        std::snprintf(buf, sizeof(buf), "the image puts the board at %.3f m (tag_size %.4f m), the depth at %.3f m",
                      image_d, board.tag_size, depth_d);
        r.detail = buf;
        return;
      }
      pose = *with;
      r.used_depth = true;
    }
  }
  if (!(pose.rms_px <= kMaxFrameRmsPx)) {
    r.reject = BoardReject::kReprojection;
    char buf[96];
    std::snprintf(buf, sizeof(buf), "reprojection RMS %.2f px (> %.1f)", pose.rms_px, kMaxFrameRmsPx);
    r.detail = buf;
    return;
  }
  r.camera_T_base = calib::CameraTBase(pose, board);
  r.board_distance_m = pose.camera_T_board.translation().norm();
  r.corner_error_px.assign(pose.corner_error_px.begin(), pose.corner_error_px.begin() + pose.corner_count);
}

}  // namespace

int MinBoardTags(const calib::MarkerBoard& board) {
  if (board.tag_count <= 1) return 1;
  return std::max(2, static_cast<int>((board.tag_count + 1) / 2));
}

const char* BoardRejectName(BoardReject r) {
  switch (r) {
    case BoardReject::kNone: return "used";
    case BoardReject::kNoTag: return "no tag of the board seen";
    case BoardReject::kFewTags: return "too few of the board's tags";
    case BoardReject::kSolve: return "no pose";
    case BoardReject::kScale: return "image and depth disagree on the distance (tag_size?)";
    case BoardReject::kReprojection: return "reprojection error too large";
    case BoardReject::kOutlier: return "outlier";
  }
  return "?";
}

Status MeasureBoardFrame(board::AprilTagDetector& detector, const calib::MarkerBoard& board, const BoardCamera& cam,
                         std::span<const std::uint8_t> rgb, std::span<const std::uint16_t> depth, BoardFrame& r) {
  const int index = r.index;
  r = BoardFrame{};
  r.index = index;
  std::vector<calib::TagDetection> seen;
  GW_RETURN_IF_ERROR(detector.DetectRgb(rgb, cam.k.width, cam.k.height, seen));
  for (const auto& t : seen) {
    if (calib::FindBoardTag(board, t.id) >= 0) r.tags.push_back(t);
    else r.foreign.push_back(t.id);
  }
  const int need = MinBoardTags(board);
  if (r.tags.empty()) {
    r.reject = BoardReject::kNoTag;
    r.detail = r.foreign.empty() ? "no tag" : "only tags not on the board (" + IdList(r.foreign) + ")";
  } else if (static_cast<int>(r.tags.size()) < need) {
    r.reject = BoardReject::kFewTags;
    std::vector<int> ids;
    for (const auto& t : r.tags) ids.push_back(t.id);
    r.detail = std::to_string(r.tags.size()) + " of the board's " + std::to_string(board.tag_count) + " tags (" +
               IdList(ids) + "), need " + std::to_string(need);  // MinBoardTags
  } else {
    Solve(board, cam, depth, r);
  }
  return Status::Ok();
}

}  // namespace gw::host
