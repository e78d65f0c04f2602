#pragma once
/// \file
/// DeformationDetector: the paper's XOR stage (Sec. 4.3: DM bits of the current signature XOR
/// the DM bits of the reference signature at t0 -> deformation pulse), made robust to sensor
/// noise.
///
/// Why the plain scheme fails: Kinect noise alone gives c ≈ 0.02 on a flat surface at r = 1.5 cm,
/// more than a 5 cm sphere's true curvature, and the per-frame histogram fluctuates by a few
/// 0.001–0.01 per bin. A DM bit string amplifies such fluctuations: with the staircase started at
/// x_0 the level grid moves with the noise of x_0 and the 1010… phase of whole flat regions flips
/// (calibrated noise levels of 0.2–0.3 of the bits in simulation, no usable threshold), so "any
/// differing bit" fires on every frame. The detector therefore:
///  1. Reference: the MEAN of the first `reference_frames` signatures (the object is motionless
///     before the hand moves, the paper's t0); noise variance / R.
///  2. Temporal smoothing: each frame's signature is replaced by the per-bin MEDIAN of the last
///     `smoothing` signatures (odd window w). A median rejects single-frame outliers (a bad
///     segmentation) that an EMA would smear over many frames, preserves monotone (CDF)
///     signatures, and has an exact delay: a step change first seen in frame k appears in the
///     smoothed signature (and can pulse) from frame k + (w−1)/2.
///  3. Comparable bit strings: both strings are modulated with `StaircaseStart::kEvenGrid`
///     (delta_modulator.h): every staircase lives on one level grid with a fixed parity, so
///     disagreements stay local and heal. A remaining discreteness: where a flat stretch of the
///     signature lies right at a grid level, noise flips the whole stretch's bits at once. So the
///     strings are made for `phases` = K grids δ/K apart, offsets grid_offset + (k+½)/K − ½
///     (mod 1, centred on grid_offset so 0 and 1 stay ≥ δ/2K from a level), and the level is
///     pooled over all K·M bits, which turns those bursts into a smooth ~|Δsignature|/δ measure.
///  4. Level and calibrated threshold: d(t) = differing bits / bits (0..1), the "deformation
///     level". During calibration every frame's raw signature is stored; when the R-th arrives,
///     windows of w calibration frames (the R−w+1 consecutive ones, then distinct frames drawn by
///     a fixed LCG, kCalibrationWindows in all; the R single frames when w = 1) give a median
///     that is compared with the reference built WITHOUT those w frames (leave-window-out mean of
///     the R−w others). This reproduces the statistics of detection time (a smoothed frame vs. an
///     independent mean); a reference containing the frame underestimates the noise, a running
///     reference of the first few frames overestimates it, and the consecutive windows alone are
///     too few and too correlated for a stable σ. threshold = max(min_threshold, μ + sigma_k·σ)
///     over those windows (σ with n−1).
///  5. pulse = d(t) > threshold.
///  6. Reference re-estimation (optional, set_reference_tracking): while tracking is on, every
///     detection frame's raw signature replaces the oldest of the R reference frames and the
///     reference (and its bits) is their mean again, so the reference follows slow changes of
///     the VIEW (an approaching hand occluding parts of the object) and t0 becomes the moment
///     tracking is switched off (the pipeline does so at fingertip contact, when the hand
///     starts acting on the object). The output of a tracking frame is computed against the
///     reference before the frame is added. The R-frame mean keeps the noise statistics the
///     threshold was calibrated for.
///  7. Shape channel (optional, Update with ShapeFeatures): the object's whole-shape features,
///     calibrated on the same windows and tracked with the same reference frames, so t0 is the
///     same: ShapeChannel (shape_channel.h). The detector's output carries both channels'
///     readings; they are combined with the others in grasp/deformation_decision.h.
/// How the defaults (R = 20, K = 4) were chosen: docs/decisions.md.
/// Frames 0..R−1 after Reset are calibration frames: their output has calibrated = false and no
/// pulse; frame R is the first detection frame (its smoothing window already holds frames
/// R−w+1..R, so detection starts with no warm-up). After SetReference the window starts empty:
/// until it holds w frames the median is over the frames seen (mean of the two middle values
/// for an even count).
/// Memory: inline, about 31 KB (kMaxReferenceFrames + kMaxSmoothing signatures, 3·kMaxPhases bit
/// strings, the ShapeChannel). Complexity per frame O(bins·w + K·bits); the calibrating frame
/// O(kCalibrationWindows·(bins·w + K·bits)). No heap.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "grasp/calibration_windows.h"
#include "grasp/delta_modulator.h"
#include "grasp/shape_channel.h"
#include "grasp/shape_features.h"
#include "grasp/signature.h"

