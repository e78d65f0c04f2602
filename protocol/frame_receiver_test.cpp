#include "protocol/frame_receiver.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <vector>

#include "core/alloc_counter.h"

namespace gw::can {
namespace {

CanFrame EventFrame(std::uint8_t counter) {
  WireEvent e;
  e.kind = WireEventKind::kDeformed;
  e.deformation_level = 0.3f;
  e.frame = 10;
  CanFrame f;
  REQUIRE(EncodeEvent(e, counter, 0x040, f).ok());
  return f;
}

TEST_CASE("a mixed bus: every frame is decoded, ignored or rejected, and counted") {
  FrameReceiver rx;
  REQUIRE(rx.Configure(CanIdPlan{}, 5).ok());
  std::vector<CanFrame> bus;
  AllegroFingerPose p;
  for (std::uint8_t finger = 0; finger < 4; ++finger) {
    p.finger = finger;
    p.joints[0] = 0.1f * finger;
    CanFrame f;
    REQUIRE(EncodeAllegroFingerPose(p, 0, f).ok());
    bus.push_back(f);
  }
  std::vector<CanFrame> jf(2);
  REQUIRE(EncodeJointSample(std::vector<float>{0.1f, 0.2f, 0.3f, 0.4f, 0.5f}, 0, 0x048, jf).ok());
  bus.insert(bus.end(), jf.begin(), jf.end());
  ArmPose pose;
  pose.position[2] = 0.7;
  CanFrame pf;
  CanFrame of;
  REQUIRE(EncodeArmPose(pose, 0x04C, 0x04D, pf, of).ok());
  bus.push_back(pf);
  bus.push_back(of);
  bus.push_back(EventFrame(0));
  StatusMessage sm;
  sm.state = ModuleState::kIdle;
  CanFrame sf;
  REQUIRE(EncodeStatus(sm, 0, 0x041, sf).ok());
  bus.push_back(sf);
  CanFrame mf;
  REQUIRE(EncodeMeasurement(MeasurementMessage{}, 0, 0x400, mf).ok());
  bus.push_back(mf);
  bus.push_back(CanFrame{0x0C0, 8, false, {}});  // Allegro IMU: not ours
  bus.push_back(CanFrame{0x081, 8, false, {}});  // hand 1's index finger: not the configured hand

  int complete = 0;
  for (const CanFrame& f : bus) {
    Received r;
    REQUIRE(rx.Receive(f, r).ok());
    complete += r.complete ? 1 : 0;
  }
  CHECK(complete == 1 + 1 + 1 + 3);  // Allegro set, joint sample, arm pose, 3 out frames
  CHECK(rx.allegro_joints()[12] == doctest::Approx(0.3f).epsilon(1e-3));
  CHECK(rx.joints()[4] == doctest::Approx(0.5f));
  CHECK(rx.arm_pose().position[2] == doctest::Approx(0.7));
  CHECK(rx.counters().frames == bus.size());
  CHECK(rx.counters().accepted == bus.size());
  CHECK(rx.counters().other == 2);

  Received r;
  CanFrame bad = EventFrame(1);
  bad.data[0] ^= 1;
  CHECK(rx.Receive(bad, r).code() == StatusCode::kDataLoss);
  CHECK(rx.counters().crc_errors == 1);
  CHECK(rx.event_e2e().crc_errors == 1);
  CHECK(rx.Receive(EventFrame(0), r).code() == StatusCode::kDataLoss);  // repeated counter 0
  CHECK(rx.counters().sequence_errors == 1);
  REQUIRE(rx.Receive(EventFrame(5), r).ok());
  CHECK(r.event.e2e.lost_before == 4);
  CHECK(rx.event_e2e().lost_frames == 4);
  bad = sf;
  bad.len = 3;
  CHECK(rx.Receive(bad, r).code() == StatusCode::kInvalidArgument);
  CHECK(rx.counters().wrong_length == 1);
  REQUIRE(rx.Receive(jf[0], r).ok());
  REQUIRE(EncodeJointSample(std::vector<float>{0.1f, 0.2f, 0.3f, 0.4f, 0.5f}, 1, 0x048, jf).ok());
  CHECK(rx.Receive(jf[0], r).code() == StatusCode::kDataLoss);  // torn sample 0
  CHECK(rx.joint_counters().torn_samples == 1);
  CHECK(rx.counters().sequence_errors == 2);
  FrameReceiver unconfigured;
  CHECK(unconfigured.Receive(sf, r).code() == StatusCode::kFailedPrecondition);
  CanIdPlan clash;
  clash.measurement = 0x200;
  CHECK(unconfigured.Configure(clash, 0).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("steady-state encode and decode of every frame kind make 0 allocations") {
  FrameReceiver rx;
  REQUIRE(rx.Configure(CanIdPlan{}, 24).ok());
  E2eSender ev_tx;
  E2eSender st_tx;
  E2eSender me_tx;
  float joints[24] = {};
  CanFrame frames[16];
  Received r;
  std::uint64_t decoded = 0;
  gw::alloc::Scope scope;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 200; ++k) {
    for (int j = 0; j < 24; ++j) joints[j] = 0.001f * static_cast<float>(k + j);
    const Result<std::size_t> n = EncodeJointSample(joints, static_cast<std::uint8_t>(k), 0x048, frames);
    if (!n.ok()) break;
    for (std::size_t i = 0; i < *n; ++i) decoded += rx.Receive(frames[i], r).ok() ? 1 : 0;
    AllegroFingerPose p;
    p.finger = static_cast<std::uint8_t>(k % 4);
    CanFrame f;
    if (EncodeAllegroFingerPose(p, 0, f).ok()) decoded += rx.Receive(f, r).ok() ? 1 : 0;
    ArmPose pose;
    pose.counter = static_cast<std::uint8_t>(k);
    CanFrame g;
    if (EncodeArmPose(pose, 0x04C, 0x04D, f, g).ok()) {
      decoded += rx.Receive(f, r).ok() ? 1 : 0;
      decoded += rx.Receive(g, r).ok() ? 1 : 0;
    }
    WireEvent e;
    if (EncodeEvent(e, ev_tx.Next(), 0x040, f).ok()) decoded += rx.Receive(f, r).ok() ? 1 : 0;
    if (EncodeStatus(StatusMessage{}, st_tx.Next(), 0x041, f).ok()) decoded += rx.Receive(f, r).ok() ? 1 : 0;
    if (EncodeMeasurement(MeasurementMessage{}, me_tx.Next(), 0x400, f).ok()) decoded += rx.Receive(f, r).ok() ? 1 : 0;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(scope.allocations() == 0);
  CHECK(decoded == 200u * (8 + 1 + 2 + 3));
  CHECK(rx.joint_counters().completed == 200);
  CHECK(rx.arm_pose_counters().completed == 200);
  CHECK(rx.allegro().completed() == 50);
}

}  // namespace
}  // namespace gw::can
