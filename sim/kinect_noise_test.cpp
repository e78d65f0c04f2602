#include "sim/kinect_noise.h"

#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <vector>

namespace gw::sim {
namespace {

Intrinsics Small(int w, int h) {
  Intrinsics k;
  k.width = static_cast<std::uint16_t>(w);
  k.height = static_cast<std::uint16_t>(h);
  k.cx = 0.5f * static_cast<float>(w) - 0.5f;
  k.cy = 0.5f * static_cast<float>(h) - 0.5f;
  return k;  // fx = fy = 525 kept: the geometry of the full-size camera
}

KinectNoiseConfig Only() {
  KinectNoiseConfig c;
  c.axial = c.quantize = c.shadow = c.veils = false;
  c.dropout = 0.0f;
  c.grazing_deg = 90.0f;
  return c;
}

struct Stats {
  double mean = 0, sd = 0;
  int valid = 0;
};
Stats Measure(const std::vector<std::uint16_t>& raw, float scale) {
  Stats s;
  double sum = 0, sum2 = 0;
  for (std::uint16_t r : raw) {
    if (r == 0) continue;
    const double z = r / static_cast<double>(scale);
    sum += z;
    sum2 += z * z;
    ++s.valid;
  }
  s.mean = sum / s.valid;
  s.sd = std::sqrt(sum2 / s.valid - s.mean * s.mean);
  return s;
}

}  // namespace

TEST_CASE("noise off: only the rounding to the depth scale") {
  KinectNoiseConfig c;
  c.enabled = false;
  KinectNoise n(c);
  const Intrinsics k = Small(4, 1);
  const std::vector<float> z = {0.0f, 1.0f, 0.80003f, 13.2f};
  std::vector<std::uint16_t> out(4);
  REQUIRE(n.Apply(z, {}, k, 1, 0, out).ok());
  CHECK(out[0] == 0);
  CHECK(out[1] == 5000);
  CHECK(out[2] == 4000);  // 4000.15 rounds down
  CHECK(out[3] == 0);     // beyond 65535 / 5000 m: no reading
  std::vector<std::uint16_t> bad(3);
  CHECK(n.Apply(z, {}, k, 1, 0, bad).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("axial noise: sigma at 1 m is 1.425e-3 z^2 within 10%, unbiased") {
  KinectNoiseConfig c = Only();
  c.axial = true;
  KinectNoise n(c);
  const Intrinsics k = Small(320, 240);
  std::vector<float> z(320 * 240, 1.0f);
  std::vector<std::uint16_t> out(z.size());
  REQUIRE(n.Apply(z, {}, k, 3, 0, out).ok());
  const Stats s = Measure(out, c.depth_scale);
  CHECK(s.valid == static_cast<int>(z.size()));
  CHECK(s.sd == doctest::Approx(1.425e-3).epsilon(0.10));
  CHECK(std::fabs(s.mean - 1.0) < 5e-5);
  // sigma grows with z^2: at 2 m four times as large.
  std::vector<float> z2(z.size(), 2.0f);
  REQUIRE(n.Apply(z2, {}, k, 3, 1, out).ok());
  CHECK(Measure(out, c.depth_scale).sd == doctest::Approx(4 * 1.425e-3).epsilon(0.10));
}

TEST_CASE("axial noise plus disparity quantisation at 1 m: total sigma a bit above the axial one") {
  KinectNoiseConfig c = Only();
  c.axial = c.quantize = true;
  KinectNoise n(c);
  const Intrinsics k = Small(320, 240);
  std::vector<float> z(320 * 240, 1.0f);
  std::vector<std::uint16_t> out(z.size());
  REQUIRE(n.Apply(z, {}, k, 4, 0, out).ok());
  const Stats s = Measure(out, c.depth_scale);
  // Quantisation step at 1 m is 3.17 mm: adds roughly step^2/12 of variance.
  CHECK(s.sd > 1.425e-3);
  CHECK(s.sd < 1.35 * 1.425e-3);
}

TEST_CASE("disparity quantisation: levels f b / (k/8), step z^2/(8 f b) at 0.9 m") {
  KinectNoise n(Only());
  std::set<float> levels;
  for (int i = 0; i <= 4000; ++i) levels.insert(n.QuantizeDisparity(0.88f + 0.04f * i / 4000.0f));
  // Every level is exactly f b / (k / 8).
  const double fb = 525.0 * 0.075;
  for (float l : levels) {
    const double k8 = fb / l * 8.0;
    CHECK(std::fabs(k8 - std::round(k8)) < 1e-3);
  }
  // Spacing around 0.9 m.
  float below = 0, above = 0;
  for (float l : levels) {
    if (l <= 0.9f) below = l;
    if (l > 0.9f && above == 0) above = l;
  }
  const double step = above - below;
  CHECK(step == doctest::Approx(0.9 * 0.9 / (8 * fb)).epsilon(0.03));  // 2.57 mm
  CHECK(step > 0.0024);
  CHECK(step < 0.0027);
  // With the Kinect's raw IR focal length (~580 px) it is the often quoted 2.3 mm.
  KinectNoiseConfig c580 = Only();
  c580.disparity_focal = 580.0f;
  KinectNoise n580(c580);
  const double zq = n580.QuantizeDisparity(0.9f);
  const double d = 580.0 * 0.075 / zq;  // k/8
  const double next = 580.0 * 0.075 / (d - 0.125);
  CHECK(next - zq == doctest::Approx(0.00233).epsilon(0.03));
  CHECK(n.QuantizeDisparity(0.0f) == 0.0f);
}

TEST_CASE("dropout about 1%, grazing angles and range limits give 0") {
  KinectNoiseConfig c = Only();
  c.dropout = 0.01f;
  c.grazing_deg = 80.0f;
  KinectNoise n(c);
  const Intrinsics k = Small(320, 240);
  std::vector<float> z(320 * 240, 1.0f);
  std::vector<float> cosv(z.size(), 1.0f);
  for (std::size_t i = 0; i < 100; ++i) cosv[i] = 0.15f;      // 81.4 deg: missing
  for (std::size_t i = 100; i < 200; ++i) cosv[i] = 0.2f;     // 78.5 deg: kept (unless dropped)
  z[300] = 0.3f;   // too near
  z[301] = 5.0f;   // too far
  std::vector<std::uint16_t> out(z.size());
  REQUIRE(n.Apply(z, cosv, k, 5, 0, out).ok());
  int zeros = 0;
  for (std::size_t i = 0; i < 100; ++i) CHECK(out[i] == 0);
  int kept = 0;
  for (std::size_t i = 100; i < 200; ++i) kept += out[i] != 0;
  CHECK(kept >= 95);
  CHECK(out[300] == 0);
  CHECK(out[301] == 0);
  for (std::size_t i = 302; i < out.size(); ++i) zeros += out[i] == 0;
  const double frac = zeros / static_cast<double>(out.size() - 302);
  CHECK(frac > 0.008);
  CHECK(frac < 0.012);
}

TEST_CASE("projector shadow: left of a foreground block for a projector on +x, width f b (1/z1 - 1/z2)") {
  const int w = 200, h = 3;
  const float z_fore = 0.8f, z_back = 1.0f, fx = 525.0f, b = 0.075f;
  std::vector<float> depth(w * h, z_back);
  for (int v = 0; v < h; ++v) {
    for (int u = 100; u < 130; ++u) depth[v * w + u] = z_fore;
  }
  std::vector<std::uint8_t> mask(depth.size());
  KinectNoise::ProjectorShadow(depth, w, h, fx, b, mask);
  const float expected = fx * b * (1.0f / z_fore - 1.0f / z_back);  // 9.84 px
  for (int v = 0; v < h; ++v) {
    int left = 0, right = 0, on_block = 0;
    for (int u = 0; u < w; ++u) {
      if (!mask[v * w + u]) continue;
      if (u < 100) ++left;
      if (u >= 130) ++right;
      if (u >= 100 && u < 130) ++on_block;
    }
    CHECK(right == 0);
    CHECK(on_block == 0);
    CHECK(std::abs(left - expected) <= 1.0f);
    // Contiguous band ending at the block's left edge.
    for (int u = 100 - left; u < 100; ++u) CHECK(mask[v * w + u] == 1);
  }
  // Brute-force reference: a background pixel is shadowed iff the segment from its 3-D point
  // to the projector at (b, 0) passes behind the block's front face (z = z_fore, its x range).
  const float cx = 99.5f;
  for (int u = 0; u < 100; ++u) {
    const float x = (u - cx) * z_back / fx;
    // Where the segment crosses z = z_fore:
    const float s = (z_back - z_fore) / z_back;
    const float xc = x + s * (b - x);
    const float x0 = (100 - 0.5f - cx) * z_fore / fx, x1 = (130 - 0.5f - cx) * z_fore / fx;
    const bool occluded = xc >= x0 && xc <= x1;
    // The scanline method works on pixel centres; allow disagreement only at the band's edge.
    if (std::fabs(xc - x0) > 0.6f * z_fore / fx) CHECK(static_cast<bool>(mask[u]) == occluded);
  }
  // Projector on the other side: the band moves to the right of the block.
  KinectNoise::ProjectorShadow(depth, w, h, fx, -b, mask);
  int left = 0, right = 0;
  for (int u = 0; u < w; ++u) {
    if (mask[u]) (u < 100 ? left : right) += 1;
  }
  CHECK(left == 0);
  CHECK(std::abs(right - expected) <= 1.0f);
}

TEST_CASE("veils: mixed depths only next to jumps > 2 cm, with about the set probability") {
  KinectNoiseConfig c = Only();
  c.veils = true;
  c.veil_prob = 0.5f;
  KinectNoise n(c);
  const int w = 100, h = 200;
  const Intrinsics k = Small(w, h);
  std::vector<float> z(w * h, 1.2f);
  for (int v = 0; v < h; ++v) {
    for (int u = 50; u < w; ++u) z[v * w + u] = 0.8f;
    z[v * w + 10] = 1.21f;  // a 1 cm step: no veil
  }
  std::vector<std::uint16_t> out(z.size());
  REQUIRE(n.Apply(z, {}, k, 9, 0, out).ok());
  int mixed = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float got = out[v * w + u] / 5000.0f;
      if (u == 49 || u == 50) {
        CHECK(got >= 0.8f - 1e-4f);
        CHECK(got <= 1.2f + 1e-4f);
        if (got > 0.8f + 1e-3f && got < 1.2f - 1e-3f) ++mixed;
      } else {
        CHECK(got == doctest::Approx(z[v * w + u]).epsilon(1e-3));
      }
    }
  }
  CHECK(mixed > 0.4 * 2 * h);
  CHECK(mixed < 0.6 * 2 * h);
}

TEST_CASE("determinism: same seed and frame give the same bytes, others differ") {
  KinectNoise a, b;
  const Intrinsics k = Small(64, 48);
  std::vector<float> z(64 * 48);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = 0.7f + 0.001f * static_cast<float>(i % 97);
  std::vector<std::uint16_t> o1(z.size()), o2(z.size()), o3(z.size()), o4(z.size());
  REQUIRE(a.Apply(z, {}, k, 42, 7, o1).ok());
  REQUIRE(b.Apply(z, {}, k, 42, 7, o2).ok());
  REQUIRE(a.Apply(z, {}, k, 43, 7, o3).ok());
  REQUIRE(a.Apply(z, {}, k, 42, 8, o4).ok());
  CHECK(o1 == o2);
  CHECK(o1 != o3);
  CHECK(o1 != o4);
}

}  // namespace gw::sim
