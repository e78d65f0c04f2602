// The candump log of tests/integration/monitor_test.sh, built from frames the protocol codecs
// encode (so the fixture cannot drift from the wire contract) plus hand-made faults: a counter
// jump, a corrupted CRC, a malformed line and a bus error frame. The test compares the checked-in
// file with what it builds; GW_UPDATE_FIXTURES=1 rewrites the file instead.
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "can/candump_line.h"
#include "protocol/allegro_frames.h"
#include "protocol/arm_pose_frames.h"
#include "protocol/can_id_plan.h"
#include "protocol/event_frame.h"
#include "protocol/joint_frames.h"
#include "protocol/measurement_frame.h"
#include "protocol/status_frame.h"

namespace gw::can {
namespace {

class LogBuilder {
 public:
  void Add(const CanFrame& f) {
    BusFrame b = BusFrame::FromClassic(f, t_us_);
    t_us_ += 3000;
    char buf[kCandumpLineMax];
    const Result<std::size_t> n = FormatCandumpLine(b, "can0", buf);
    REQUIRE(n.ok());
    text_.append(buf, *n);
  }
  void Raw(const std::string& body) {
    char ts[32];
    std::snprintf(ts, sizeof(ts), "(%010lld.%06lld) can0 ", t_us_ / 1000000, t_us_ % 1000000);
    t_us_ += 3000;
    text_ += ts + body + "\n";
  }
  const std::string& text() const { return text_; }

 private:
  long long t_us_ = 1700000000000000;
  std::string text_;
};

std::string BuildMonitorLog() {
  const CanIdPlan plan;
  LogBuilder log;
  CanFrame f;
  StatusMessage st;
  st.state = ModuleState::kSupervising;
  st.fps = 30.0f;
  st.uptime_s = 12;
  REQUIRE(EncodeStatus(st, 0, plan.status, f).ok());
  log.Add(f);
  MeasurementMessage m;
  m.fsm = WireFsmState::kUndeformed;
  m.deformation_level = 0.1f;
  m.object_found = true;
  m.hand_volume = 120.0e-6;
  m.object_volume = 80.0e-6;
  m.intersection_volume = 10.0e-6;
  REQUIRE(EncodeMeasurement(m, 0, plan.measurement, f).ok());
  log.Add(f);
  for (std::uint8_t finger = 0; finger < 4; ++finger) {
    AllegroFingerPose p;
    p.finger = finger;
    for (int k = 0; k < 4; ++k) p.joints[k] = 0.1f * static_cast<float>(finger * 4 + k);
    REQUIRE(EncodeAllegroFingerPose(p, plan.allegro_hand_id, f).ok());
    log.Add(f);
  }
  m.fsm = WireFsmState::kOnHold;
  m.deformation_level = 0.5f;
  REQUIRE(EncodeMeasurement(m, 1, plan.measurement, f).ok());
  log.Add(f);
  WireEvent e;
  e.kind = WireEventKind::kDeformed;
  e.frame = 42;
  e.deformation_level = 0.5f;
  e.intersection_level = 0.25f;
  REQUIRE(EncodeEvent(e, 0, plan.event, f).ok());
  log.Add(f);
  ArmPose pose;
  pose.counter = 5;
  pose.position[0] = 0.4;
  pose.position[1] = -0.1;
  pose.position[2] = 0.3;
  CanFrame of;
  REQUIRE(EncodeArmPose(pose, plan.arm_pose_position, plan.arm_pose_orientation, f, of).ok());
  log.Add(f);
  log.Add(of);
  const float joints[3] = {0.1f, -0.2f, 0.3f};
  CanFrame jf[1];
  REQUIRE(EncodeJointSample(joints, 7, plan.joints, jf).ok());
  log.Add(jf[0]);
  log.Raw("700#0102");  // not ours
  // -- faults from here on (monitor_test.sh: the first 12 lines are the clean log) --
  REQUIRE(EncodeMeasurement(m, 3, plan.measurement, f).ok());  // counter 1 -> 3: one frame lost
  log.Add(f);
  REQUIRE(EncodeMeasurement(m, 4, plan.measurement, f).ok());
  f.data[0] ^= 0xFF;  // CRC error
  log.Add(f);
  log.Raw("12G#00");  // malformed
  log.Raw("20000004#0010000000000000");  // error frame: controller, rx-passive
  REQUIRE(EncodeStatus(st, 1, plan.status, f).ok());
  log.Add(f);
  return log.text();
}

}  // namespace

TEST_CASE("monitor fixture: tests/integration/monitor/bus.log is what the codecs encode") {
  const std::string path = std::string(GW_SOURCE_DIR) + "/tests/integration/monitor/bus.log";
  const std::string want = BuildMonitorLog();
  const char* update = std::getenv("GW_UPDATE_FIXTURES");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(path, std::ios::binary) << want;
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream have;
  have << in.rdbuf();
  CHECK(have.str() == want);
}

}  // namespace gw::can
