#pragma once
/// \file
/// The windows the detector channels calibrate their noise on (deformation_detector.h, step 4):
/// of the R calibration frames, windows of w frames whose smoothed value is compared with the
/// mean of the R − w others. First the R − w + 1 consecutive windows, then windows of w distinct
/// frames drawn by a fixed LCG (partial Fisher–Yates), kCalibrationWindows in all; for w = 1
/// the R single frames. Deterministic: every channel that walks the windows of the same (R, w)
/// sees the same windows in the same order. Memory: inline. Complexity O(R) per window.

#include <cstdint>

namespace gw {

inline constexpr int kMaxReferenceFrames = 32;
inline constexpr int kMaxSmoothing = 15;
/// Calibration windows evaluated when smoothing > 1.
inline constexpr int kCalibrationWindows = 64;

class CalibrationWindows {
 public:
  /// `frames` R in [w + 1, kMaxReferenceFrames], `width` w in [1, kMaxSmoothing] (the callers
  /// validate their configs; out-of-range values are clamped).
  CalibrationWindows(int frames, int width);
  /// The next window's w frame indices (each in [0, R), distinct) into `order[0..w)`; false
  /// once all windows were given.
  bool Next(int (&order)[kMaxReferenceFrames]);
  [[nodiscard]] int count() const { return count_; }
  [[nodiscard]] int width() const { return w_; }

 private:
  int r_;
  int w_;
  int count_;
  int t_ = 0;
  std::uint32_t lcg_ = 0x9E3779B9u;
};

}  // namespace gw
