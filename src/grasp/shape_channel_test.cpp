// ShapeChannel against a direct computation of its definition (shape_channel.h), and the
// calibration windows' properties.
#include "grasp/shape_channel.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

ShapeFeatures Features(float bend, float twist, float thickness) {
  ShapeFeatures f;
  f.values = {bend, twist, thickness};
  return f;
}

TEST_CASE("calibration windows: R - w + 1 consecutive, then distinct draws; w = 1: the R frames") {
  for (int w : {1, 3, 5}) {
    const int r = 20;
    CalibrationWindows win(r, w);
    CHECK(win.count() == (w == 1 ? r : kCalibrationWindows));
    int order[kMaxReferenceFrames];
    int t = 0;
    while (win.Next(order)) {
      std::set<int> seen(order, order + w);
      CHECK(seen.size() == static_cast<std::size_t>(w));  // distinct
      CHECK(*seen.begin() >= 0);
      CHECK(*seen.rbegin() < r);
      if (t < r - w + 1) {
        for (int i = 0; i < w; ++i) CHECK(order[i] == t + i);
      }
      ++t;
    }
    CHECK(t == win.count());
    CHECK_FALSE(win.Next(order));
  }
  // Deterministic: two walks give the same windows.
  CalibrationWindows a(20, 3), b(20, 3);
  int oa[kMaxReferenceFrames], ob[kMaxReferenceFrames];
  while (a.Next(oa)) {
    REQUIRE(b.Next(ob));
    for (int i = 0; i < 3; ++i) CHECK(oa[i] == ob[i]);
  }
}

TEST_CASE("w = 1: reference = mean, sigma = RMS of the leave-one-out differences, z = |x - ref| / sigma") {
  const int r = 6;
  ShapeChannel ch;
  ShapeChannelConfig cfg;
  cfg.reference_frames = r;
  cfg.smoothing = 1;
  cfg.sigma_k = 3.0f;
  cfg.min_sigma = {0.0f, 0.0f, 0.0f};
  cfg.use = {true, false, true};
  ch.Configure(cfg);
  const std::vector<float> thick = {0.0100f, 0.0102f, 0.0098f, 0.0101f, 0.0099f, 0.0100f};
  const std::vector<float> bend = {0.50f, 0.52f, 0.47f, 0.51f, 0.49f, 0.51f};
  for (int i = 0; i < r; ++i) {
    const ShapeFeatures f = Features(bend[i], 0.0f, thick[i]);
    ch.Push(&f);
    ch.StoreCalibration(i, &f);
  }
  ch.Calibrate();
  REQUIRE(ch.calibrated());
  // The definition, in double.
  auto truth = [&](const std::vector<float>& x, double& mean, double& sigma) {
    mean = std::accumulate(x.begin(), x.end(), 0.0) / r;
    double s2 = 0.0;
    for (int i = 0; i < r; ++i) {
      const double others = (mean * r - x[i]) / (r - 1);
      s2 += (x[i] - others) * (x[i] - others);
    }
    sigma = std::sqrt(s2 / r);
  };
  double mt, st, mb, sb;
  truth(thick, mt, st);
  truth(bend, mb, sb);
  CHECK(ch.reference()[2] == doctest::Approx(mt).epsilon(1e-6));
  CHECK(ch.sigma()[2] == doctest::Approx(st).epsilon(1e-5));
  CHECK(ch.reference()[0] == doctest::Approx(mb).epsilon(1e-6));
  CHECK(ch.sigma()[0] == doctest::Approx(sb).epsilon(1e-5));
  // A detection frame: the level is the larger of the used features' z; twist is not used.
  const ShapeFeatures now = Features(0.53f, 100.0f, 0.0104f);
  ch.Push(&now);
  const ShapeReading rd = ch.Read(&now);
  const double z = std::max(std::fabs(0.53 - mb) / sb, std::fabs(0.0104 - mt) / st);
  CHECK(rd.valid);
  CHECK(rd.level == doctest::Approx(z).epsilon(1e-4));
  CHECK(rd.threshold == 3.0f);
  CHECK(rd.pulse == (z > 3.0));
  CHECK_FALSE(ch.Read(nullptr).valid);  // no features this frame: no reading
}

TEST_CASE("the sigma floor, the median window, a missing calibration frame, tracking") {
  ShapeChannelConfig cfg;
  cfg.reference_frames = 8;
  cfg.smoothing = 3;
  cfg.min_sigma = {0.0f, 0.0f, 0.001f};
  ShapeChannel ch;
  ch.Configure(cfg);
  const ShapeFeatures flat = Features(0.0f, 0.0f, 0.01f);
  for (int i = 0; i < 8; ++i) {
    ch.Push(&flat);
    ch.StoreCalibration(i, &flat);
  }
  ch.Calibrate();
  REQUIRE(ch.calibrated());
  CHECK(ch.sigma()[2] == 0.001f);  // no noise at all: the floor
  // One outlier in the window of three is the median's to reject.
  const ShapeFeatures spike = Features(0.0f, 0.0f, 0.05f);
  ch.Push(&spike);
  CHECK(ch.Read(&spike).level == doctest::Approx(0.0f));
  ch.Push(&flat);
  ch.Push(&spike);
  ch.Push(&spike);  // two of three: the median moved by 0.04 = 40 σ
  CHECK(ch.Read(&spike).level == doctest::Approx(40.0f).epsilon(1e-3));
  // Tracking replaces a reference frame and re-averages.
  ch.Track(0, &spike);
  CHECK(ch.reference()[2] == doctest::Approx((7 * 0.01 + 0.05) / 8).epsilon(1e-6));

  // A calibration frame without features: the channel never calibrates.
  ShapeChannel gap;
  gap.Configure(cfg);
  for (int i = 0; i < 8; ++i) gap.StoreCalibration(i, i == 3 ? nullptr : &flat);
  gap.Calibrate();
  CHECK_FALSE(gap.calibrated());
  CHECK_FALSE(gap.Read(&flat).valid);
}

TEST_CASE("steady-state frames allocate nothing") {
  ShapeChannel ch;
  ch.Configure(ShapeChannelConfig{});
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.01f, 0.0001f);
  gw::alloc::Scope scope;
  for (int i = 0; i < 20; ++i) {
    const ShapeFeatures f = Features(0.0f, 0.0f, n(rng));
    ch.Push(&f);
    ch.StoreCalibration(i, &f);
  }
  ch.Calibrate();
  for (int i = 0; i < 50; ++i) {
    const ShapeFeatures f = Features(0.0f, 0.0f, n(rng));
    ch.Push(&f);
    (void)ch.Read(&f);
    ch.Track(i % 20, &f);
  }
  CHECK(scope.allocations() == 0);
  CHECK(ch.calibrated());
}

}  // namespace
}  // namespace gw
