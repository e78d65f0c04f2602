#pragma once
/// \file
/// Renders a marker board (calibration/marker_board.h) into the simulator's RGB image (and
/// optionally its depth): each tag's cells (calibration/tag_pattern.h: the family's real bits)
/// on the tag's plane at camera_T_board · board_T_tag, the plate around them in the board's
/// z = 0 plane, white. Anti-aliased by supersampling (s x s rays per pixel, box filter), blurred
/// by the optics (a Gaussian PSF of blur_sigma px over the board's box), exposed at the given
/// white and black levels, then Gaussian grey-level noise. Pixels the board does not cover keep
/// their colour (and depth).
///
/// Pixel convention: the sim's (integer u, v are pixel centres). Randomness: a std::mt19937
/// seeded with `seed`, normals by Box–Muller on its raw 32-bit outputs (the same numbers on
/// every libc). Complexity O(board's image area · s² · tags). Memory: none beyond the images.

#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "calibration/marker_board.h"
#include "calibration/tag_pattern.h"
#include "core/status.h"
#include "geometry/point.h"

namespace gw::sim {

struct MarkerBoardScene {
  calib::MarkerBoard board;
  /// One pattern per board tag, in the board's tag order (patterns[i].id == board.tags[i].id).
  std::span<const calib::TagPattern> patterns;
  Eigen::Isometry3d camera_T_board = Eigen::Isometry3d::Identity();
  /// Plate: the tags' outer cells' bounding rectangle in MA's x-y plane plus this margin (m).
  double plate_margin = 0.01;
  std::uint8_t white = 230, black = 25;
  int supersample = 4;
  double noise_grey = 2.0;  ///< σ of the added grey-level noise
  double blur_sigma = 0.0;  ///< px, σ of the Gaussian blur (lens and sensor); 0 = none, at most 5
  std::uint32_t seed = 1;
};

/// Draws `scene` into rgb (3·k.width·k.height bytes, row-major) and, when `depth` is not empty
/// (k.width·k.height values), writes the board's depth (raw = round(z · depth_scale)) where
/// the board is nearer than what is there (or there is nothing).
/// Errors (kInvalidArgument, images untouched): wrong image sizes; patterns not matching the
/// board's tags (count, id, width above kMaxWidth); supersample outside 1..8; blur_sigma
/// outside [0, 5]; depth_scale <= 0.
[[nodiscard]] Status RenderMarkerBoard(const Intrinsics& k, const MarkerBoardScene& scene,
                                       std::span<std::uint8_t> rgb,
                                       std::span<std::uint16_t> depth = {},
                                       float depth_scale = 5000.0f);

}  // namespace gw::sim
