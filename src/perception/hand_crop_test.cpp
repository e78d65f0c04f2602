#include "perception/hand_crop.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

constexpr int kW = 160, kH = 120;
Intrinsics Small() {
  Intrinsics k;
  k.width = kW;
  k.height = kH;
  k.fx = k.fy = 131.25f;  // 525 / 4
  k.cx = 79.5f;
  k.cy = 59.5f;
  return k;
}

// A fronto-parallel wall at z = 1 m (raw 1000 at scale 1000) with a raised square block at
// z = 0.9 m in pixels [60,100) x [40,80).
std::vector<std::uint16_t> WallWithBlock() {
  std::vector<std::uint16_t> d(kW * kH, 1000);
  for (int v = 40; v < 80; ++v)
    for (int u = 60; u < 100; ++u) d[v * kW + u] = 900;
  return d;
}

TEST_CASE("crop keeps exactly the pixels a brute-force filter keeps") {
  const Intrinsics k = Small();
  std::vector<std::uint16_t> depth = WallWithBlock();
  depth[50 * kW + 30] = 0;  // a dropout: its 8 neighbours become shadow-rim drops
  Workspace ws;
  ws.centre = Eigen::Vector3f(0, 0, 0.95f);
  ws.radius = 0.3f;
  CropConfig cfg;
  cfg.border_px = 5;
  FixedVector<Point, kW * kH> out;
  CropStats st;
  REQUIRE(ExtractHandCrop(depth, {}, k, 1000.0f, ws, cfg, out, &st).ok());

  // Reference: every pixel, same rules, written independently.
  std::size_t expect = 0;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      if (u < 5 || v < 5 || u >= kW - 5 || v >= kH - 5) continue;
      const int raw = depth[v * kW + u];
      if (raw == 0) continue;
      const float z = raw / 1000.0f;
      Eigen::Vector3f p((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
      if ((p - ws.centre).norm() > ws.radius) continue;
      bool edge = false;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int n = depth[(v + dv) * kW + (u + du)];
          if (n == 0 || std::abs(n - raw) > 15) edge = true;  // 0.015 * 0.9..1.0 m => 13.5..15 raw
        }
      if (!edge) ++expect;
    }
  }
  CHECK(out.size() == expect);
  CHECK(st.kept == expect);
  // Block edges (a 10 cm step) are veils: no point may sit between the two depths.
  for (const Point& p : out) {
    CHECK(p.valid == 1);
    const bool wall = std::fabs(p.p.z() - 1.0f) < 1e-4f;
    const bool block = std::fabs(p.p.z() - 0.9f) < 1e-4f;
    CHECK((wall || block));
  }
  CHECK(st.edge > 0);
}

TEST_CASE("crop: sphere, colour, capacity and argument errors") {
  const Intrinsics k = Small();
  std::vector<std::uint16_t> depth(kW * kH, 1000);
  std::vector<std::uint8_t> rgb(kW * kH * 3, 7);
  Workspace ws;
  ws.centre = Eigen::Vector3f(0, 0, 1.0f);
  ws.radius = 0.05f;
  FixedVector<Point, kW * kH> out;
  REQUIRE(ExtractHandCrop(depth, rgb, k, 1000.0f, ws, CropConfig{}, out).ok());
  REQUIRE(!out.empty());
  for (const Point& p : out) {
    CHECK((p.p - ws.centre).norm() <= 0.05f + 1e-6f);
    CHECK(p.r == 7);
  }
  // A disc of radius 5 cm at 1 m is ~ pi * (0.05 * 131.25)^2 ~ 135 pixels.
  CHECK(out.size() == doctest::Approx(3.14159 * 6.5625 * 6.5625).epsilon(0.15));

  FixedVector<Point, 10> tiny;
  CropStats st;
  CHECK(ExtractHandCrop(depth, {}, k, 1000.0f, ws, CropConfig{}, tiny, &st).code() ==
        StatusCode::kResourceExhausted);
  CHECK(tiny.size() == 10);
  CHECK(st.dropped == st.kept - 10);

  CHECK(ExtractHandCrop(std::span(depth).first(100), {}, k, 1000.0f, ws, {}, out).code() == StatusCode::kInvalidArgument);
  CHECK(ExtractHandCrop(depth, std::span(rgb).first(5), k, 1000.0f, ws, {}, out).code() == StatusCode::kInvalidArgument);
  CHECK(ExtractHandCrop(depth, {}, k, 0.0f, ws, {}, out).code() == StatusCode::kInvalidArgument);
  Workspace behind = ws;
  behind.centre.z() = -1.0f;
  CHECK(ExtractHandCrop(depth, {}, k, 1000.0f, behind, {}, out).code() == StatusCode::kUnavailable);
}

