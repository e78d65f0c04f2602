// BoardDriftCheck's own rules, without a run: settings refused as ValidateRunSettings refuses
// them, the period on the loop clock, nothing taken when off / not due / of the wrong size, a
// check due while the checker is busy skipped (never waited for), a frame without the board a
// reading with board_seen = false, the limits and the period as written (Apply).
#include "host/drift_check.h"

#include <doctest/doctest.h>

#include <chrono>
#include <string>
#include <vector>

#include "markerboard/board_yaml.h"

namespace gw::host {
namespace {

DriftCheckOptions Options(float hz) {
  DriftCheckOptions d;
  auto b = board::LoadBoardYaml(std::string(GW_SOURCE_DIR) + "/board/boards/sim_hand_back_4tags.yaml");
  REQUIRE(b.ok());
  d.board = *b;
  d.camera.k.width = 64;
  d.camera.k.height = 48;
  d.camera.k.fx = d.camera.k.fy = 60.0;
  d.camera.k.cx = 32.0;
  d.camera.k.cy = 24.0;
  d.settings.check_hz = hz;
  d.low_priority = false;
  return d;
}

struct Frame {
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(64 * 48 * 3, 128);
  std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(64 * 48, 800);
  SensorFrame View(std::uint32_t index) const {
    SensorFrame f;
    f.index = index;
    f.rgb = rgb;
    f.depth = depth;
    return f;
  }
};

TEST_CASE("drift check: settings and camera refused at Create") {
  DriftCheckOptions d = Options(2.0f);
  CHECK(BoardDriftCheck::Create(d).status().code() == StatusCode::kInvalidArgument);  // > 1 Hz
  d = Options(1.0f);
  d.settings.max_drift_mm = 0.0f;
  CHECK(BoardDriftCheck::Create(d).status().code() == StatusCode::kInvalidArgument);
  d = Options(1.0f);
  d.camera.k.width = 0;
  CHECK(BoardDriftCheck::Create(d).status().code() == StatusCode::kInvalidArgument);
  d = Options(0.5f);
  d.time_scale = 3.0;
  auto c = BoardDriftCheck::Create(d);
  REQUIRE(c.ok());
  CHECK((*c)->period_us() == 6'000'000);  // 2 s, played 3x slower
}

TEST_CASE("drift check: off takes nothing; due once per period; wrong size refused; busy skipped") {
  Frame fr;
  auto off = BoardDriftCheck::Create(Options(0.0f));
  REQUIRE(off.ok());
  (*off)->Offer(fr.View(0), 0);
  CHECK((*off)->stats().taken == 0);

  auto made = BoardDriftCheck::Create(Options(1.0f));
  REQUIRE(made.ok());
  BoardDriftCheck& c = **made;
  DriftReading r;
  CHECK(!c.Poll(r));
  c.Offer(fr.View(0), 0);  // the first frame is checked
  CHECK(c.stats().taken == 1);
  // Busy: the check in hand is not Poll'ed yet; the next due frame is skipped, not waited for.
  REQUIRE(c.WaitIdle(std::chrono::seconds(10)));
  c.Offer(fr.View(30), 1'000'000);
  CHECK(c.stats().taken == 1);
  CHECK(c.stats().busy == 1);
  // The finished check: a blank image shows no board.
  REQUIRE(c.Poll(r));
  CHECK(r.frame == 0);
  CHECK(!r.board_seen);
  CHECK(!r.drifted);
  CHECK(!c.Poll(r));  // once
  // Not due yet / due again.
  c.Offer(fr.View(31), 1'000'100);  // the missed check is still due: taken now
  CHECK(c.stats().taken == 2);
  REQUIRE(c.WaitIdle(std::chrono::seconds(10)));
  REQUIRE(c.Poll(r));
  CHECK(r.frame == 31);
  c.Offer(fr.View(32), 1'500'000);
  CHECK(c.stats().taken == 2);  // due at 2 s (the phase kept)
  c.Offer(fr.View(60), 2'000'000);
  CHECK(c.stats().taken == 3);
  REQUIRE(c.WaitIdle(std::chrono::seconds(10)));
  REQUIRE(c.Poll(r));
  // A frame of another size (or without colour) is not taken.
  Frame small;
  small.rgb.resize(10);
  c.Offer(small.View(90), 3'000'000);
  CHECK(c.stats().taken == 3);
  CHECK(c.stats().wrong_size == 1);
  CHECK(c.stats().checks == 3);
  CHECK(c.stats().unseen == 3);
  // Apply: off, then on again (the first frame after is checked).
  RunSettings rs;
  rs.calibration.check_hz = 0.0f;
  c.Apply(rs);
  c.Offer(fr.View(120), 4'000'000);
  CHECK(c.stats().taken == 3);
  rs.calibration.check_hz = 0.25f;
  c.Apply(rs);
  CHECK(c.period_us() == 4'000'000);
  c.Offer(fr.View(121), 4'100'000);
  CHECK(c.stats().taken == 4);
}

TEST_CASE("drift check: PoseDistance") {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(0.003, 0.004, 0.0);
  b.linear() = Eigen::AngleAxisd(2.0 * 3.14159265358979323846 / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  double mm = 0, deg = 0;
  PoseDistance(a, b, mm, deg);
  CHECK(mm == doctest::Approx(5.0));
  CHECK(deg == doctest::Approx(2.0));
}

}  // namespace
}  // namespace gw::host
