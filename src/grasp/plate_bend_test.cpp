#include "grasp/plate_bend.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/alloc_counter.h"

namespace gw {
namespace {

// A 25 cm x 9 cm plate facing the camera (the origin) at 0.8 m, sampled every 2 mm: x along
// the plate, z the depth. bend(x) moves it towards the camera; a dent of `dent` m (Gaussian,
// σ 12 mm) pushes it away under `tip`. σ: Gaussian depth noise.
constexpr float kHalf = 0.125f;
constexpr float kDepth = 0.8f;

struct Plate {
  float amplitude = 0.0f;  // m: the bend A (x − x0)²/h², h = kHalf
  float x0 = 0.0f;
  float shift = 0.0f;      // m: a rigid move towards the camera
  float dent = 0.0f;
  Eigen::Vector3f tip = Eigen::Vector3f(0.0f, 0.0f, kDepth - 0.012f);
};

// The plate bent by `amplitude` (A) about its centre (x0 = 0).
Plate Bent(float amplitude) {
  Plate s;
  s.amplitude = amplitude;
  return s;
}

std::vector<Point> Render(const Plate& s, float sigma, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, 1.0f);
  std::vector<Point> pts;
  for (int i = 0; i <= 125; ++i) {
    for (int j = 0; j <= 45; ++j) {
      const float x = -kHalf + 0.002f * static_cast<float>(i), y = -0.045f + 0.002f * static_cast<float>(j);
      const float u = (x - s.x0) / kHalf;
      const float r2 = (x - s.tip.x()) * (x - s.tip.x()) + (y - s.tip.y()) * (y - s.tip.y());
      const float z = kDepth - s.amplitude * u * u - s.shift + s.dent * std::exp(-r2 / (2.0f * 0.012f * 0.012f)) +
                      sigma * noise(rng);
      Point p;
      p.p = Eigen::Vector3f(x, y, z);
      p.valid = 1;
      pts.push_back(p);
    }
  }
  return pts;
}

// The largest displacement of the plate's surface (the bend at its far end).
float FarEnd(const Plate& s) {
  const float u = (kHalf + std::fabs(s.x0)) / kHalf;
  return s.amplitude * u * u;
}

const Eigen::Vector3f kEye = Eigen::Vector3f::Zero();

// `frames` reference frames of the flat plate, then the latch.
void Calibrate(PlateBend& b, float sigma, std::mt19937& rng, int frames = 10) {
  for (int f = 0; f < frames; ++f) {
    const std::vector<Point> pts = Render(Plate{}, sigma, rng);
    b.Update(pts, {}, kEye, false);
  }
}

TEST_CASE("noise-free: the far end's bend, exactly, with the dent under the tip left out") {
  std::mt19937 rng(1);
  PlateBend b;
  Calibrate(b, 0.0f, rng, 3);
  REQUIRE(b.plate());
  CHECK(b.reference_frames() == 3);
  CHECK(b.displacement() == 0.0f);  // nothing before the latch
  CHECK(b.extent_max() - b.extent_min() == doctest::Approx(2.0f * kHalf).epsilon(1e-4));
  Plate s = Bent(0.0015f);
  s.x0 = 0.05f;
  s.dent = 0.005f;
  s.tip = Eigen::Vector3f(s.x0, 0.0f, kDepth - 0.012f);
  const std::vector<Point> pts = Render(s, 0.0f, rng);
  const std::array<Eigen::Vector3f, 1> tips = {s.tip};
  b.Update(pts, tips, kEye, true);
  CHECK(FarEnd(s) == doctest::Approx(0.00294f));
  CHECK(b.displacement() == doctest::Approx(FarEnd(s)).epsilon(1e-3));
  // Without leaving the tip's surroundings out, the 5 mm dent pulls the quadratic.
  PlateBend no_exclusion;
  Calibrate(no_exclusion, 0.0f, rng, 3);
  no_exclusion.Update(pts, {}, kEye, true);
  CHECK(std::fabs(no_exclusion.displacement() - FarEnd(s)) > 0.0002f);  // 0.27 mm
}

TEST_CASE("noisy: the bend resolved to ~0.1 mm either side of a 3 mm threshold") {
  // σ = 1 mm per point (Kinect at 0.8 m). Two bends 0.3 mm apart around 3 mm, as the
  // simulator's insole grasps (2.84 mm: pinch near the centre, 3.15 mm: off-centre).
  for (const float x0 : {0.047f, 0.056f}) {
    std::mt19937 rng(7);
    PlateBend b;
    Calibrate(b, 0.001f, rng);
    Plate s = Bent(0.0015f);
    s.x0 = x0;
    s.dent = 0.0015f;
    s.tip = Eigen::Vector3f(x0, 0.0f, kDepth - 0.012f);
    const std::array<Eigen::Vector3f, 1> tips = {s.tip};
    for (int f = 0; f < 10; ++f) {
      const std::vector<Point> pts = Render(s, 0.001f, rng);
      b.Update(pts, tips, kEye, true);
      CHECK(b.displacement() == doctest::Approx(FarEnd(s)).epsilon(0.1 / 2.84));
    }
    CHECK((b.displacement() >= PlateBendConfig{}.threshold) == (FarEnd(s) >= 0.003f));
  }
}

TEST_CASE("a flat plate after the latch reads ~0; a rigid move reads as its distance") {
  std::mt19937 rng(3);
  PlateBend b;
  Calibrate(b, 0.001f, rng);
  for (int f = 0; f < 5; ++f) b.Update(Render(Plate{}, 0.001f, rng), {}, kEye, true);
  CHECK(b.displacement() < 0.0001f);
  Plate moved;
  moved.shift = 0.002f;
  for (int f = 0; f < 3; ++f) b.Update(Render(moved, 0.001f, rng), {}, kEye, true);
  CHECK(b.displacement() == doctest::Approx(0.002f).epsilon(0.05));
}

TEST_CASE("one frame's fit does not decide: the median of 3") {
  std::mt19937 rng(5);
  PlateBend b;
  Calibrate(b, 0.0f, rng, 2);
  Plate s = Bent(0.001f);
  for (int f = 0; f < 3; ++f) b.Update(Render(s, 0.0f, rng), {}, kEye, true);
  const float steady = b.displacement();
  CHECK(steady == doctest::Approx(FarEnd(s)).epsilon(1e-3));
  Plate spike = Bent(0.01f);
  b.Update(Render(spike, 0.0f, rng), {}, kEye, true);
  CHECK(b.displacement() == doctest::Approx(steady));
  b.Update(Render(spike, 0.0f, rng), {}, kEye, true);
  CHECK(b.displacement() == doctest::Approx(FarEnd(spike)).epsilon(1e-3));  // two of three
  // A frame that cannot be fitted (every point near the tip) measures nothing.
  const std::array<Eigen::Vector3f, 1> everywhere = {Eigen::Vector3f(0.0f, 0.0f, kDepth)};
  std::vector<Point> small;
  for (int i = 0; i < 200; ++i) {
    Point p;
    p.p = Eigen::Vector3f(0.0001f * static_cast<float>(i), 0.0f, kDepth);
    p.valid = 1;
    small.push_back(p);
  }
  const float before = b.displacement();
  b.Update(small, everywhere, kEye, true);
  CHECK(b.displacement() == before);
}

TEST_CASE("not a plate: a box's three seen faces; too few points; frozen before any frame") {
  // A 6 cm cube seen from the camera: three faces, thickness/width ~0.6.
  std::vector<Point> cube;
  for (int i = 0; i <= 30; ++i) {
    for (int j = 0; j <= 30; ++j) {
      const float a = -0.03f + 0.002f * static_cast<float>(i), c = -0.03f + 0.002f * static_cast<float>(j);
      for (const Eigen::Vector3f& q : {Eigen::Vector3f(a, c, -0.03f), Eigen::Vector3f(-0.03f, a, c),
                                       Eigen::Vector3f(a, -0.03f, c)}) {
        Point p;
        p.p = q + Eigen::Vector3f(0.0f, 0.0f, kDepth);
        p.valid = 1;
        cube.push_back(p);
      }
    }
  }
  PlateBend b;
  b.Update(cube, {}, kEye, false);
  CHECK_FALSE(b.plate());
  b.Update(cube, {}, kEye, true);
  CHECK(b.displacement() == 0.0f);
  CHECK(b.reference_frames() == 0);

  std::mt19937 rng(2);
  std::vector<Point> few = Render(Plate{}, 0.0f, rng);
  few.resize(kMinPlatePoints - 1);
  PlateBend c;
  c.Update(few, {}, kEye, false);
  CHECK_FALSE(c.plate());
  for (Point& p : few) p.valid = 0;
  few.resize(kMinPlatePoints + 50, few.front());
  c.Update(few, {}, kEye, false);  // invalid points do not count
  CHECK_FALSE(c.plate());

  PlateBend late;  // the frame and reference come only from before the latch
  Plate bent = Bent(0.005f);
  late.Update(Render(bent, 0.0f, rng), {}, kEye, true);
  CHECK_FALSE(late.plate());
  CHECK(late.displacement() == 0.0f);
}

TEST_CASE("Reset forgets the frame and reference; the config's range") {
  std::mt19937 rng(4);
  PlateBend b;
  Calibrate(b, 0.0f, rng, 2);
  Plate s = Bent(0.002f);
  b.Update(Render(s, 0.0f, rng), {}, kEye, true);
  CHECK(b.displacement() > 0.001f);
  b.Reset();
  CHECK_FALSE(b.plate());
  CHECK(b.displacement() == 0.0f);
  CHECK(b.reference_frames() == 0);

  CHECK(ValidatePlateBendConfig(PlateBendConfig{}).ok());
  CHECK(ValidatePlateBendConfig(PlateBendConfig{0.0f}).ok());
  const Status bad = ValidatePlateBendConfig(PlateBendConfig{-0.001f});
  CHECK(bad.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(bad.message()).find("plate.bend") != std::string::npos);
  CHECK_FALSE(ValidatePlateBendConfig(PlateBendConfig{0.06f}).ok());
  CHECK_FALSE(ValidatePlateBendConfig(PlateBendConfig{std::nanf("")}).ok());
}

TEST_CASE("allocation-free") {
  std::mt19937 rng(6);
  Plate s = Bent(0.002f);
  const std::vector<Point> flat = Render(Plate{}, 0.001f, rng), bent = Render(s, 0.001f, rng);
  const std::array<Eigen::Vector3f, 2> tips = {Eigen::Vector3f(0.0f, 0.0f, 0.79f),
                                               Eigen::Vector3f(0.1f, 0.0f, 0.79f)};
  PlateBend b;
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  for (int f = 0; f < 5; ++f) b.Update(flat, tips, kEye, false);
  for (int f = 0; f < 5; ++f) b.Update(bent, tips, kEye, true);
  b.Reset();
  CHECK(scope.allocations() == 0);
  Eigen::internal::set_is_malloc_allowed(true);
}

}  // namespace
}  // namespace gw
