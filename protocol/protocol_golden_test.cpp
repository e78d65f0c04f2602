// protocol_golden: encodes frames of every kind with known values through the project's codecs
// and prints, per frame, one JSON object on a line:
//   {"candump": "<candump -l line>", "input": {...}, "decoded": {...}}
// "input" holds the values given to the encoder and "decoded" what the project's decoder read
// back, both per DBC signal name in the DBC's units. dbc_crosscheck_test.py decodes the candump
// lines with canmatrix using graspwatch.dbc and compares. A test tool (hence *_test.cpp): it may
// use std::string and stdio. (Written without drivers/: protocol/ is configured first.)
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "protocol/allegro_frames.h"
#include "protocol/arm_pose_frames.h"
#include "protocol/event_frame.h"
#include "protocol/joint_frames.h"
#include "protocol/measurement_frame.h"
#include "protocol/status_frame.h"

namespace {

using namespace gw::can;
using gw::can::WireEventKind;
using gw::can::WireEvent;
using Fields = std::vector<std::pair<std::string, double>>;

constexpr double kPi = 3.14159265358979323846;
int g_failures = 0;
unsigned g_usec = 0;

std::string Json(const Fields& f) {
  std::string o = "{";
  char buf[96];
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%s\"%s\": %.17g", i ? ", " : "", f[i].first.c_str(), f[i].second);
    o += buf;
  }
  return o + "}";
}

void Emit(const CanFrame& f, const Fields& input, const Fields& decoded) {
  // candump -l: "(sec.usec) iface ID#DATA", standard ids as 3 hex digits.
  char line[96];
  int n = std::snprintf(line, sizeof(line), "(1700000000.%06u) can0 %03X#", g_usec, static_cast<unsigned>(f.id));
  g_usec += 1000;
  for (int i = 0; i < f.len; ++i) n += std::snprintf(line + n, sizeof(line) - static_cast<std::size_t>(n), "%02X", f.data[i]);
  std::printf("{\"candump\": \"%s\", \"input\": %s, \"decoded\": %s}\n", line, Json(input).c_str(),
              Json(decoded).c_str());
}

bool Ok(const gw::Status& s, const char* what) {
  if (s.ok()) return true;
  std::fprintf(stderr, "protocol_golden: %s: %s\n", what, s.message());
  ++g_failures;
  return false;
}

void Events() {
  struct In { WireEventKind kind; float d, io; std::uint32_t frame; };
  const In ins[] = {{WireEventKind::kContactLost, 0.5f, 0.25f, 0x123456}, {WireEventKind::kDeformed, 0.0f, 1.0f, 0},
                    {WireEventKind::kObjectFell, 0.12345f, 0.0061f, 0xFFFFFF}, {WireEventKind::kTrackingLost, 1.0f, 0.0f, 77},
                    {WireEventKind::kCalibrationDrift, 0.0f, 0.0f, 78}};
  E2eSender tx;
  E2eReceiver rx;
  for (const In& in : ins) {
    WireEvent e;
    e.kind = in.kind;
    e.deformation_level = in.d;
    e.intersection_level = in.io;
    e.frame = in.frame;
    CanFrame f;
    const std::uint8_t counter = tx.Next();
    if (!Ok(EncodeEvent(e, counter, 0x040, f), "encode event")) continue;
    EventMessage m;
    if (!Ok(DecodeEvent(f, 0x040, rx, m), "decode event")) continue;
    Emit(f,
         {{"EventCounter", counter}, {"EventKind", static_cast<double>(in.kind)}, {"EventDeformationLevel", in.d},
          {"EventIntersectionLevel", in.io}, {"EventFrameIndex", in.frame}},
         {{"EventCrc", f.data[0]}, {"EventCounter", m.e2e.counter}, {"EventKind", static_cast<double>(m.event.kind)},
          {"EventDeformationLevel", m.event.deformation_level}, {"EventIntersectionLevel", m.event.intersection_level},
          {"EventFrameIndex", m.event.frame}});
  }
}

