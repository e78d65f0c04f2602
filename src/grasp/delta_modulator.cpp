#include "grasp/delta_modulator.h"

#include <bit>
#include <cmath>

namespace gw {

Status ValidateDeltaConfig(const DeltaConfig& config) {
  if (!std::isfinite(config.delta) || !(config.delta > 0.0f)) {
    return InvalidArgument("delta.delta must be finite and > 0, got %g",
                           static_cast<double>(config.delta));
  }
  if (config.alpha < 1 || config.alpha > kMaxDeltaAlpha) {
    return InvalidArgument("delta.alpha must be in [1, %d], got %d", kMaxDeltaAlpha, config.alpha);
  }
  if (!std::isfinite(config.grid_offset) || config.grid_offset < 0.0f ||
      config.grid_offset >= 1.0f) {
    return InvalidArgument("delta.grid_offset must be in [0, 1), got %g",
                           static_cast<double>(config.grid_offset));
  }
  if (config.start != StaircaseStart::kFirstSample && config.start != StaircaseStart::kEvenGrid) {
    return InvalidArgument("delta.start is not a StaircaseStart value");
  }
  return Status::Ok();
}

void BitString::Clear() {
  words_.fill(0);
  size_ = 0;
}

bool BitString::PushBack(bool bit) {
  if (size_ == kCapacity) return false;
  if (bit) words_[size_ / 64] |= std::uint64_t{1} << (size_ % 64);
  ++size_;
  return true;
}

bool BitString::Get(std::size_t i) const {
  if (i >= size_) return false;
  return ((words_[i / 64] >> (i % 64)) & 1u) != 0;
}

Result<std::size_t> BitString::Hamming(const BitString& other) const {
  if (other.size_ != size_) {
    return InvalidArgument("Hamming distance of bit strings of sizes %zu and %zu", size_,
                           other.size_);
  }
  std::size_t d = 0;
  const std::size_t words = (size_ + 63) / 64;
  for (std::size_t w = 0; w < words; ++w) {
    d += static_cast<std::size_t>(std::popcount(words_[w] ^ other.words_[w]));
  }
  return d;
}

Status BitString::Xor(const BitString& other, BitString& out) const {
  if (other.size_ != size_) {
    return InvalidArgument("XOR of bit strings of sizes %zu and %zu", size_, other.size_);
  }
  const std::size_t n = size_;
  for (std::size_t w = 0; w < kWords; ++w) out.words_[w] = words_[w] ^ other.words_[w];
  out.size_ = n;
  return Status::Ok();
}

std::size_t BitString::Count() const {
  std::size_t c = 0;
  for (std::uint64_t w : words_) c += static_cast<std::size_t>(std::popcount(w));
  return c;
}

bool BitString::operator==(const BitString& other) const {
  return size_ == other.size_ && words_ == other.words_;
}

std::size_t DeltaModulator::SampleCount(std::size_t n, int alpha) {
  if (n == 0 || alpha < 1) return 0;
  return (n - 1) * static_cast<std::size_t>(alpha) + 1;
}

double DeltaModulator::StartValue(float x0, const DeltaConfig& config) {
  const double x = static_cast<double>(x0);
  if (config.start == StaircaseStart::kFirstSample) return x;
  const double d = static_cast<double>(config.delta);
  const double offset = static_cast<double>(config.grid_offset) * d;
  return offset + 2.0 * d * std::round((x - offset) / (2.0 * d));
}

Status DeltaModulator::Modulate(std::span<const float> signal, const DeltaConfig& config,
                                BitString& out) const {
  out.Clear();
  GW_RETURN_IF_ERROR(ValidateDeltaConfig(config));
  if (signal.empty()) return InvalidArgument("delta modulation of an empty signal");
  for (float v : signal) {
    if (!std::isfinite(v)) return InvalidArgument("delta modulation of a non-finite signal");
  }
  const std::size_t m = SampleCount(signal.size(), config.alpha);
  if (m > BitString::kCapacity) {
    return ResourceExhausted("delta modulation needs %zu bits, capacity %zu (dropped %zu)", m,
                             BitString::kCapacity, m - BitString::kCapacity);
  }
  const double s0 = StartValue(signal[0], config);
  const double d = static_cast<double>(config.delta);
  const std::size_t alpha = static_cast<std::size_t>(config.alpha);
  const double inv_alpha = 1.0 / static_cast<double>(config.alpha);
  long level = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = k / alpha;
    const std::size_t r = k % alpha;
    double x = static_cast<double>(signal[i]);
    if (r != 0) {
      const double f = static_cast<double>(r) * inv_alpha;
      x += f * (static_cast<double>(signal[i + 1]) - x);
    }
    const double s = s0 + static_cast<double>(level) * d;
    const bool bit = x >= s;
    out.PushBack(bit);  // m <= capacity, checked above
    level += bit ? 1 : -1;
  }
  return Status::Ok();
}

}  // namespace gw
