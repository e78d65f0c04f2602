#pragma once
/// \file
/// The point and camera types every stage shares.

#include <Eigen/Core>
#include <cstdint>

namespace gw {

/// `Point::valid` values. Geometry treats every non-zero value as a usable point; perception
/// marks the hand's own points kPointHand so segmentation can bridge through them.
inline constexpr std::uint8_t kPointInvalid = 0, kPointValid = 1, kPointHand = 2;

/// One 3-D point in the camera frame (metres, x right, y down, z forward) with its colour.
/// 16 bytes, trivially copyable. `valid == 0` marks an organized-cloud pixel with no reading.
struct Point {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  std::uint8_t r = 0, g = 0, b = 0;
  std::uint8_t valid = 0;
};
static_assert(sizeof(Point) == 16);

/// Pinhole intrinsics (pixels). Image size in pixels.
struct Intrinsics {
  float fx = 525.0f, fy = 525.0f, cx = 319.5f, cy = 239.5f;
  std::uint16_t width = 640, height = 480;
};

}  // namespace gw
