#pragma once
/// \file
/// Depth image -> organized point cloud (pinhole back-projection).

#include <cstdint>
#include <span>

#include "core/status.h"
#include "geometry/point.h"

namespace gw {

/// Organized cloud: out[v*width+u]; pixels with depth 0 (or out of [min_z,max_z]) get valid=0.
/// depth: width*height uint16 row-major; depth_scale: raw units per metre (TUM 5000, OpenNI 1000).
/// rgb: empty, or width*height*3 bytes RGB (else kInvalidArgument). out.size() must equal
/// width*height.
///
/// Pinhole model: z = raw / depth_scale, x = (u - cx) z / fx, y = (v - cy) z / fy (camera frame,
/// x right, y down, z forward). A valid pixel has raw != 0 and min_z <= z <= max_z. Invalid pixels
/// get p = (0,0,0) and valid = 0; every pixel gets its colour when rgb is given (else black).
/// Errors (kInvalidArgument, `out` untouched): width or height 0; depth.size() or out.size() !=
/// width*height; rgb neither empty nor 3*width*height; depth_scale, fx or fy not finite and > 0;
/// min_z/max_z not finite or min_z > max_z.
/// Complexity O(width*height); no memory besides `out`.
[[nodiscard]] Status DepthToCloud(std::span<const std::uint16_t> depth,
                                  std::span<const std::uint8_t> rgb, const Intrinsics& k,
                                  float depth_scale, std::span<Point> out, float min_z = 0.0f,
                                  float max_z = 10.0f);

}  // namespace gw
