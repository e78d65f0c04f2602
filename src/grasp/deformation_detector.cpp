#include "grasp/deformation_detector.h"

#include <algorithm>
#include <cmath>

#include "core/small_median.h"

namespace gw {

Status ValidateDetectorConfig(const DetectorConfig& config, const DeltaConfig& dm) {
  GW_RETURN_IF_ERROR(ValidateDeltaConfig(dm));
  if (config.smoothing < 1 || config.smoothing > kMaxSmoothing || config.smoothing % 2 == 0) {
    return InvalidArgument("detector.smoothing must be odd in [1, %d], got %d", kMaxSmoothing,
                           config.smoothing);
  }
  if (config.reference_frames < config.smoothing + 1 ||
      config.reference_frames > kMaxReferenceFrames) {
    return InvalidArgument("detector.reference_frames must be in [smoothing+1, %d], got %d",
                           kMaxReferenceFrames, config.reference_frames);
  }
  if (!std::isfinite(config.sigma_k) || config.sigma_k < 0.0f) {
    return InvalidArgument("detector.sigma_k must be finite and >= 0, got %g",
                           static_cast<double>(config.sigma_k));
  }
  if (!std::isfinite(config.min_threshold) || config.min_threshold < 0.0f ||
      config.min_threshold >= 1.0f) {
    return InvalidArgument("detector.min_threshold must be in [0, 1), got %g",
                           static_cast<double>(config.min_threshold));
  }
  if (config.phases < 1 || config.phases > kMaxPhases) {
    return InvalidArgument("detector.phases must be in [1, %d], got %d", kMaxPhases,
                           config.phases);
  }
  if (!std::isfinite(config.shape_sigma_k) || !(config.shape_sigma_k > 0.0f)) {
    return InvalidArgument("detector.shape_sigma_k must be finite and > 0, got %g",
                           static_cast<double>(config.shape_sigma_k));
  }
  for (float m : config.shape_min_sigma) {
    if (!std::isfinite(m) || m < 0.0f) {
      return InvalidArgument("detector.shape_min_sigma must be finite and >= 0, got %g",
                             static_cast<double>(m));
    }
  }
  if (config.phases > 1 && dm.start != StaircaseStart::kEvenGrid) {
    return InvalidArgument("detector.phases > 1 needs delta.start = kEvenGrid");
  }
  return Status::Ok();
}

Status DeformationDetector::Configure(const DetectorConfig& config, const DeltaConfig& dm) {
  GW_RETURN_IF_ERROR(ValidateDetectorConfig(config, dm));
  config_ = config;
  dm_ = dm;
  shape_.Configure(ShapeChannelConfig{config.reference_frames, config.smoothing, config.shape_sigma_k,
                                      config.shape_min_sigma, config.shape_use});
  return Reset();
}

Status DeformationDetector::Reset() {
  bins_ = 0;
  frames_ = 0;
  calibrated_ = false;
  have_smoothed_ = false;
  tracking_ = false;
  track_head_ = 0;
  threshold_ = 0.0f;
  noise_mean_ = 0.0f;
  noise_std_ = 0.0f;
  window_head_ = 0;
  window_count_ = 0;
  shape_.Reset();
  for (BitString& b : reference_bits_) b.Clear();
  for (BitString& b : bits_) b.Clear();
  return Status::Ok();
}

DeltaConfig DeformationDetector::Phase(int k) const {
  // φ_k = φ + (k + 1/2)/K − 1/2 (mod 1): K grids δ/K apart, centred on φ (K = 1: φ itself), so
  // with φ = 1/2 no grid has a level within δ/(2K) of the exact values 0 and 1.
  DeltaConfig c = dm_;
  float off = dm_.grid_offset +
              (static_cast<float>(k) + 0.5f) / static_cast<float>(config_.phases) - 0.5f;
  if (off < 0.0f) off += 1.0f;
  if (off >= 1.0f) off -= 1.0f;
  c.grid_offset = (off >= 0.0f && off < 1.0f) ? off : 0.0f;
  return c;
}

Status DeformationDetector::ModulateAll(std::span<const float> s,
                                        std::array<BitString, kMaxPhases>& out) {
  for (int k = 0; k < config_.phases; ++k) {
    GW_RETURN_IF_ERROR(modulator_.Modulate(s, Phase(k), out[static_cast<std::size_t>(k)]));
  }
  return Status::Ok();
}

Result<std::size_t> DeformationDetector::Differing(
    const std::array<BitString, kMaxPhases>& a, const std::array<BitString, kMaxPhases>& b) const {
  std::size_t d = 0;
  for (int k = 0; k < config_.phases; ++k) {
    const Result<std::size_t> h =
        a[static_cast<std::size_t>(k)].Hamming(b[static_cast<std::size_t>(k)]);
    if (!h.ok()) return h.status();
    d += *h;
  }
  return d;
}

namespace {

Status CheckSignal(std::span<const float> s) {
  if (s.empty()) return Unavailable("detector: empty signature");
  if (s.size() > kMaxBins) {
    return InvalidArgument("detector: signature of %zu bins, max %zu", s.size(), kMaxBins);
  }
  for (float v : s) {
    if (!std::isfinite(v)) return InvalidArgument("detector: non-finite signature value");
  }
  return Status::Ok();
}

Status CheckBits(std::size_t bins, const DeltaConfig& dm) {
  const std::size_t m = DeltaModulator::SampleCount(bins, dm.alpha);
  if (m > BitString::kCapacity) {
    return ResourceExhausted("detector: %zu bins at alpha %d need %zu DM bits, capacity %zu "
                             "(dropped %zu)",
                             bins, dm.alpha, m, BitString::kCapacity, m - BitString::kCapacity);
  }
  return Status::Ok();
}

}  // namespace

Status DeformationDetector::SetReference(std::span<const float> reference, float threshold) {
  GW_RETURN_IF_ERROR(CheckSignal(reference));
  if (!std::isfinite(threshold) || threshold < 0.0f || threshold > 1.0f) {
    return InvalidArgument("detector: threshold must be in [0, 1], got %g",
                           static_cast<double>(threshold));
  }
  GW_RETURN_IF_ERROR(CheckBits(reference.size(), dm_));
  GW_RETURN_IF_ERROR(Reset());
  bins_ = reference.size();
  std::copy(reference.begin(), reference.end(), reference_.begin());
  for (int i = 0; i < config_.reference_frames; ++i) {
    std::copy(reference.begin(), reference.end(), calibration_[static_cast<std::size_t>(i)].begin());
  }
  GW_RETURN_IF_ERROR(
      ModulateAll(std::span<const float>(reference_.data(), bins_), reference_bits_));
  threshold_ = threshold;
  calibrated_ = true;
  return Status::Ok();
}

void DeformationDetector::PushWindow(std::span<const float> s) {
  std::copy(s.begin(), s.end(), window_[static_cast<std::size_t>(window_head_)].begin());
  window_head_ = (window_head_ + 1) % config_.smoothing;
  if (window_count_ < config_.smoothing) ++window_count_;
}

void DeformationDetector::MedianOf(const Row* const* rows, int count, Row& out) const {
  float v[kMaxSmoothing];
  for (std::size_t b = 0; b < bins_; ++b) {
    for (int i = 0; i < count; ++i) v[i] = (*rows[i])[b];
    out[b] = SmallMedian(v, count);  // count <= kMaxSmoothing (15)
  }
}

Status DeformationDetector::RebuildReference() {
  const int r = config_.reference_frames;
  // Mean of the R reference frames (accumulated in double).
  for (std::size_t b = 0; b < bins_; ++b) {
    double s = 0.0;
    for (int i = 0; i < r; ++i) {
      s += static_cast<double>(calibration_[static_cast<std::size_t>(i)][b]);
    }
    reference_[b] = static_cast<float>(s / r);
  }
  return ModulateAll(std::span<const float>(reference_.data(), bins_), reference_bits_);
}

Status DeformationDetector::Calibrate() {
  const int r = config_.reference_frames;
  const int w = config_.smoothing;
  GW_RETURN_IF_ERROR(RebuildReference());
  const double total_bits =
      static_cast<double>(reference_bits_[0].size()) * static_cast<double>(config_.phases);

  // Leave-window-out distances (see the header, step 4) over the calibration windows.
  const Row* rows[kMaxSmoothing];
  int order[kMaxReferenceFrames];
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  CalibrationWindows windows(r, w);
  while (windows.Next(order)) {
    for (int i = 0; i < w; ++i) rows[i] = &calibration_[static_cast<std::size_t>(order[i])];
    MedianOf(rows, w, smoothed_);
    for (std::size_t b = 0; b < bins_; ++b) {
      double s = static_cast<double>(reference_[b]) * r;
      for (int i = 0; i < w; ++i) s -= static_cast<double>((*rows[i])[b]);
      scratch_[b] = static_cast<float>(s / (r - w));
    }
    GW_RETURN_IF_ERROR(ModulateAll(std::span<const float>(smoothed_.data(), bins_), bits_));
    GW_RETURN_IF_ERROR(ModulateAll(std::span<const float>(scratch_.data(), bins_), loo_bits_));
    const Result<std::size_t> h = Differing(bits_, loo_bits_);
    if (!h.ok()) return h.status();
    const double d = static_cast<double>(*h) / total_bits;
    sum += d;
    sum2 += d * d;
    ++n;
  }
  const double mean = sum / n;
  const double var = n > 1 ? std::max(0.0, (sum2 - sum * mean) / (n - 1)) : 0.0;
  const double sd = std::sqrt(var);
  noise_mean_ = static_cast<float>(mean);
  noise_std_ = static_cast<float>(sd);
  threshold_ = std::max(config_.min_threshold,
                        static_cast<float>(mean + static_cast<double>(config_.sigma_k) * sd));
  shape_.Calibrate();  // step 7, on the same windows
  calibrated_ = true;
  return Status::Ok();
}

Result<DetectorOutput> DeformationDetector::Update(const Signature& signature) {
  return Update(signature.values(), nullptr);
}

Result<DetectorOutput> DeformationDetector::Update(std::span<const float> signature) {
  return Update(signature, nullptr);
}

Result<DetectorOutput> DeformationDetector::Update(const Signature& signature,
                                                   const ShapeFeatures* shape) {
  return Update(signature.values(), shape);
}

Result<DetectorOutput> DeformationDetector::Update(std::span<const float> signature,
                                                   const ShapeFeatures* shape) {
  GW_RETURN_IF_ERROR(CheckSignal(signature));
  if (shape != nullptr) {
    for (float v : shape->values) {
      if (!std::isfinite(v)) return InvalidArgument("detector: non-finite shape feature");
    }
  }
  if (bins_ != 0 && signature.size() != bins_) {
    return InvalidArgument("detector: signature has %zu bins, reference %zu", signature.size(),
                           bins_);
  }
  GW_RETURN_IF_ERROR(CheckBits(signature.size(), dm_));
  bins_ = signature.size();
  PushWindow(signature);
  shape_.Push(shape);

  DetectorOutput out;
  if (!calibrated_) {
    std::copy(signature.begin(), signature.end(),
              calibration_[static_cast<std::size_t>(frames_)].begin());
    shape_.StoreCalibration(frames_, shape);
    ++frames_;
    if (frames_ == config_.reference_frames) GW_RETURN_IF_ERROR(Calibrate());
    out.threshold = threshold_;
    return out;  // calibration frame: no detection (also the frame that completes calibration)
  }

  const Row* rows[kMaxSmoothing];
  for (int i = 0; i < window_count_; ++i) rows[i] = &window_[static_cast<std::size_t>(i)];
  MedianOf(rows, window_count_, smoothed_);
  have_smoothed_ = true;
  GW_RETURN_IF_ERROR(ModulateAll(std::span<const float>(smoothed_.data(), bins_), bits_));
  const Result<std::size_t> h = Differing(bits_, reference_bits_);
  if (!h.ok()) return h.status();
  const std::size_t total = bits_[0].size() * static_cast<std::size_t>(config_.phases);
  out.calibrated = true;
  out.differing_bits = static_cast<int>(*h);
  out.total_bits = static_cast<int>(total);
  out.level = static_cast<float>(static_cast<double>(*h) / static_cast<double>(total));
  out.threshold = threshold_;
  out.pulse = out.level > threshold_;
  const ShapeReading shape_reading = shape_.Read(shape);
  out.shape_valid = shape_reading.valid;
  out.shape_level = shape_reading.level;
  out.shape_threshold = shape_reading.threshold;
  out.shape_pulse = shape_reading.pulse;
  if (tracking_) {
    std::copy(signature.begin(), signature.end(),
              calibration_[static_cast<std::size_t>(track_head_)].begin());
    shape_.Track(track_head_, shape);
    track_head_ = (track_head_ + 1) % config_.reference_frames;
    GW_RETURN_IF_ERROR(RebuildReference());
  }
  return out;
}

}  // namespace gw
