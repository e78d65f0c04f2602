#include "geometry/depth_cloud.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace {

gw::Intrinsics SmallK() {
  gw::Intrinsics k;
  k.fx = 520.0f;
  k.fy = 515.0f;
  k.cx = 7.3f;
  k.cy = 4.6f;
  k.width = 16;
  k.height = 10;
  return k;
}

}  // namespace

TEST_CASE("DepthToCloud back-projects every pixel with the pinhole model") {
  const gw::Intrinsics k = SmallK();
  const std::size_t n = std::size_t{k.width} * k.height;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> raw_dist(0, 40000);
  std::vector<std::uint16_t> depth(n);
  std::vector<std::uint8_t> rgb(3 * n);
  for (auto& d : depth) d = static_cast<std::uint16_t>(raw_dist(rng));
  depth[3] = 0;
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 7 + 1);
  std::vector<gw::Point> out(n);
  const float scale = 5000.0f, min_z = 0.5f, max_z = 6.0f;
  REQUIRE(gw::DepthToCloud(depth, rgb, k, scale, out, min_z, max_z).ok());

  int valid = 0;
  for (std::size_t v = 0; v < k.height; ++v) {
    for (std::size_t u = 0; u < k.width; ++u) {
      const std::size_t i = v * k.width + u;
      const gw::Point& p = out[i];
      const double z = depth[i] / 5000.0;
      const bool expect_valid = depth[i] != 0 && z >= min_z && z <= max_z;
      CHECK(p.valid == (expect_valid ? 1 : 0));
      CHECK(p.r == rgb[3 * i]);
      CHECK(p.g == rgb[3 * i + 1]);
      CHECK(p.b == rgb[3 * i + 2]);
      if (expect_valid) {
        ++valid;
        const double x = (u - double{k.cx}) * z / k.fx;
        const double y = (v - double{k.cy}) * z / k.fy;
        CHECK(std::abs(p.p.z() - z) <= 1e-6 * z);
        CHECK(std::abs(p.p.x() - x) <= 1e-6 * std::abs(z) + 1e-9);
        CHECK(std::abs(p.p.y() - y) <= 1e-6 * std::abs(z) + 1e-9);
      } else {
        CHECK(p.p == Eigen::Vector3f::Zero());
      }
    }
  }
  CHECK(valid > 0);
  CHECK(valid < static_cast<int>(n));  // the range cut and the 0 pixel removed some
  CHECK(out[3].valid == 0);
}

TEST_CASE("DepthToCloud hand-computed pixel and empty rgb") {
  gw::Intrinsics k;
  k.fx = 500.0f;
  k.fy = 250.0f;
  k.cx = 1.0f;
  k.cy = 0.0f;
  k.width = 3;
  k.height = 2;
  // pixel (u=2, v=1) raw 2000 at scale 1000 -> z=2, x=(2-1)*2/500=0.004, y=(1-0)*2/250=0.008
  std::vector<std::uint16_t> depth = {0, 0, 0, 0, 0, 2000};
  std::vector<gw::Point> out(6);
  out[0].r = 9;
  REQUIRE(gw::DepthToCloud(depth, {}, k, 1000.0f, out).ok());
  CHECK(out[5].valid == 1);
  CHECK(std::abs(out[5].p.x() - 0.004) < 1e-8);
  CHECK(std::abs(out[5].p.y() - 0.008) < 1e-8);
  CHECK(std::abs(out[5].p.z() - 2.0) < 1e-7);
  CHECK(out[0].valid == 0);
  CHECK(out[0].r == 0);  // no rgb -> black
  // Default max_z = 10 m: 10.001 m is cut, 10 m kept.
  depth[5] = 10001;
  REQUIRE(gw::DepthToCloud(depth, {}, k, 1000.0f, out).ok());
  CHECK(out[5].valid == 0);
  depth[5] = 10000;
  REQUIRE(gw::DepthToCloud(depth, {}, k, 1000.0f, out).ok());
  CHECK(out[5].valid == 1);
}

TEST_CASE("DepthToCloud rejects malformed arguments") {
  const gw::Intrinsics k = SmallK();
  const std::size_t n = std::size_t{k.width} * k.height;
  std::vector<std::uint16_t> depth(n, 1000);
  std::vector<std::uint8_t> rgb(3 * n);
  std::vector<gw::Point> out(n);
  auto code = [](const gw::Status& s) { return s.code(); };
  const auto kBad = gw::StatusCode::kInvalidArgument;
  CHECK(code(gw::DepthToCloud(std::span(depth).first(n - 1), rgb, k, 1000.0f, out)) == kBad);
  CHECK(code(gw::DepthToCloud(depth, std::span(rgb).first(n), k, 1000.0f, out)) == kBad);
  CHECK(code(gw::DepthToCloud(depth, rgb, k, 1000.0f, std::span(out).first(n - 1))) == kBad);
  CHECK(code(gw::DepthToCloud(depth, rgb, k, 0.0f, out)) == kBad);
  CHECK(code(gw::DepthToCloud(depth, rgb, k, -5.0f, out)) == kBad);
  CHECK(code(gw::DepthToCloud(depth, rgb, k, NAN, out)) == kBad);
  gw::Intrinsics bad = k;
  bad.fx = 0.0f;
  CHECK(code(gw::DepthToCloud(depth, rgb, bad, 1000.0f, out)) == kBad);
  bad = k;
  bad.fy = -1.0f;
  CHECK(code(gw::DepthToCloud(depth, rgb, bad, 1000.0f, out)) == kBad);
  CHECK(code(gw::DepthToCloud(depth, rgb, k, 1000.0f, out, 2.0f, 1.0f)) == kBad);
  bad = k;
  bad.width = 0;
  CHECK(code(gw::DepthToCloud({}, {}, bad, 1000.0f, {})) == kBad);
  CHECK(gw::DepthToCloud(depth, {}, k, 1000.0f, out).ok());
}

TEST_CASE("DepthToCloud steady state allocates nothing") {
  gw::Intrinsics k;  // 640x480 defaults
  const std::size_t n = std::size_t{k.width} * k.height;
  std::vector<std::uint16_t> depth(n, 1234);
  std::vector<std::uint8_t> rgb(3 * n, 5);
  std::vector<gw::Point> out(n);
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  bool ok = true;
  for (int i = 0; i < 3; ++i) ok = ok && gw::DepthToCloud(depth, rgb, k, 5000.0f, out).ok();
  const auto allocations = s.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(allocations == 0);
}
