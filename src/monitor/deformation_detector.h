#pragma once
/// \file
/// DeformationDetector: the paper's XOR stage (Sec. 4.3: DM bits of the current signature XOR
/// the DM bits of the reference signature at t0 -> deformation pulse), made robust to sensor
/// noise.
///
/// Why the plain scheme fails: Kinect noise alone gives c ≈ 0.02 on a flat surface at r = 1.5 cm,
/// more than a 5 cm sphere's true curvature, and the per-frame histogram fluctuates by a few
/// 0.001–0.01 per bin. A DM bit string amplifies such fluctuations (one flipped decision shifts
/// the staircase, and with a staircase started at x_0 the 1010… phase of every flat region flips
/// with the noise of x_0), so "any differing bit" fires on every frame. The detector therefore:
///  1. Reference: the MEAN of the first `reference_frames` signatures (the object is motionless
///     before the hand moves, the paper's t0); noise variance / R.
///  2. Temporal smoothing: each frame's signature is replaced by the per-bin MEDIAN of the last
///     `smoothing` signatures (odd window w). A median rejects single-frame outliers (a bad
///     segmentation) that an EMA would smear over many frames, preserves monotone (CDF)
///     signatures, and has an exact, documented delay: a step change first seen in frame k
///     appears in the smoothed signature at frame k + (w−1)/2.
///  3. Comparable bit strings: both strings are modulated with the DeltaConfig given (the
///     default `StaircaseStart::kEvenGrid` puts every staircase on one level grid with a fixed
///     parity, so disagreements stay local and d(t) grows smoothly with |signature − reference|;
///     see delta_modulator.h).
///  4. Level and calibrated threshold: d(t) = differing bits / bits (0..1), the "deformation
///     level". During calibration every frame's raw signature is stored; when the R-th arrives,
///     for each calibration frame j >= w−1 the smoothed signature (median of frames j−w+1..j) is
///     compared with the reference built WITHOUT those w frames (leave-window-out mean of the
///     R−w others). This reproduces the statistics of detection time (smoothed frame vs. an
///     independent mean), whereas comparing with a reference that contains the frame itself
///     underestimates the noise, and a running reference of the first few frames overestimates
///     it. threshold = max(min_threshold, μ + sigma_k·σ) of those R−w+1 distances (σ with n−1).
///  5. pulse = d(t) > threshold.
/// Frames 0..R−1 after Reset are calibration frames: their output has calibrated = false and no
/// pulse; frame R is the first detection frame (its smoothing window already holds frames
/// R−w+1..R, so detection starts with no warm-up). After SetReference the window starts empty:
/// until it holds w frames the median is over the frames seen (mean of the two middle values
/// for an even count).
/// Memory: inline, about 26 KB (kMaxReferenceFrames + kMaxSmoothing signatures). Complexity per
/// frame O(bins·w + bits); the calibrating frame O(R·(bins·w + bits)). No heap.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "monitor/delta_modulator.h"
#include "monitor/signature.h"

namespace gw {

inline constexpr int kMaxReferenceFrames = 32;
inline constexpr int kMaxSmoothing = 15;

struct DetectorConfig {
  int reference_frames = 10;   ///< R: frames averaged into the reference at t0, w+1..32
  float sigma_k = 4.0f;        ///< threshold = μ + sigma_k·σ of the calibration distances (>= 0)
  float min_threshold = 0.05f; ///< lower bound of the threshold, fraction of bits in [0, 1)
  int smoothing = 3;           ///< w: odd temporal median window in frames, 1..15 (1 = off)
};

/// kInvalidArgument naming the bad field (also checks the DeltaConfig).
[[nodiscard]] Status ValidateDetectorConfig(const DetectorConfig& config, const DeltaConfig& dm);

struct DetectorOutput {
  bool calibrated = false;  ///< false during the R calibration frames
  bool pulse = false;       ///< level > threshold
  float level = 0.0f;       ///< d(t): fraction of differing DM bits, 0..1
  float threshold = 0.0f;   ///< the calibrated (or set) threshold
  int differing_bits = 0;
  int total_bits = 0;
};

class DeformationDetector {
 public:
  /// Default configs (DetectorConfig{}, DeltaConfig{}).
  DeformationDetector() = default;

  /// Validates and stores the configs, then Resets. On error the previous config is kept.
  [[nodiscard]] Status Configure(const DetectorConfig& config, const DeltaConfig& dm);
  /// Forgets the reference, the calibration and the smoothing window (a new grasp). Always OK.
  [[nodiscard]] Status Reset();
  /// Uses `reference` as the t0 signature and `threshold` (fraction of bits) without
  /// calibrating; the smoothing window restarts empty. Errors: kInvalidArgument for an empty,
  /// too long or non-finite reference or a threshold outside [0, 1]; kResourceExhausted if its
  /// DM needs more than BitString::kCapacity bits.
  [[nodiscard]] Status SetReference(std::span<const float> reference, float threshold);

  /// One frame. Errors: kUnavailable for an empty signature; kInvalidArgument if the number of
  /// bins differs from the first frame's / the reference's, or values are not finite;
  /// kResourceExhausted if the DM needs more than BitString::kCapacity bits. A failed frame
  /// changes no state.
  [[nodiscard]] Result<DetectorOutput> Update(const Signature& signature);
  [[nodiscard]] Result<DetectorOutput> Update(std::span<const float> signature);

  [[nodiscard]] bool calibrated() const { return calibrated_; }
  [[nodiscard]] float threshold() const { return threshold_; }
  /// Mean and standard deviation of the calibration distances (0 after SetReference).
  [[nodiscard]] float noise_mean() const { return noise_mean_; }
  [[nodiscard]] float noise_std() const { return noise_std_; }
  /// The reference signature (empty until calibrated) and its DM bits.
  [[nodiscard]] std::span<const float> reference() const {
    return calibrated_ ? std::span<const float>(reference_.data(), bins_) : std::span<const float>();
  }
  [[nodiscard]] const BitString& reference_bits() const { return reference_bits_; }
  /// The last smoothed signature fed to the DM (empty before the first detection frame).
  [[nodiscard]] std::span<const float> smoothed() const {
    return {smoothed_.data(), have_smoothed_ ? bins_ : 0};
  }
  [[nodiscard]] const DetectorConfig& config() const { return config_; }
  [[nodiscard]] const DeltaConfig& delta_config() const { return dm_; }

 private:
  using Row = std::array<float, kMaxBins>;
  void PushWindow(std::span<const float> s);
  // Per-bin median over `count` rows of `rows` (pointers), into out.
  void MedianOf(const Row* const* rows, int count, Row& out) const;
  [[nodiscard]] Status Calibrate();

  DetectorConfig config_;
  DeltaConfig dm_;
  DeltaModulator modulator_;
  std::size_t bins_ = 0;       // 0 = not yet known
  int frames_ = 0;             // calibration frames stored
  bool calibrated_ = false;
  bool have_smoothed_ = false;
  float threshold_ = 0.0f;
  float noise_mean_ = 0.0f;
  float noise_std_ = 0.0f;

  std::array<Row, kMaxSmoothing> window_{};
  int window_head_ = 0;   // next slot to write
  int window_count_ = 0;  // rows held, <= smoothing
  std::array<Row, kMaxReferenceFrames> calibration_{};
  Row reference_{};
  Row smoothed_{};
  Row scratch_{};
  BitString reference_bits_;
  BitString bits_;
};

}  // namespace gw
