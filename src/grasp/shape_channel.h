#pragma once
/// \file
/// ShapeChannel: the detector's whole-object channel (deformation_detector.h, step 7). The
/// object's shape features (quadric bend, twist, thickness of P^O in its own PCA frame;
/// shape_features.h) follow the histogram channel's path, per feature: the per-feature median
/// of the last w frames, the reference = mean of the R reference frames (re-estimated while the
/// detector tracks, so t0 is the same), the noise σ_f = RMS over the calibration windows
/// (calibration_windows.h) of the window's median minus the leave-window-out mean of the
/// others, floored at min_sigma[f] (twenty quiet frames can underestimate it). Its level
/// z(t) = max over the used features of |smoothed_f − reference_f| / σ_f: the change of each
/// feature since t0 in units of its calibrated noise; pulse = z(t) > sigma_k.
/// Why a channel of its own: a deformation of the whole object (a plate bending by a few mm
/// over 25 cm) changes no local curvature measurably (radius ~3 m) but moves the quadric's bend
/// by ~10 σ; as one more histogram bin it would sit far off the DM staircase's level grid and
/// its bits would not follow it.
/// Frames without features give no reading and are not stored; the channel calibrates only if
/// all R calibration frames had features.
/// Memory: inline, (kMaxSmoothing + kMaxReferenceFrames) × kShapeFeatures floats. Complexity:
/// O(w) per feature per frame, O(kCalibrationWindows · w) per feature at calibration. No heap.

#include <array>

#include "grasp/calibration_windows.h"
#include "grasp/shape_features.h"

namespace gw {

struct ShapeChannelConfig {
  int reference_frames = 20;  ///< R (the detector's)
  int smoothing = 3;          ///< w (the detector's)
  float sigma_k = 8.0f;       ///< pulse above this many σ (> 0)
  std::array<float, kShapeFeatures> min_sigma = {0.005f, 0.005f, 0.000005f};
  std::array<bool, kShapeFeatures> use = {false, false, true};
};

struct ShapeReading {
  bool valid = false;  ///< calibrated and this frame had features
  bool pulse = false;  ///< level > threshold
  float level = 0.0f;  ///< z(t)
  float threshold = 0.0f;
};

class ShapeChannel {
 public:
  /// Stores the config (the detector validates it: ValidateDetectorConfig) and Resets.
  void Configure(const ShapeChannelConfig& config);
  /// Forgets the window, the calibration frames and the reference.
  void Reset();
  /// Every frame, before the rest: the frame's features into the smoothing window (none: no-op).
  void Push(const ShapeFeatures* shape);
  /// Calibration frame `index` (0..R−1, in order): stored when every earlier one had features.
  void StoreCalibration(int index, const ShapeFeatures* shape);
  /// After the R-th calibration frame: the reference and σ over the calibration windows
  /// (calibrated only if all R frames had features).
  void Calibrate();
  /// A detection frame's reading (invalid before calibration or without features).
  [[nodiscard]] ShapeReading Read(const ShapeFeatures* shape) const;
  /// Reference re-estimation: `shape` replaces reference frame `slot` (the detector's oldest)
  /// and the reference is their mean again (calibrated and with features only).
  void Track(int slot, const ShapeFeatures* shape);

  [[nodiscard]] bool calibrated() const { return calibrated_; }
  [[nodiscard]] const std::array<float, kShapeFeatures>& reference() const { return reference_; }
  [[nodiscard]] const std::array<float, kShapeFeatures>& sigma() const { return sigma_; }

 private:
  using Row = std::array<float, kShapeFeatures>;
  void RebuildReference();

  ShapeChannelConfig config_;
  std::array<Row, kMaxSmoothing> window_{};
  int window_head_ = 0;
  int window_count_ = 0;
  std::array<Row, kMaxReferenceFrames> frames_{};
  int count_ = 0;  // calibration frames that had features
  bool calibrated_ = false;
  Row reference_{};
  Row sigma_{};
};

}  // namespace gw
