#include "grasp/grasp_cycle.h"

#include <doctest/doctest.h>

#include <array>
#include <string>

namespace gw {
namespace {

constexpr float kStart = 0.060f;                     // m, the aperture when the grasp starts
constexpr float kOpen = kStart + kRearmOpening + 0.001f;  // opened beyond the start
constexpr float kAjar = kStart + kRearmOpening - 0.001f;  // not quite

TEST_CASE("a grasp ends after rearm_frames frames with the hand open and off the object, not before") {
  GraspCycle c;
  REQUIRE(c.Configure(5).ok());
  // Before the start (no latch, no contact) nothing ends, however open the hand.
  for (int i = 0; i < 50; ++i) CHECK_FALSE(c.Update(false, false, 0.2f));
  CHECK(c.start_aperture() < 0.0f);
  // The start: its aperture is remembered; held, the fingers press in (a smaller aperture).
  CHECK_FALSE(c.Update(true, true, kStart));
  CHECK(c.start_aperture() == kStart);
  for (int i = 0; i < 50; ++i) CHECK_FALSE(c.Update(true, true, kStart - 0.004f));
  // Hidden by the fingers or slipped out while the hand closes: no touch, but not open.
  for (int i = 0; i < 50; ++i) CHECK_FALSE(c.Update(true, false, kStart - 0.01f));
  for (int i = 0; i < 50; ++i) CHECK_FALSE(c.Update(true, false, kAjar));
  CHECK(c.idle_frames() == 0);
  // Opened beyond the start and off the object: the 5th such frame ends the grasp.
  for (int i = 1; i < 5; ++i) {
    CHECK_FALSE(c.Update(true, false, kOpen));
    CHECK(c.idle_frames() == i);
  }
  CHECK(c.Update(true, false, kOpen));
}

TEST_CASE("a touch or a closing hand inside the run restarts it") {
  GraspCycle c;
  REQUIRE(c.Configure(3).ok());
  CHECK_FALSE(c.Update(true, true, kStart));
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK_FALSE(c.Update(true, true, kOpen));  // a fingertip back on the object
  CHECK(c.idle_frames() == 0);
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK_FALSE(c.Update(true, false, kAjar));  // closing again
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK(c.Update(true, false, kOpen));
}

TEST_CASE("rearm_frames 0 never ends a grasp; Reset forgets the start; bad counts refused") {
  GraspCycle c;
  REQUIRE(c.Configure(0).ok());
  CHECK_FALSE(c.Update(true, true, kStart));
  for (int i = 0; i < 2000; ++i) CHECK_FALSE(c.Update(true, false, 1.0f));
  REQUIRE(c.Configure(2).ok());
  CHECK(c.start_aperture() < 0.0f);
  CHECK_FALSE(c.Update(true, true, kStart));
  CHECK_FALSE(c.Update(true, false, kOpen));
  c.Reset();
  // A new start at the open aperture: opening further is needed.
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK_FALSE(c.Update(true, false, kOpen));
  CHECK_FALSE(c.Update(true, false, kOpen + kRearmOpening + 0.001f));
  CHECK(c.Update(true, false, kOpen + kRearmOpening + 0.001f));
  for (int bad : {-1, kMaxRearmFrames + 1}) {
    const Status s = c.Configure(bad);
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK(std::string(s.message()).find("evaluation.rearm_frames") != std::string::npos);
    CHECK(c.rearm_frames() == 2);  // the previous count kept
  }
}

TEST_CASE("HandAperture: the mean fingertip-palm distance") {
  const Eigen::Vector3f palm(0.1f, -0.2f, 0.7f);
  const std::array<Eigen::Vector3f, 3> tips = {palm + Eigen::Vector3f(0.03f, 0.0f, 0.04f),  // 0.05
                                               palm + Eigen::Vector3f(0.0f, 0.06f, 0.0f),   // 0.06
                                               palm + Eigen::Vector3f(0.0f, 0.0f, -0.07f)}; // 0.07
  CHECK(HandAperture(tips, palm) == doctest::Approx(0.06f).epsilon(1e-5));
  CHECK(HandAperture({}, palm) == 0.0f);
}

}  // namespace
}  // namespace gw
