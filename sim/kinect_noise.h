#pragma once
/// \file
/// Kinect v1 depth noise on an ideal (ray-traced) depth image, seeded and deterministic.
///
/// Effects, applied in this order to the ideal depth z (metres, 0 = nothing hit):
///  1. projector shadow: the IR projector sits `baseline` metres along +x of the IR camera
///     (the Kinect v1 seen from the front has the projector on the viewer's left, i.e. on the
///     camera's own right = +x of an unmirrored image). A surface point is lit only if nothing
///     nearer lies on its projector ray. With the rectified geometry the projector column of
///     pixel (u, z) is u_p = u - fx * b / z on the same row, and visible points have u_p
///     strictly increasing with u; scanning a row right to left, a pixel whose u_p exceeds the
///     minimum u_p seen to its right is behind something (the pixel that produced that minimum
///     has a larger disparity, so it is nearer). Shadowed pixels read 0. The shadow therefore
///     falls on the -x side (image left) of a foreground object, fx*b*(1/z_fore - 1/z_back)
///     pixels wide (3.75 px for a 5 cm step at 0.7 m, 640x480).
///  2. veils (mixed pixels): a pixel whose 4-neighbour differs by more than veil_jump gets,
///     with probability veil_prob, a depth uniformly between the two (fore- and background).
///  3. missing pixels: random dropout with probability `dropout`, and grazing incidence (angle
///     between the view ray and the surface normal beyond grazing_deg) -> 0.
///  4. axial noise: z += N(0, (sigma_coeff z^2)^2) (Khoshelham & Elberink 2012).
///  5. disparity quantisation: d = f b / z rounded to `subpixel` px, z = f b / d. With the
///     default f = 525 px, b = 0.075 m, 1/8 px the depth step is z^2 / (8 f b) = 2.57 mm at
///     0.9 m (the often quoted 2.3 mm corresponds to the Kinect's raw IR focal length ~580 px).
///  6. range: outside [min_range, max_range] -> 0; then raw = round(z * depth_scale).
/// With enabled = false only the final rounding to the depth scale is applied ("--noise 0").
/// Randomness: one Mersenne Twister per Apply (sim/mt19937.h: std::mt19937's sequence), seeded
/// with a splitmix64 hash of (seed, frame); Gaussians by Marsaglia's polar method and uniforms
/// from the raw 32-bit draws (no std distributions, so the bytes do not depend on the standard
/// library). Memory: two scratch images (std::vector, grown on first use). Complexity
/// O(width * height).

#include <cstdint>
#include <span>
#include <vector>

#include "core/status.h"
#include "geometry/point.h"

namespace gw::sim {

struct KinectNoiseConfig {
  bool enabled = true;
  float depth_scale = 5000.0f;   ///< raw units per metre (TUM)
  bool axial = true;
  float sigma_coeff = 1.425e-3f; ///< sigma(z) = sigma_coeff * z^2 (m)
  bool quantize = true;
  float baseline = 0.075f;        ///< m; > 0: projector on +x of the camera, < 0: on -x
  float disparity_focal = 525.0f; ///< px, the f in d = f b / z
  float subpixel = 0.125f;        ///< disparity step (px)
  bool shadow = true;
  bool veils = true;
  float veil_jump = 0.02f;        ///< m
  float veil_prob = 0.5f;
  float dropout = 0.01f;
  float grazing_deg = 80.0f;
  float min_range = 0.4f, max_range = 4.5f;  ///< m
};

class KinectNoise {
 public:
  explicit KinectNoise(const KinectNoiseConfig& cfg = {}) : cfg_(cfg) {}
  [[nodiscard]] const KinectNoiseConfig& config() const { return cfg_; }

  /// ideal_depth: width*height metres (0 = no surface); cos_incidence: width*height |cos| of
  /// the angle between view ray and surface normal (may be empty: no grazing dropout);
  /// k: the render intrinsics (fx and the image size are used); out: width*height raw depth.
  /// Errors: kInvalidArgument on size mismatches, non-positive depth_scale / focal / step.
  [[nodiscard]] Status Apply(std::span<const float> ideal_depth,
                             std::span<const float> cos_incidence, const Intrinsics& k,
                             std::uint32_t seed, std::uint32_t frame,
                             std::span<std::uint16_t> out);

  /// Step 5 alone: z -> f b / (round(f b / (z step)) step). z <= 0 stays 0.
  [[nodiscard]] float QuantizeDisparity(float z) const;
  /// Step 1 alone: mask[i] = 1 where pixel i is in the projector's shadow.
  static void ProjectorShadow(std::span<const float> depth, int width, int height, float fx,
                              float baseline, std::span<std::uint8_t> mask);

 private:
  KinectNoiseConfig cfg_;
  std::vector<float> work_;
  std::vector<std::uint8_t> mask_;
};

}  // namespace gw::sim