void Statuses() {
  E2eSender tx;
  E2eReceiver rx;
  for (unsigned k = 0; k < 5; ++k) {
    StatusMessage s;
    s.state = static_cast<ModuleState>(k);
    s.fps = 29.97f + static_cast<float>(k) * 3.3f;
    s.errors = static_cast<std::uint8_t>((k * 5u) & kErrorMask);
    s.uptime_s = 3600u * k + 17u;
    CanFrame f;
    const std::uint8_t counter = tx.Next();
    if (!Ok(EncodeStatus(s, counter, 0x041, f), "encode status")) continue;
    StatusMessage m;
    if (!Ok(DecodeStatus(f, 0x041, rx, m), "decode status")) continue;
    auto bits = [](std::uint8_t e) {
      return Fields{{"StatusErrSensorStalled", (e & kErrorSensorStalled) ? 1 : 0}, {"StatusErrJointsStale", (e & kErrorJointsStale) ? 1 : 0},
                    {"StatusErrCan", (e & kErrorCan) ? 1 : 0}, {"StatusErrOverload", (e & kErrorOverload) ? 1 : 0},
                    {"StatusErrCalibrationDrift", (e & kErrorCalibrationDrift) ? 1 : 0}};
    };
    Fields in = {{"StatusCounter", counter}, {"StatusState", k}, {"StatusFps", s.fps}, {"StatusUptime", s.uptime_s}};
    Fields out = {{"StatusCrc", f.data[0]}, {"StatusCounter", m.e2e.counter}, {"StatusState", static_cast<double>(m.state)},
                  {"StatusFps", m.fps}, {"StatusReserved", 0}, {"StatusUptime", m.uptime_s}};
    for (auto& b : bits(s.errors)) in.push_back(b);
    for (auto& b : bits(m.errors)) out.push_back(b);
    Emit(f, in, out);
  }
}

void Measurements() {
  struct In { gw::can::WireFsmState fsm; float d; bool found; double h, o, i; };  // volumes in cm^3
  const In ins[] = {{gw::can::WireFsmState::kDeformed, 0.2f, true, 1000, 65, 1.5},
                    {gw::can::WireFsmState::kUndeformed, 0.0f, false, 1000, 0, 0},
                    {gw::can::WireFsmState::kOnHold, 0.996f, true, 4095.5, 123.37, 0.13}};
  E2eSender tx;
  E2eReceiver rx;
  for (const In& in : ins) {
    MeasurementMessage msg;
    msg.fsm = in.fsm;
    msg.deformation_level = in.d;
    msg.object_found = in.found;
    msg.hand_volume = in.h * 1e-6;
    msg.object_volume = in.o * 1e-6;
    msg.intersection_volume = in.i * 1e-6;
    CanFrame f;
    const std::uint8_t counter = tx.Next();
    if (!Ok(EncodeMeasurement(msg, counter, 0x400, f), "encode measurement")) continue;
    MeasurementMessage m;
    if (!Ok(DecodeMeasurement(f, 0x400, rx, m), "decode measurement")) continue;
    // "not available" is raw 16383, i.e. 4095.75 cm^3 in the DBC's physical units.
    const double na = kVolumeNotAvailable * 0.25;
    Emit(f,
         {{"MeasCounter", counter}, {"MeasFsmState", static_cast<double>(in.fsm)}, {"MeasDeformationLevel", in.d},
          {"MeasHandVolume", in.h}, {"MeasObjectVolume", in.found ? in.o : na}, {"MeasIntersectionVolume", in.found ? in.i : na}},
         {{"MeasCrc", f.data[0]}, {"MeasCounter", m.e2e.counter}, {"MeasFsmState", static_cast<double>(m.fsm)},
          {"MeasDeformationLevel", m.deformation_level}, {"MeasHandVolume", m.hand_volume * 1e6},
          {"MeasObjectVolume", m.object_found ? m.object_volume * 1e6 : na},
          {"MeasIntersectionVolume", m.object_found ? m.intersection_volume * 1e6 : na}});
  }
}

