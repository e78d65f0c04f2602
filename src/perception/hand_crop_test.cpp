#include "perception/hand_crop.h"

#include <doctest/doctest.h>

#include <cmath>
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