namespace gw {

inline constexpr int kMaxPhases = 8;

struct DetectorConfig {
  int reference_frames = 20;   ///< R: frames averaged into the reference at t0, w+1..32
  float sigma_k = 4.0f;        ///< threshold = μ + sigma_k·σ of the calibration distances (>= 0)
  float min_threshold = 0.05f; ///< lower bound of the threshold, fraction of bits in [0, 1)
  int smoothing = 3;           ///< w: odd temporal median window in frames, 1..15 (1 = off)
  int phases = 4;              ///< K: DM level grids pooled, 1..kMaxPhases (1 = the paper's one)
  /// Shape channel (step 7) on: the pipeline computes ShapeFeatures of P^O and passes them.
  bool shape = true;
  /// Shape channel (step 7): pulse when a used feature is this many calibrated σ from t0 (> 0).
  /// 8: above what boxes and cups under approaching fingers reach before contact, below what a
  /// plate's first pinch gives (docs/decisions.md).
  float shape_sigma_k = 8.0f;
  /// Floor of each feature's calibrated σ (>= 0; units: bend and twist 1/m, thickness m).
  std::array<float, kShapeFeatures> shape_min_sigma = {0.005f, 0.005f, 0.000005f};
  /// Which features the shape level uses. Default: thickness only. The quadric's bend and twist
  /// fit a box or a cup badly, so fingers covering parts of it after contact move them by
  /// several σ without a deformation (docs/decisions.md).
  std::array<bool, kShapeFeatures> shape_use = {false, false, true};
};

/// kInvalidArgument naming the bad field (also checks the DeltaConfig; phases > 1 needs
/// StaircaseStart::kEvenGrid).
[[nodiscard]] Status ValidateDetectorConfig(const DetectorConfig& config, const DeltaConfig& dm);

struct DetectorOutput {
  bool calibrated = false;  ///< false during the R calibration frames
  bool pulse = false;       ///< the histogram channel: level > threshold (shape: shape_pulse)
  float level = 0.0f;       ///< d(t): fraction of differing DM bits, 0..1
  float threshold = 0.0f;   ///< the calibrated (or set) threshold
  int differing_bits = 0;
  int total_bits = 0;
  bool shape_valid = false;    ///< the shape channel measured this frame (calibrated + features)
  bool shape_pulse = false;    ///< shape_level > shape_threshold
  float shape_level = 0.0f;    ///< z(t): largest feature change since t0, in calibrated σ
  float shape_threshold = 0.0f;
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
  /// The same with the frame's shape features (step 7; nullptr = none this frame). Errors as
  /// above, plus kInvalidArgument for non-finite features.
  [[nodiscard]] Result<DetectorOutput> Update(const Signature& signature,
                                              const ShapeFeatures* shape);
  [[nodiscard]] Result<DetectorOutput> Update(std::span<const float> signature,
                                              const ShapeFeatures* shape);

  /// Turns reference re-estimation (step 6) on or off; takes effect from the next Update.
  /// Reset leaves it off.
  void set_reference_tracking(bool on) { tracking_ = on; }
  [[nodiscard]] bool reference_tracking() const { return tracking_; }

  [[nodiscard]] bool calibrated() const { return calibrated_; }
  [[nodiscard]] float threshold() const { return threshold_; }
  /// Mean and standard deviation of the calibration distances (0 after SetReference).
  [[nodiscard]] float noise_mean() const { return noise_mean_; }
  [[nodiscard]] float noise_std() const { return noise_std_; }
  /// The reference signature (empty until calibrated) and its DM bits.
  [[nodiscard]] std::span<const float> reference() const {
    return calibrated_ ? std::span<const float>(reference_.data(), bins_)
                       : std::span<const float>();
  }
  /// DM bits of the reference for phase k (empty until calibrated; k outside [0, kMaxPhases)
  /// reads phase 0).
  [[nodiscard]] const BitString& reference_bits(int k = 0) const {
    return reference_bits_[static_cast<std::size_t>(k >= 0 && k < kMaxPhases ? k : 0)];
  }
  /// The last smoothed signature fed to the DM (empty before the first detection frame).
  [[nodiscard]] std::span<const float> smoothed() const {
    return {smoothed_.data(), have_smoothed_ ? bins_ : 0};
  }
  /// Shape channel state (step 7): calibrated, the t0 features and their noise σ.
  [[nodiscard]] bool shape_calibrated() const { return shape_.calibrated(); }
  [[nodiscard]] const std::array<float, kShapeFeatures>& shape_reference() const { return shape_.reference(); }
  [[nodiscard]] const std::array<float, kShapeFeatures>& shape_sigma() const { return shape_.sigma(); }
  [[nodiscard]] const DetectorConfig& config() const { return config_; }
  [[nodiscard]] const DeltaConfig& delta_config() const { return dm_; }

 private:
  using Row = std::array<float, kMaxBins>;
  void PushWindow(std::span<const float> s);
  // Per-bin median over `count` rows of `rows` (pointers), into out.
  void MedianOf(const Row* const* rows, int count, Row& out) const;
  [[nodiscard]] Status Calibrate();
  // reference_ = mean of the R rows of calibration_, and its bits.
  [[nodiscard]] Status RebuildReference();
  [[nodiscard]] DeltaConfig Phase(int k) const;
  // Modulates `s` with every phase k into out[k]; Differing sums the Hamming distances.
  [[nodiscard]] Status ModulateAll(std::span<const float> s,
                                   std::array<BitString, kMaxPhases>& out);
  [[nodiscard]] Result<std::size_t> Differing(const std::array<BitString, kMaxPhases>& a,
                                              const std::array<BitString, kMaxPhases>& b) const;

  DetectorConfig config_;
  DeltaConfig dm_;
  DeltaModulator modulator_;
  std::size_t bins_ = 0;       // 0 = not yet known
  int frames_ = 0;             // calibration frames stored
  bool calibrated_ = false;
  bool have_smoothed_ = false;
  bool tracking_ = false;
  int track_head_ = 0;  // oldest of the R reference frames in calibration_ (tracking)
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
  std::array<BitString, kMaxPhases> reference_bits_{};
  std::array<BitString, kMaxPhases> bits_{};
  std::array<BitString, kMaxPhases> loo_bits_{};

  ShapeChannel shape_;  // step 7
};

}  // namespace gw