// The crop as it was before its integer / neighbourhood-min-max fast paths, kept verbatim as the
// reference: the fast crop must give the same points (bit for bit), in the same order, and the
// same statistics.
Status ReferenceCrop(std::span<const std::uint16_t> depth, std::span<const std::uint8_t> rgb,
                       const Intrinsics& k, float depth_scale, const Workspace& ws,
                       const CropConfig& cfg, Vector<Point>& out, CropStats* stats,
                       const CutPlane* cut) {
  const int w = k.width, h = k.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (depth.size() != n) return InvalidArgument("crop: depth has %zu pixels, intrinsics say %dx%d", depth.size(), w, h);
  if (!rgb.empty() && rgb.size() != 3 * n) return InvalidArgument("crop: rgb has %zu bytes, want %zu", rgb.size(), 3 * n);
  if (!(depth_scale > 0.0f)) return InvalidArgument("crop: depth_scale must be > 0");
  if (!(k.fx > 0.0f) || !(k.fy > 0.0f)) return InvalidArgument("crop: focal lengths must be > 0");
  if (!(ws.radius > 0.0f) || !ws.centre.allFinite()) return InvalidArgument("crop: empty workspace");
  GW_RETURN_IF_ERROR(ValidateCropConfig(cfg));

  CropStats s;
  out.clear();
  // Bounding rectangle of the sphere's projection. For a sphere in front of the camera the
  // projection of its axis-aligned bounding box corners (nearest face) contains it.
  const Eigen::Vector3f& c = ws.centre;
  const float r = ws.radius;
  const float z_near = c.z() - r;
  int u0 = 0, u1 = w - 1, v0 = 0, v1 = h - 1;
  if (c.z() + r <= 0.0f) return Unavailable("crop: workspace is behind the camera");
  if (z_near > 1e-3f) {
    const float xs[2] = {c.x() - r, c.x() + r};
    const float ys[2] = {c.y() - r, c.y() + r};
    float umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (float x : xs) {
      for (float zz : {z_near, c.z() + r}) {
        const float u = k.fx * x / zz + k.cx;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
      }
    }
    for (float y : ys) {
      for (float zz : {z_near, c.z() + r}) {
        const float v = k.fy * y / zz + k.cy;
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
    }
    u0 = std::max(0, static_cast<int>(std::floor(umin)));
    u1 = std::min(w - 1, static_cast<int>(std::ceil(umax)));
    v0 = std::max(0, static_cast<int>(std::floor(vmin)));
    v1 = std::min(h - 1, static_cast<int>(std::ceil(vmax)));
  }
  const int b = cfg.border_px;
  const int iu0 = std::max(u0, b), iu1 = std::min(u1, w - 1 - b);
  const int iv0 = std::max(v0, b), iv1 = std::min(v1, h - 1 - b);
  if (iu0 > iu1 || iv0 > iv1) return Unavailable("crop: workspace sphere is outside the image");
  // Border pixels inside the rectangle are counted as edge drops.
  s.visited = static_cast<std::uint32_t>((u1 - u0 + 1) * (v1 - v0 + 1));
  s.edge = s.visited - static_cast<std::uint32_t>((iu1 - iu0 + 1) * (iv1 - iv0 + 1));

  const float inv_scale = 1.0f / depth_scale;
  const float raw_min = cfg.min_z * depth_scale, raw_max = cfg.max_z * depth_scale;
  const float r2 = r * r;
  const float ifx = 1.0f / k.fx, ify = 1.0f / k.fy;
  // Per row, only the pixels whose viewing ray meets the sphere: with d = (x, y_n, 1) and
  // K = |c|² − r² > 0 (camera outside the sphere) the ray meets it iff (d·c)² >= |d|² K, a
  // quadratic A x² + B x + C >= 0 in x = (u − cx)/fx. It skips ~3/4 of the bounding rectangle.
  const float K = c.squaredNorm() - r2;
  for (int v = iv0; v <= iv1; ++v) {
    const std::uint16_t* row = depth.data() + static_cast<std::size_t>(v) * w;
    int ua = iu0, ub = iu1;
    const float yn = (static_cast<float>(v) - k.cy) * ify;
    const float A = c.x() * c.x() - K;
    if (K > 0.0f && A < 0.0f) {
      const float e = yn * c.y() + c.z();
      const float B = 2.0f * c.x() * e;
      const float C = e * e - (yn * yn + 1.0f) * K;
      const float disc = B * B - 4.0f * A * C;
      if (disc < 0.0f) {
        s.outside += static_cast<std::uint32_t>(iu1 - iu0 + 1);
        continue;
      }
      const float sq = std::sqrt(disc);
      const float x0 = (-B + sq) / (2.0f * A), x1 = (-B - sq) / (2.0f * A);  // A < 0: x0 <= x1
      ua = std::max(iu0, static_cast<int>(std::floor(x0 * k.fx + k.cx)) - 1);
      ub = std::min(iu1, static_cast<int>(std::ceil(x1 * k.fx + k.cx)) + 1);
      if (ua > ub) {
        s.outside += static_cast<std::uint32_t>(iu1 - iu0 + 1);
        continue;
      }
      s.outside += static_cast<std::uint32_t>((ua - iu0) + (iu1 - ub));
    }
    for (int u = ua; u <= ub; ++u) {
      const float raw = row[u];
      if (raw <= 0.0f || raw < raw_min || raw > raw_max) {
        ++s.no_reading;
        continue;
      }
      const float z = raw * inv_scale;
      const Eigen::Vector3f p((static_cast<float>(u) - k.cx) * z * ifx,
                              (static_cast<float>(v) - k.cy) * z * ify, z);
      if ((p - c).squaredNorm() > r2) {
        ++s.outside;
        continue;
      }
      if (cut != nullptr && cut->plane.normal.dot(p) + cut->plane.d <= cut->offset) {
        ++s.below_plane;
        continue;
      }
      // Shadow rim and veil test over the 8-neighbourhood (all inside the image: border >= 1
      // is not required because the loops stay one pixel inside when border_px == 0).
      const float jump_raw = std::max(cfg.veil_abs, cfg.veil_rel * z) * depth_scale;
      bool edge = false;
      for (int dv = -1; dv <= 1 && !edge; ++dv) {
        const int vv = v + dv;
        if (vv < 0 || vv >= h) continue;
        const std::uint16_t* nrow = depth.data() + static_cast<std::size_t>(vv) * w;
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du;
          if (uu < 0 || uu >= w || (du == 0 && dv == 0)) continue;
          const float nraw = nrow[uu];
          if (nraw <= 0.0f || std::fabs(nraw - raw) > jump_raw) {
            edge = true;
            break;
          }
        }
      }
      if (edge) {
        ++s.edge;
        continue;
      }
      Point pt;
      pt.p = p;
      if (!rgb.empty()) {
        const std::size_t i = 3 * (static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u));
        pt.r = rgb[i];
        pt.g = rgb[i + 1];
        pt.b = rgb[i + 2];
      }
      pt.valid = 1;
      ++s.kept;
      if (!out.push_back(pt)) ++s.dropped;
    }
  }
  if (stats != nullptr) *stats = s;
  if (s.dropped > 0) {
    return ResourceExhausted("crop: %u points did not fit (capacity %zu)", s.dropped, out.capacity());
  }
  return Status::Ok();
}


