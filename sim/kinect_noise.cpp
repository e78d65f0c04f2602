#include "sim/kinect_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/mt19937.h"

namespace gw::sim {
namespace {

class Rng {
 public:
  // One 32-bit seed from (seed, frame) through a splitmix64 step (std::seed_seq would
  // allocate); the Mersenne Twister's own initialisation spreads it over the state.
  Rng(std::uint32_t seed, std::uint32_t frame) {
    std::uint64_t x = (static_cast<std::uint64_t>(seed) << 32 | frame) + 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    gen_.Seed(static_cast<std::uint32_t>(x ^ (x >> 32)));
  }
  // Uniform in [0, 1).
  float Uniform() { return static_cast<float>(gen_() >> 8) * (1.0f / 16777216.0f); }
  // Raw 32-bit draw (e.g. for a Bernoulli test against a fixed-point threshold).
  std::uint32_t Bits() { return gen_(); }
  // Standard normal, Marsaglia's polar method (one of each pair kept for the next call).
  float Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    float x, y, r2;
    do {
      x = 2.0f * Uniform() - 1.0f;
      y = 2.0f * Uniform() - 1.0f;
      r2 = x * x + y * y;
    } while (r2 >= 1.0f || r2 == 0.0f);
    const float m = std::sqrt(-2.0f * std::log(r2) / r2);
    spare_ = y * m;
    has_spare_ = true;
    return x * m;
  }

 private:
  Mt19937 gen_;
  bool has_spare_ = false;
  float spare_ = 0.0f;
};

// std::round for 0 < x < 2^31, without the libm call (x86-64's baseline has no rounding
// instruction): t = trunc(x); x - t is exact (the fraction of a float), so comparing it with 0.5
// rounds halves away from zero exactly as std::round does. Other x go to std::round.
float RoundNonNegative(float x) {
  if (!(x > 0.0f && x < 2147483648.0f)) return std::round(x);
  const float t = static_cast<float>(static_cast<std::int32_t>(x));
  return t + static_cast<float>(x - t >= 0.5f);  // no branch: the fraction is random
}

}  // namespace

float KinectNoise::QuantizeDisparity(float z) const {
  if (!(z > 0.0f)) return 0.0f;
  const float fb = cfg_.disparity_focal * std::fabs(cfg_.baseline);
  const float d = fb / z;
  const float dq = RoundNonNegative(d / cfg_.subpixel) * cfg_.subpixel;
  if (!(dq > 0.0f)) return 0.0f;  // beyond the last disparity step: no reading
  return fb / dq;
}

void KinectNoise::ProjectorShadow(std::span<const float> depth, int width, int height, float fx,
                                  float baseline, std::span<std::uint8_t> mask) {
  std::fill(mask.begin(), mask.end(), std::uint8_t{0});
  if (baseline == 0.0f) return;
  const float fb = fx * baseline;
  constexpr float kTol = 1e-3f;
  for (int v = 0; v < height; ++v) {
    const float* row = depth.data() + static_cast<std::size_t>(v) * width;
    std::uint8_t* m = mask.data() + static_cast<std::size_t>(v) * width;
    if (baseline > 0.0f) {
      // u_p = u - fb/z must increase with u: scan right to left, keep the minimum to the right.
      float min_up = std::numeric_limits<float>::infinity();
      for (int u = width - 1; u >= 0; --u) {
        const float z = row[u];
        if (!(z > 0.0f)) continue;
        const float up = static_cast<float>(u) - fb / z;
        if (up > min_up + kTol) {
          m[u] = 1;
        } else {
          min_up = std::min(min_up, up);
        }
      }
    } else {
      // Projector on -x: u_p = u + |fb|/z; scan left to right, keep the maximum to the left.
      float max_up = -std::numeric_limits<float>::infinity();
      for (int u = 0; u < width; ++u) {
        const float z = row[u];
        if (!(z > 0.0f)) continue;
        const float up = static_cast<float>(u) - fb / z;
        if (up < max_up - kTol) {
          m[u] = 1;
        } else {
          max_up = std::max(max_up, up);
        }
      }
    }
  }
}

