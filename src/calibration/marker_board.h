#pragma once
/// \file
/// A marker board: AprilTags at known poses on a rigid plate mounted on the hand (paper Eq. 3:
/// C_T_f = C_T_MA · MA_T_FA · FA_T_f; this is MA and MA_T_FA).
///
/// Tag frame (AprilTag 3's, apriltag_pose.h): origin at the tag's centre, x to the right and y
/// down as the tag is printed, z into the tag (away from a camera that sees its face). Its four
/// corners, in the order AprilTag 3 reports `apriltag_detection_t::p` (counter-clockwise in the
/// image, from the bottom left of the printed tag), are (s/2)·(-1, +1), (+1, +1), (+1, -1),
/// (-1, -1) at z = 0, s = `tag_size`: the outer edge of the black border.
///
/// Memory: `MarkerBoard` holds its tags inline (kMaxBoardTags, about 9 KB); no heap.
/// Complexity: every function here O(tags).

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>

#include "core/status.h"

namespace gw::calib {

/// The board's capacity: at most this many tags (so at most 4x as many corners).
inline constexpr std::size_t kMaxBoardTags = 64;
inline constexpr std::size_t kMaxBoardCorners = 4 * kMaxBoardTags;

/// The tag families a board may use (AprilTag 3 names).
enum class TagFamily : std::uint8_t { kTag36h11, kTagStandard41h12 };

/// "tag36h11" or "tagStandard41h12". Never null.
[[nodiscard]] const char* TagFamilyName(TagFamily family);
/// Largest valid id of a family (tag36h11: 586, tagStandard41h12: 2114).
[[nodiscard]] int TagFamilyMaxId(TagFamily family);

/// One tag on the board: its id and board_T_tag (MA <- tag).
struct BoardTag {
  int id = 0;
  Eigen::Isometry3d board_T_tag = Eigen::Isometry3d::Identity();
};

struct MarkerBoard {
  TagFamily family = TagFamily::kTag36h11;
  /// Edge of the black border, metres (AprilTag's tag size).
  double tag_size = 0.0;
  std::array<BoardTag, kMaxBoardTags> tags{};
  std::size_t tag_count = 0;
  /// MA_T_FA: the board frame <- the hand base (forearm) frame, so that camera_T_base =
  /// camera_T_board · board_T_base (paper Eq. 3).
  Eigen::Isometry3d board_T_base = Eigen::Isometry3d::Identity();
};

/// The index of tag `id` in `board.tags`, or -1. O(tags).
[[nodiscard]] int FindBoardTag(const MarkerBoard& board, int id);

/// Corner `corner` (0..3, AprilTag order above) of a tag of edge `tag_size`, in the tag frame.
[[nodiscard]] Eigen::Vector3d TagCorner(double tag_size, int corner);

/// Checks a board built by hand or by a parser: 1..kMaxBoardTags tags, tag_size finite and > 0,
/// ids within the family and unique, every transform finite with an orthonormal rotation
/// (|RᵀR - I| <= 1e-6, det > 0). Errors: kInvalidArgument naming the first problem.
[[nodiscard]] Status ValidateBoard(const MarkerBoard& board);

}  // namespace gw::calib