struct Scene {
  int w, h;
  std::vector<std::uint16_t> depth;
  std::vector<std::uint8_t> rgb;
};

// Random depth: a tilted plane and a sphere-ish bump with noise, dropouts, steps (veils) and
// readings outside [min_z, max_z].
Scene RandomScene(std::mt19937& rng, int w, int h, float scale) {
  Scene sc{w, h, std::vector<std::uint16_t>(static_cast<std::size_t>(w) * h), {}};
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  const float base = 0.5f + 1.5f * uni(rng), tilt_u = 0.004f * (uni(rng) - 0.5f), tilt_v = 0.004f * (uni(rng) - 0.5f);
  const float bu = uni(rng) * w, bv = uni(rng) * h, br = 5.0f + 20.0f * uni(rng);
  const float drop = 0.05f * uni(rng), noise = 0.004f * uni(rng);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      float z = base + tilt_u * u + tilt_v * v;
      const float du = u - bu, dv = v - bv;
      if (du * du + dv * dv < br * br) z -= 0.05f + 0.1f * uni(rng) * (uni(rng) < 0.05f);
      z += noise * (uni(rng) - 0.5f);
      if (uni(rng) < 0.01f) z = 0.1f;   // nearer than min_z
      if (uni(rng) < 0.005f) z = 9.0f;  // beyond max_z
      long raw = std::lround(z * scale);
      if (uni(rng) < drop) raw = 0;
      sc.depth[static_cast<std::size_t>(v) * w + u] = static_cast<std::uint16_t>(std::clamp(raw, 0L, 65535L));
    }
  }
  if (uni(rng) < 0.5f) {
    sc.rgb.resize(sc.depth.size() * 3);
    for (auto& c : sc.rgb) c = static_cast<std::uint8_t>(rng());
  }
  return sc;
}