void Joints() {
  std::vector<float> q(22);  // a 22-joint hand: 8 frames, the last carrying one joint
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = static_cast<float>(std::sin(0.7 * j) * 3.0);
  q[0] = 3.2767f;
  q[1] = -3.2767f;
  CanFrame frames[kMaxJointFrames];
  const gw::Result<std::size_t> n = EncodeJointSample(q, 200, 0x048, frames);
  if (!Ok(n.ok() ? gw::Status::Ok() : n.status(), "encode joints")) return;
  for (std::size_t i = 0; i < *n; ++i) {
    JointFrame jf;
    if (!Ok(DecodeJointFrame(frames[i], 0x048, jf), "decode joints")) continue;
    Fields in = {{"JointsSampleCounter", 200}, {"JointsFrameIndex", i}, {"JointsLastFrameIndex", *n - 1}};
    Fields out = {{"JointsSampleCounter", jf.counter}, {"JointsFrameIndex", jf.frame_index}, {"JointsLastFrameIndex", jf.last_frame}};
    for (int s = 0; s < kJointsPerFrame; ++s) {
      const std::size_t j = i * kJointsPerFrame + static_cast<std::size_t>(s);
      const std::string name = "JointsSlot" + std::to_string(s);
      in.push_back({name, j < q.size() ? q[j] : kJointNotPresent * kJointUnit});
      out.push_back({name, s < jf.present ? jf.joints[s] : kJointNotPresent * kJointUnit});
    }
    Emit(frames[i], in, out);
  }
}

void ArmPoses() {
  ArmPose p;
  p.counter = 42;
  p.position[0] = 0.5;
  p.position[1] = -0.25;
  p.position[2] = 1.2345;
  const double w = 0.8;  // a rotation of 2 acos(0.8) about (1, 1, -1) / sqrt(3)
  const double s = std::sqrt((1.0 - w * w) / 3.0);
  p.orientation[0] = w;
  p.orientation[1] = s;
  p.orientation[2] = s;
  p.orientation[3] = -s;
  CanFrame pf;
  CanFrame of;
  if (!Ok(EncodeArmPose(p, 0x04C, 0x04D, pf, of), "encode arm pose")) return;
  ArmPose a;
  ArmPose b;
  if (!Ok(DecodeArmPosePosition(pf, 0x04C, a), "decode arm position")) return;
  if (!Ok(DecodeArmPoseOrientation(of, 0x04D, b), "decode arm orientation")) return;
  Emit(pf, {{"ArmPosCounter", 42}, {"ArmPosX", p.position[0]}, {"ArmPosY", p.position[1]}, {"ArmPosZ", p.position[2]}},
       {{"ArmPosCounter", a.counter}, {"ArmPosX", a.position[0]}, {"ArmPosY", a.position[1]}, {"ArmPosZ", a.position[2]},
        {"ArmPosReserved", 0}});
  // The decoder returns the quaternion renormalized: within one count of the raw value.
  Emit(of, {{"ArmOriCounter", 42}, {"ArmOriQw", w}, {"ArmOriQx", s}, {"ArmOriQy", s}, {"ArmOriQz", -s}},
       {{"ArmOriCounter", b.counter}, {"ArmOriQw", b.orientation[0]}, {"ArmOriQx", b.orientation[1]}, {"ArmOriQy", b.orientation[2]},
        {"ArmOriQz", b.orientation[3]}});
}

void Allegro() {
  for (std::uint8_t finger = 0; finger < 4; ++finger) {
    AllegroFingerPose p;
    p.finger = finger;
    for (int k = 0; k < 4; ++k) p.joints[k] = static_cast<float>(-1.2 + 0.37 * (4 * finger + k) * 0.5);
    if (finger == 3) p.joints[3] = static_cast<float>(166.6 * kPi / 180.0);
    CanFrame f;
    if (!Ok(EncodeAllegroFingerPose(p, 0, f), "encode allegro")) continue;
    AllegroFingerPose d;
    if (!Ok(DecodeAllegroFingerPose(f, 0, d), "decode allegro")) continue;
    Fields in;
    Fields out;
    for (int k = 0; k < 4; ++k) {
      const std::string name = "Joint" + std::to_string(d.first_joint() + k);
      in.push_back({name, p.joints[k] * 180.0 / kPi});
      out.push_back({name, d.joints[k] * 180.0 / kPi});
    }
    Emit(f, in, out);
  }
}

}  // namespace

int main() {
  Events();
  Statuses();
  Measurements();
  Joints();
  ArmPoses();
  Allegro();
  return g_failures == 0 ? 0 : 1;
}
