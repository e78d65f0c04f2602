#pragma once
/// \file
/// A tag's printed cell pattern, as AprilTag 3's family tables lay it out (apriltag.h:
/// `apriltag_family_t` width_at_border, total_width, bit_x/bit_y, codes): the filler of this
/// struct is the detector driver (drivers/markerboard/apriltag_detector.h), its reader the
/// simulator's renderer (sim/marker_render.h). Cell (x, y), x and y in
/// [min_coord, min_coord + total_width), spans tag coordinates [2x/w − 1, 2(x+1)/w − 1] with
/// w = width_at_border, so cells 0..w−1 make the detected quad whose corners are the ±1 of
/// TagCorner() (the tag_size square). y grows downwards as printed (the tag frame's y).
/// Memory: 260 bytes, fixed. No functions beyond O(1) accessors.

#include <array>
#include <cstdint>

namespace gw::calib {

struct TagPattern {
  static constexpr int kMaxWidth = 16;
  int id = 0;
  int width_at_border = 0;
  int total_width = 0;
  /// (width_at_border − total_width) / 2: the first cell coordinate (≤ 0).
  int min_coord = 0;
  /// 1 = white, row-major from (min_coord, min_coord); total_width² cells are used.
  std::array<std::uint8_t, kMaxWidth * kMaxWidth> white{};

  /// White at cell (x, y) (coordinates as above, inside the pattern).
  [[nodiscard]] bool White(int x, int y) const {
    return white[static_cast<unsigned>((y - min_coord) * total_width + (x - min_coord))] != 0;
  }
};

}  // namespace gw::calib
