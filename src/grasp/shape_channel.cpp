#include "grasp/shape_channel.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/small_median.h"

namespace gw {

void ShapeChannel::Configure(const ShapeChannelConfig& config) {
  config_ = config;
  Reset();
}

void ShapeChannel::Reset() {
  window_head_ = 0;
  window_count_ = 0;
  count_ = 0;
  calibrated_ = false;
  reference_ = {};
  sigma_ = {};
}

void ShapeChannel::Push(const ShapeFeatures* shape) {
  if (shape == nullptr) return;
  window_[static_cast<std::size_t>(window_head_)] = shape->values;
  window_head_ = (window_head_ + 1) % config_.smoothing;
  if (window_count_ < config_.smoothing) ++window_count_;
}

void ShapeChannel::StoreCalibration(int index, const ShapeFeatures* shape) {
  if (shape == nullptr || count_ != index) return;
  frames_[static_cast<std::size_t>(index)] = shape->values;
  ++count_;
}

void ShapeChannel::RebuildReference() {
  const int r = config_.reference_frames;
  for (std::size_t f = 0; f < static_cast<std::size_t>(kShapeFeatures); ++f) {
    double s = 0.0;
    for (int i = 0; i < r; ++i) s += static_cast<double>(frames_[static_cast<std::size_t>(i)][f]);
    reference_[f] = static_cast<float>(s / r);
  }
}

void ShapeChannel::Calibrate() {
  const int r = config_.reference_frames;
  const int w = config_.smoothing;
  if (count_ != r) return;
  RebuildReference();
  std::array<double, kShapeFeatures> sum2{};
  CalibrationWindows windows(r, w);
  int order[kMaxReferenceFrames];
  int n = 0;
  while (windows.Next(order)) {
    // The window's median against the leave-window-out mean, per feature.
    for (std::size_t f = 0; f < static_cast<std::size_t>(kShapeFeatures); ++f) {
      float v[kMaxSmoothing];
      double s = static_cast<double>(reference_[f]) * r;
      for (int i = 0; i < w; ++i) {
        v[i] = frames_[static_cast<std::size_t>(order[i])][f];
        s -= static_cast<double>(v[i]);
      }
      const double diff = static_cast<double>(SmallMedian(v, w)) - s / (r - w);
      sum2[f] += diff * diff;
    }
    ++n;
  }
  for (std::size_t f = 0; f < static_cast<std::size_t>(kShapeFeatures); ++f) {
    sigma_[f] = std::max(config_.min_sigma[f], static_cast<float>(std::sqrt(sum2[f] / n)));
  }
  calibrated_ = true;
}

ShapeReading ShapeChannel::Read(const ShapeFeatures* shape) const {
  ShapeReading out;
  if (!calibrated_ || shape == nullptr) return out;
  float z = 0.0f;
  for (std::size_t f = 0; f < static_cast<std::size_t>(kShapeFeatures); ++f) {
    if (!config_.use[f]) continue;
    float v[kMaxSmoothing];
    const int c = window_count_;
    for (int i = 0; i < c; ++i) v[i] = window_[static_cast<std::size_t>(i)][f];
    const float med = SmallMedian(v, c);
    z = std::max(z, std::fabs(med - reference_[f]) / std::max(sigma_[f], 1e-12f));
  }
  out.valid = true;
  out.level = z;
  out.threshold = config_.sigma_k;
  out.pulse = z > config_.sigma_k;
  return out;
}

void ShapeChannel::Track(int slot, const ShapeFeatures* shape) {
  if (!calibrated_ || shape == nullptr) return;
  frames_[static_cast<std::size_t>(slot)] = shape->values;
  RebuildReference();
}

}  // namespace gw
