#pragma once
/// \file
/// HandCrop: from the depth (+ colour) image straight to the points inside the hand workspace
/// sphere, with the unreliable pixels of a structured-light sensor removed on the way
/// (paper Sec. 3.2: border, shadow and veil points).
///
/// Only the pixels of the sphere's bounding rectangle in the image are visited, so the cost is
/// O(crop area), not O(image). A pixel is kept when it has a reading, lies inside the sphere,
/// is at least border_px from the image edge, none of its 8 neighbours is missing (the rim of a
/// projector shadow or dropout), and no neighbour differs from it in depth by more than
/// veil_jump(z) = max(veil_abs, veil_rel·z) (mixed "veil" pixels at depth discontinuities).
/// Memory: none beyond the caller's output vector (2.5 KiB of stack per row chunk of 256 pixels:
/// pixel classes and neighbourhood minima/maxima).

#include <cstdint>
#include <span>

#include "core/fixed_vector.h"
#include "core/status.h"
#include "geometry/plane_ransac.h"
#include "geometry/point.h"
#include "perception/workspace.h"

namespace gw {

struct CropConfig {
  int border_px = 8;        ///< pixels dropped at each image edge
  float veil_abs = 0.010f;  ///< m: a neighbour jump above this marks a veil/edge pixel
  float veil_rel = 0.015f;  ///< × z: relative part of the same threshold
  float min_z = 0.2f;       ///< m: nearer readings are invalid for a Kinect-class sensor
  float max_z = 5.0f;       ///< m
};

struct CropStats {
  std::uint32_t visited = 0;     ///< pixels in the bounding rectangle
  std::uint32_t no_reading = 0;  ///< depth 0 or out of [min_z, max_z]
  std::uint32_t outside = 0;     ///< outside the sphere
  std::uint32_t edge = 0;        ///< dropped as border / shadow rim / veil
  std::uint32_t below_plane = 0; ///< on or behind the cut plane (the tracked table)
  std::uint32_t kept = 0;
  std::uint32_t dropped = 0;     ///< kept points that did not fit the output (capacity)
};

/// A plane the crop drops points against: every point with normal·p + d <= offset goes (the
/// table found in an earlier frame, so its points never reach the voxel grid).
struct CutPlane {
  Plane plane;
  float offset = 0.0f;
};

/// Errors: kInvalidArgument when the image sizes disagree with the intrinsics, depth_scale <= 0 or
/// the config is invalid; kResourceExhausted (with stats.dropped) when `out` fills up — `out`
/// then holds the first points in row-major order. kUnavailable if the sphere is not in view.
/// `cut` may be null.
[[nodiscard]] Status ExtractHandCrop(std::span<const std::uint16_t> depth,
                                     std::span<const std::uint8_t> rgb, const Intrinsics& k,
                                     float depth_scale, const Workspace& ws,
                                     const CropConfig& cfg, Vector<Point>& out,
                                     CropStats* stats = nullptr, const CutPlane* cut = nullptr);

/// Checks a CropConfig (ranges, NaN).
[[nodiscard]] Status ValidateCropConfig(const CropConfig& cfg);

}  // namespace gw