TEST_CASE("crop equals the reference crop bit for bit (random scenes, borders, cut planes, capacity)") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  std::vector<Point> a_buf(70000), b_buf(70000);
  int compared = 0, kept_total = 0, edge_total = 0, below_total = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 3 + static_cast<int>(rng() % 300), h = 3 + static_cast<int>(rng() % 200);
    const float scale = (trial % 3 == 0) ? 10000.0f : 1000.0f;
    const Scene sc = RandomScene(rng, w, h, scale);
    Intrinsics k;
    k.width = static_cast<std::uint16_t>(w);
    k.height = static_cast<std::uint16_t>(h);
    k.fx = k.fy = 0.8f * w + 50.0f * uni(rng);
    k.cx = 0.5f * (w - 1) + 3.0f * (uni(rng) - 0.5f);
    k.cy = 0.5f * (h - 1) + 3.0f * (uni(rng) - 0.5f);
    CropConfig cfg;
    cfg.border_px = static_cast<int>(rng() % 4 == 0 ? 0 : rng() % 10);
    cfg.veil_abs = 0.002f + 0.02f * uni(rng);
    cfg.veil_rel = 0.03f * uni(rng);
    cfg.min_z = 0.2f + 0.3f * uni(rng);
    cfg.max_z = cfg.min_z + 0.5f + 4.0f * uni(rng);
    Workspace ws;
    const float zc = 0.3f + 2.0f * uni(rng);
    ws.centre = Eigen::Vector3f(0.3f * (uni(rng) - 0.5f) * zc, 0.3f * (uni(rng) - 0.5f) * zc, zc);
    ws.radius = (trial % 7 == 0) ? 0.5f + zc : 0.05f + 0.8f * uni(rng);  // sometimes around the camera
    CutPlane cut;
    cut.plane.normal = Eigen::Vector3f(uni(rng) - 0.5f, uni(rng) - 0.5f, -1.0f).normalized();
    cut.plane.d = zc * (0.8f + 0.4f * uni(rng));
    cut.offset = 0.01f * uni(rng);
    const CutPlane* cp = (trial % 2 == 0) ? &cut : nullptr;
    const std::size_t cap = (trial % 11 == 0) ? rng() % 200 : a_buf.size();
    SpanVector<Point> a, b;
    a.bind(std::span(a_buf).first(cap));
    b.bind(std::span(b_buf).first(cap));
    CropStats sa, sb;
    const Status ra = ExtractHandCrop(sc.depth, sc.rgb, k, scale, ws, cfg, a, &sa, cp);
    const Status rb = ReferenceCrop(sc.depth, sc.rgb, k, scale, ws, cfg, b, &sb, cp);
    CAPTURE(trial);
    REQUIRE(ra.code() == rb.code());
    CHECK(sa.visited == sb.visited);
    CHECK(sa.no_reading == sb.no_reading);
    CHECK(sa.outside == sb.outside);
    CHECK(sa.edge == sb.edge);
    CHECK(sa.below_plane == sb.below_plane);
    CHECK(sa.kept == sb.kept);
    CHECK(sa.dropped == sb.dropped);
    REQUIRE(a.size() == b.size());
    CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(Point)) == 0);
    ++compared;
    kept_total += static_cast<int>(sb.kept);
    edge_total += static_cast<int>(sb.edge);
    below_total += static_cast<int>(sb.below_plane);
  }
  // The scenes exercise every branch.
  CHECK(compared == 300);
  CHECK(kept_total > 100000);
  CHECK(edge_total > 10000);
  CHECK(below_total > 1000);
}

TEST_CASE("crop allocates nothing") {
  const Intrinsics k = Small();
  std::vector<std::uint16_t> depth = WallWithBlock();
  Workspace ws;
  ws.centre = Eigen::Vector3f(0, 0, 0.95f);
  ws.radius = 0.2f;
  FixedVector<Point, kW * kH> out;
  alloc::Scope scope;
  for (int i = 0; i < 10; ++i) REQUIRE(ExtractHandCrop(depth, {}, k, 1000.0f, ws, {}, out).ok());
  CHECK(scope.allocations() == 0);
}

}  // namespace
}  // namespace gw
