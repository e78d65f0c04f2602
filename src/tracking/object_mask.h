#pragma once
/// \file
/// ObjectMask: the pixels of the segmented object P^O(t) in the depth frame, for the tracker's
/// likelihood (DepthFrame::object_mask): a reference point whose pixel is not the object's is an
/// outlier, as in PCL's tracking tutorial, whose tracker only ever sees the segmented cloud. Without
/// it the depth test alone scores a pose well wherever the frame has a surface at the predicted
/// depth: the fingers that held an object which slid out of them, or the table under a face.
///
/// BuildObjectMask clears `mask` (width·height bytes, row-major) and sets to 1 the pixel of
/// every valid point of `points` (camera frame, z > 0) and the square of pixels within
/// r = min(kMaxRadius, ceil(footprint_m · fx / z)) of it (r = 0: the pixel alone), so a surface
/// sampled every footprint_m metres (the voxel leaf) is covered without gaps between its points.
/// Points behind the camera or off the image mark nothing (a square is clipped at the border).
/// Errors: kInvalidArgument when mask.size() != width·height, width or height is 0, fx or fy is
/// not finite and > 0, or footprint_m is not in [0, 0.05]; the mask is untouched then.
/// Complexity O(width·height) for the clear + O(points · (2r+1)²); no allocation.

#include <cstdint>
#include <span>

#include "core/status.h"
#include "geometry/point.h"

namespace gw {

inline constexpr int kObjectMaskMaxRadius = 8;  ///< px: a point marks at most a 17×17 square

[[nodiscard]] Status BuildObjectMask(std::span<const Point> points, const Intrinsics& k, float footprint_m,
                                     std::span<std::uint8_t> mask);

}  // namespace gw
