#include "grasp/finger_stall.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <array>
#include <span>

#include "core/alloc_counter.h"
#include "testing/says.h"

namespace gw {
namespace {

// A hand of `tips` fingertips: the palm at camera_T_palm, tip i at palm-frame position tip[i].
HandPose Pose(const Eigen::Isometry3f& camera_t_palm, std::span<const Eigen::Vector3f> tip) {
  HandPose p;
  p.link_poses.push_back(camera_t_palm);
  p.palm = camera_t_palm.translation();
  for (const Eigen::Vector3f& t : tip) p.fingertips.push_back(camera_t_palm * t);
  return p;
}

// Two opposed tips closing along x at `speed` m a frame until `stop_x` (thumb at -stop_x).
struct Closing {
  float speed = 0.0005f, start = 0.05f, stop = 0.03f;
  [[nodiscard]] float At(int frame) const { return std::max(stop, start - speed * static_cast<float>(frame)); }
  [[nodiscard]] int StopFrame() const {
    int k = 0;
    while (At(k) != stop) ++k;
    return k;
  }
};

std::array<Eigen::Vector3f, 2> Tips(float a, float b) {
  return {Eigen::Vector3f(a, 0.0f, 0.1f), Eigen::Vector3f(-b, 0.0f, 0.1f)};
}

TEST_CASE("finger_stall: two closing tips stop against an object S frames after they stand still") {
  FingerStall fs;
  REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
  const Closing c;
  const Eigen::Isometry3f palm = Eigen::Isometry3f::Identity();
  const int stop = c.StopFrame();  // first frame at the stop position
  for (int k = 0; k <= stop + kStallFrames + 2; ++k) {
    fs.Update(Pose(palm, Tips(c.At(k), c.At(k))), 0, true);
    // Standing still on frames stop..k: stopped once p(k) = p(k-1) = ... = p(k-S), i.e. k = stop + S.
    CHECK(fs.stopped() == (k >= stop + kStallFrames ? 2 : 0));
    CHECK_FALSE(fs.released());
  }
}

TEST_CASE("finger_stall: one of two stopped tips moving on at 0.5 mm a frame is a release, on the frame it passes release_distance") {
  FingerStall fs;
  REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
  const Closing c;
  const Eigen::Isometry3f palm = Eigen::Isometry3f::Identity();
  const int held = c.StopFrame() + kStallFrames + 5;
  int k = 0;
  for (; k <= held; ++k) fs.Update(Pose(palm, Tips(c.At(k), c.At(k))), 0, true);
  REQUIRE(fs.stopped() == 2);
  // The object slides out from under tip 0: it closes on at 0.5 mm a frame.
  int released_at = -1;
  for (int j = 1; j <= 10; ++j, ++k) {
    fs.Update(Pose(palm, Tips(c.stop - 0.0005f * static_cast<float>(j), c.stop)), 0, true);
    if (fs.released()) {
      CHECK(released_at == -1);
      released_at = j;
    }
  }
  // |p(k) - p(k-3)| = 0.5 mm after one frame, 1.0 mm after two: 0.7 mm is passed on the second.
  CHECK(released_at == 2);
  CHECK(fs.stopped() == 1);
}

TEST_CASE("finger_stall: a creep below release_distance per S frames, a hand at rest and an untouched object are no release") {
  const Eigen::Isometry3f palm = Eigen::Isometry3f::Identity();
  const Closing c;
  SUBCASE("creep") {
    FingerStall fs;
    REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
    int k = 0;
    for (; k <= c.StopFrame() + kStallFrames + 1; ++k) fs.Update(Pose(palm, Tips(c.At(k), c.At(k))), 0, true);
    REQUIRE(fs.stopped() == 2);
    // 0.2 mm a frame into a yielding object: 0.6 mm per three frames < 0.7 mm.
    for (int j = 1; j <= 40; ++j) {
      fs.Update(Pose(palm, Tips(c.stop - 0.0002f * static_cast<float>(j), c.stop)), 0, true);
      CHECK_FALSE(fs.released());
    }
    CHECK(fs.stopped() == 2);
  }
  SUBCASE("a hand at rest, latched, that starts to close") {
    FingerStall fs;
    REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
    for (int k = 0; k < 30; ++k) fs.Update(Pose(palm, Tips(c.start, c.start)), 0, true);
    CHECK(fs.stopped() == 0);  // never closed before standing still
    for (int k = 1; k < 20; ++k) {
      fs.Update(Pose(palm, Tips(c.start - 0.0005f * static_cast<float>(k), c.start - 0.0005f * static_cast<float>(k))), 0, true);
      CHECK_FALSE(fs.released());
    }
  }
  SUBCASE("fingers stopped in the air before the latch") {
    FingerStall fs;
    REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
    for (int k = 0; k <= c.StopFrame() + 10; ++k) fs.Update(Pose(palm, Tips(c.At(k), c.At(k))), 0, false);
    CHECK(fs.stopped() == 0);
    for (int j = 1; j <= 10; ++j) {
      fs.Update(Pose(palm, Tips(c.stop - 0.0005f * static_cast<float>(j), c.stop)), 0, false);
      CHECK_FALSE(fs.released());
    }
  }
  SUBCASE("off") {
    FingerStall fs;
    REQUIRE(fs.Configure(0.0f).ok());
    for (int k = 0; k <= c.StopFrame() + 10; ++k) fs.Update(Pose(palm, Tips(c.At(k), c.At(k))), 0, true);
    CHECK(fs.stopped() == 0);
  }
}

TEST_CASE("finger_stall: a tip stopped for fewer than kGripFrames frames makes no grip, so its going on is no release") {
  FingerStall fs;
  REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
  const Eigen::Isometry3f palm = Eigen::Isometry3f::Identity();
  // Tip 1 stops at 30 mm on frame 40 and stays. Tip 0 closes at 0.5 mm a frame but stands still
  // on frames 60..pause_end: stopped from frame 63 (S frames still) through pause_end + 1 (its
  // first 0.5 mm is below release_distance), kGripFrames - 1 frames, then it closes on.
  const int pause_end = 60 + kStallFrames + kGripFrames - 3;
  int most_stopped = 0;
  for (int k = 0; k < 120; ++k) {
    const float b = std::max(0.03f, 0.05f - 0.0005f * static_cast<float>(k));
    const int moving = k < 60 ? k : (k <= pause_end ? 60 : k - (pause_end - 60));
    const float a = 0.07f - 0.0005f * static_cast<float>(moving);
    fs.Update(Pose(palm, Tips(a, b)), 0, true);
    most_stopped = std::max(most_stopped, fs.stopped());
    CHECK_FALSE(fs.released());
  }
  CHECK(most_stopped == 2);  // both were stopped at once, but tip 0 too briefly for a grip
}

TEST_CASE("finger_stall: the arm moving and turning the whole hand moves no finger") {
  FingerStall fs;
  REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
  const Closing c;
  const auto palm_at = [](int k) {
    // 3 mm and 2 degrees a frame: a lift and turn far faster than release_distance.
    Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
    t.translate(Eigen::Vector3f(0.0f, -0.003f * static_cast<float>(k), 0.6f));
    t.rotate(Eigen::AngleAxisf(0.035f * static_cast<float>(k), Eigen::Vector3f(0.3f, 1.0f, 0.2f).normalized()));
    return t;
  };
  for (int k = 0; k < c.StopFrame() + 60; ++k) {
    fs.Update(Pose(palm_at(k), Tips(c.At(k), c.At(k))), 0, true);
    CHECK_FALSE(fs.released());
  }
  CHECK(fs.stopped() == 2);
}

TEST_CASE("finger_stall: it re-arms when two tips stop again; Reset forgets; no allocation") {
  FingerStall fs;
  REQUIRE(fs.Configure(kDefaultReleaseDistance).ok());
  const Closing c;
  const Eigen::Isometry3f palm = Eigen::Isometry3f::Identity();
  alloc::Scope scope;
  int releases = 0;
  float a = c.start, b = c.start;
  // Close and stop, tip 0 slips on 5 mm and stops again, then both open.
  for (int k = 0; k < 200; ++k) {
    if (k < 60) {
      a = b = c.At(k);
    } else if (k < 70) {
      a -= 0.0005f;
    } else if (k >= 120) {
      a += 0.001f;
      b += 0.001f;
    }
    fs.Update(Pose(palm, Tips(a, b)), 0, true);
    releases += fs.released() ? 1 : 0;
  }
  CHECK(releases == 2);
  CHECK(scope.allocations() == 0);
  fs.Reset();
  CHECK(fs.stopped() == 0);
  CHECK_FALSE(fs.released());
}

TEST_CASE("finger_stall: release_distance is validated by name") {
  FingerStall fs;
  CHECK(fs.Configure(0.001f).ok());
  const Status bad = fs.Configure(0.0001f);
  CHECK(bad.code() == StatusCode::kInvalidArgument);
  CHECK(testing::Says(bad, "evaluation.release_distance"));
  CHECK(fs.release_distance() == 0.001f);
  CHECK(fs.Configure(0.05f).code() == StatusCode::kInvalidArgument);
  CHECK(fs.Configure(NAN).code() == StatusCode::kInvalidArgument);
  CHECK(ValidateReleaseDistance(0.0f).ok());
}

}  // namespace
}  // namespace gw
