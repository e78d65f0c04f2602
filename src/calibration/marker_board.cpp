#include "calibration/marker_board.h"

#include <cmath>

namespace gw::calib {

const char* TagFamilyName(TagFamily family) {
  switch (family) {
    case TagFamily::kTag36h11: return "tag36h11";
    case TagFamily::kTagStandard41h12: return "tagStandard41h12";
  }
  return "?";
}

// The code counts of AprilTag 3's generated families (tag36h11.c: 587 codes,
// tagStandard41h12.c: 2115 codes).
int TagFamilyMaxId(TagFamily family) {
  switch (family) {
    case TagFamily::kTag36h11: return 586;
    case TagFamily::kTagStandard41h12: return 2114;
  }
  return -1;
}

int FindBoardTag(const MarkerBoard& board, int id) {
  for (std::size_t i = 0; i < board.tag_count && i < kMaxBoardTags; ++i) {
    if (board.tags[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Vector3d TagCorner(double tag_size, int corner) {
  const double h = 0.5 * tag_size;
  switch (corner & 3) {
    case 0: return {-h, h, 0.0};
    case 1: return {h, h, 0.0};
    case 2: return {h, -h, 0.0};
    default: return {-h, -h, 0.0};
  }
}

namespace {

Status CheckTransform(const Eigen::Isometry3d& t, const char* what, int id) {
  if (!t.matrix().allFinite()) return InvalidArgument("%s (tag %d): not finite", what, id);
  const Eigen::Matrix3d r = t.linear();
  const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(err <= 1e-6)) {
    return InvalidArgument("%s (tag %d): rotation not orthonormal (max |R^T R - I| = %.3g)", what, id, err);
  }
  if (!(r.determinant() > 0.0)) return InvalidArgument("%s (tag %d): rotation is a reflection", what, id);
  const Eigen::RowVector4d last = t.matrix().row(3);
  if (last != Eigen::RowVector4d(0, 0, 0, 1)) return InvalidArgument("%s (tag %d): last row not 0 0 0 1", what, id);
  return Status::Ok();
}

}  // namespace

Status ValidateBoard(const MarkerBoard& board) {
  if (board.tag_count < 1 || board.tag_count > kMaxBoardTags) {
    return InvalidArgument("board: %zu tags, expected 1..%zu", board.tag_count, kMaxBoardTags);
  }
  if (!std::isfinite(board.tag_size) || !(board.tag_size > 0.0)) {
    return InvalidArgument("board: tag_size %g must be finite and > 0", board.tag_size);
  }
  if (TagFamilyMaxId(board.family) < 0) return InvalidArgument("board: unknown tag family");
  for (std::size_t i = 0; i < board.tag_count; ++i) {
    const BoardTag& t = board.tags[i];
    if (t.id < 0 || t.id > TagFamilyMaxId(board.family)) {
      return InvalidArgument("board: tag id %d outside %s's 0..%d", t.id, TagFamilyName(board.family),
                             TagFamilyMaxId(board.family));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (board.tags[j].id == t.id) return InvalidArgument("board: tag id %d listed twice", t.id);
    }
    GW_RETURN_IF_ERROR(CheckTransform(t.board_T_tag, "board_T_tag", t.id));
  }
  return CheckTransform(board.board_T_base, "board_T_base", -1);
}

}  // namespace gw::calib