Status KinectNoise::Apply(std::span<const float> ideal, std::span<const float> cos_incidence,
                          const Intrinsics& k, std::uint32_t seed, std::uint32_t frame,
                          std::span<std::uint16_t> out) {
  const int w = k.width, h = k.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (n == 0 || ideal.size() != n || out.size() != n ||
      (!cos_incidence.empty() && cos_incidence.size() != n)) {
    return InvalidArgument("KinectNoise: image %dx%d, depth %zu, cos %zu, out %zu", w, h,
                           ideal.size(), cos_incidence.size(), out.size());
  }
  if (!(cfg_.depth_scale > 0.0f) || !(cfg_.disparity_focal > 0.0f) || !(cfg_.subpixel > 0.0f) ||
      !(k.fx > 0.0f)) {
    return InvalidArgument("KinectNoise: depth_scale, disparity_focal, subpixel, fx must be > 0");
  }
  const float max_z = 65535.0f / cfg_.depth_scale;
  auto to_raw = [&](float z) -> std::uint16_t {
    if (!(z > 0.0f) || z > max_z) return 0;
    return static_cast<std::uint16_t>(std::min(z * cfg_.depth_scale + 0.5f, 65535.0f));  // round
  };
  if (!cfg_.enabled) {
    for (std::size_t i = 0; i < n; ++i) out[i] = to_raw(ideal[i]);
    return Status::Ok();
  }

  Rng rng(seed, frame);
  work_.assign(ideal.begin(), ideal.end());
  mask_.assign(n, 0);
  if (cfg_.shadow) ProjectorShadow(ideal, w, h, k.fx, cfg_.baseline, mask_);

  if (cfg_.veils) {
    // The largest jump from each pixel to a valid 4-neighbour (left, right, up, down; the first
    // of equal jumps is the one kept). Most pixels lie on smooth surfaces: their largest jump is
    // found first, without the neighbour, and only one above veil_jump looks for it.
    const float* row_z = ideal.data();
    for (int v = 0; v < h; ++v, row_z += w) {
      const float* up = v > 0 ? row_z - w : nullptr;
      const float* down = v + 1 < h ? row_z + w : nullptr;
      for (int u = 0; u < w; ++u) {
        const float z = row_z[u];
        if (!(z > 0.0f)) continue;
        const float n4[4] = {u > 0 ? row_z[u - 1] : 0.0f, u + 1 < w ? row_z[u + 1] : 0.0f,
                             up ? up[u] : 0.0f, down ? down[u] : 0.0f};
        float jump = 0.0f;
        for (float zn : n4) {
          if (zn > 0.0f) jump = std::max(jump, std::fabs(zn - z));
        }
        if (!(jump > cfg_.veil_jump)) continue;
        float other = 0.0f;  // stays 0 when every jump is 0 (a negative veil_jump)
        for (int j = 0; j < 4 && jump > 0.0f; ++j) {
          if (n4[j] > 0.0f && std::fabs(n4[j] - z) == jump) {
            other = n4[j];
            break;
          }
        }
        if (rng.Uniform() < cfg_.veil_prob) {
          const float fore = std::min(z, other), back = std::max(z, other);
          work_[static_cast<std::size_t>(v) * w + u] = fore + rng.Uniform() * (back - fore);
        }
      }
    }
  }

  const float cos_grazing = std::cos(cfg_.grazing_deg * std::numbers::pi_v<float> / 180.0f);
  // Dropout as a fixed-point threshold on one raw draw per pixel.
  const double p_drop = std::clamp(static_cast<double>(cfg_.dropout), 0.0, 1.0);
  const std::uint64_t drop_threshold = static_cast<std::uint64_t>(p_drop * 4294967296.0);
  for (std::size_t i = 0; i < n; ++i) {
    float z = work_[i];
    const bool drop = rng.Bits() < drop_threshold;  // drawn for every pixel: stable streams
    if (!(z > 0.0f) || mask_[i] || drop ||
        (!cos_incidence.empty() && cos_incidence[i] < cos_grazing)) {
      out[i] = 0;
      continue;
    }
    if (cfg_.axial) z += cfg_.sigma_coeff * z * z * rng.Normal();
    if (cfg_.quantize) z = QuantizeDisparity(z);
    out[i] = (z >= cfg_.min_range && z <= cfg_.max_range) ? to_raw(z) : std::uint16_t{0};
  }
  return Status::Ok();
}

}  // namespace gw::sim
