// Golden CAN vectors shared by the C++ codecs and firmware_link/ (gwlink, the C99 firmware
// library): protocol/golden/can_vectors.txt.
//
// Generate() encodes a fixed set of inputs with the C++ codecs, decodes the frames back (one
// E2eReceiver per message, in file order, so the repeated-counter, counter-jump and corrupted
// frames get their outcome) and writes the file's text. The tests check that
//   1. the checked-in file is exactly what the codecs produce now (a codec change that moves a
//      bit fails here until the file is regenerated — and then firmware_link_golden fails until
//      the C side follows);
//   2. parsing the file on its own terms, every encoder directive re-encodes to the frames that
//      follow it and every frame decodes to the outcome and fields on its line.
// Regenerate (after an intended wire change):
//   cmake --build build/host --target protocol_golden_vectors_update
// which runs this binary with GW_GOLDEN_REGENERATE=1 (the first test then writes the file).
//
// File format (documented in the file's header too): '#' comments; directive lines
// '@<kind> key=value ...' give an encoder's inputs and are followed by the frames it produced;
// frame lines are '<candump -l line> <DBC message> <outcome> <Signal>=<value> ...' with
// outcome ok, lost=N (accepted after N lost frames), crc, repeated or invalid (counter 15, a
// field out of range); signal values are the C++ decoder's, in the DBC's physical units
// (%.9g), raw for the E2E *Crc / *Counter, 'none' for an absent joint slot. Rejected frames
// list only *Crc and *Counter (E2E) or nothing.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "protocol/arm_pose_frames.h"
#include "protocol/event_frame.h"
#include "protocol/joint_frames.h"
#include "protocol/measurement_frame.h"
#include "protocol/status_frame.h"

namespace gw::can {
namespace {

const char* const kPath = GW_SOURCE_DIR "/protocol/golden/can_vectors.txt";

std::string Fmt(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Fmt(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  return buf;
}

std::string G(double v) { return Fmt("%.9g", v); }

std::string Candump(const CanFrame& f, unsigned index) {
  std::string s = Fmt("(1700000000.%06u) can0 %03X#", index * 1000u, static_cast<unsigned>(f.id));
  for (int i = 0; i < f.len; ++i) s += Fmt("%02X", f.data[i]);
  return s;
}

// One receiver (or assembler state) per E2E message, shared by Describe() over a whole file.
struct Receivers {
  E2eReceiver event;
  E2eReceiver status;
  E2eReceiver measurement;
};

// The outcome of an E2E decode: the counters tell CRC from repeated-counter data loss.
std::string Outcome(const Status& s, const E2eCounters& before, const E2eCounters& after, std::uint8_t lost) {
  if (s.ok()) return lost ? Fmt("lost=%u", unsigned{lost}) : "ok";
  if (after.crc_errors != before.crc_errors) return "crc";
  if (after.repeated != before.repeated) return "repeated";
  return "invalid";
}

// The E2E signals, raw, named after the DBC message tag (EventCrc, EventCounter, ...).
std::string E2eRaw(const char* tag, const CanFrame& f) {
  return Fmt(" %sCrc=%u %sCounter=%u", tag, unsigned{f.data[0]}, tag, f.data[1] & 0x0Fu);
}

// "<MESSAGE> <outcome> <fields>" as the C++ decoders see `f` (default id plan).
std::string Describe(const CanFrame& f, Receivers& rx) {
  switch (f.id) {
    case 0x040: {
      const E2eCounters before = rx.event.counters();
      EventMessage m;
      const Status s = DecodeEvent(f, 0x040, rx.event, m);
      std::string o = "GW_EVENT " + Outcome(s, before, rx.event.counters(), m.e2e.lost_before) + E2eRaw("Event", f);
      if (!s.ok()) return o;
      return o + Fmt(" EventKind=%u EventDeformationLevel=%s EventIntersectionLevel=%s EventFrameIndex=%u", unsigned(m.event.kind),
                     G(m.event.deformation_level).c_str(), G(m.event.intersection_level).c_str(), m.event.frame);
    }
    case 0x041: {
      const E2eCounters before = rx.status.counters();
      StatusMessage m;
      const Status s = DecodeStatus(f, 0x041, rx.status, m);
      std::string o = "GW_STATUS " + Outcome(s, before, rx.status.counters(), m.e2e.lost_before) + E2eRaw("Status", f);
      if (!s.ok()) return o;
      return o + Fmt(" StatusState=%u StatusFps=%s StatusErrSensorStalled=%d StatusErrJointsStale=%d StatusErrCan=%d "
                     "StatusErrOverload=%d StatusErrCalibrationDrift=%d StatusReserved=0 StatusUptime=%u",
                     unsigned(m.state), G(m.fps).c_str(), (m.errors & kErrorSensorStalled) ? 1 : 0,
                     (m.errors & kErrorJointsStale) ? 1 : 0, (m.errors & kErrorCan) ? 1 : 0,
                     (m.errors & kErrorOverload) ? 1 : 0, (m.errors & kErrorCalibrationDrift) ? 1 : 0, m.uptime_s);
    }
    case 0x048: {
      JointFrame j;
      if (!DecodeJointFrame(f, 0x048, j).ok()) return "GW_JOINTS invalid";
      std::string o = Fmt("GW_JOINTS ok JointsSampleCounter=%u JointsFrameIndex=%u JointsLastFrameIndex=%u", unsigned{j.counter},
                          unsigned{j.frame_index}, unsigned{j.last_frame});
      for (int s = 0; s < kJointsPerFrame; ++s) o += Fmt(" JointsSlot%d=%s", s, s < j.present ? G(j.joints[s]).c_str() : "none");
      return o;
    }
    case 0x04C: {
      ArmPose p;
      if (!DecodeArmPosePosition(f, 0x04C, p).ok()) return "GW_ARM_POSE_POSITION invalid";
      return Fmt("GW_ARM_POSE_POSITION ok ArmPosCounter=%u ArmPosX=%s ArmPosY=%s ArmPosZ=%s ArmPosReserved=0", unsigned{p.counter},
                 G(p.position[0]).c_str(), G(p.position[1]).c_str(), G(p.position[2]).c_str());
    }
    case 0x04D: {
      ArmPose p;
      if (!DecodeArmPoseOrientation(f, 0x04D, p).ok()) return "GW_ARM_POSE_ORIENTATION invalid";
      return Fmt("GW_ARM_POSE_ORIENTATION ok ArmOriCounter=%u ArmOriQw=%s ArmOriQx=%s ArmOriQy=%s ArmOriQz=%s", unsigned{p.counter},
                 G(p.orientation[0]).c_str(), G(p.orientation[1]).c_str(), G(p.orientation[2]).c_str(),
                 G(p.orientation[3]).c_str());
    }
    case 0x400: {
      const E2eCounters before = rx.measurement.counters();
      MeasurementMessage m;
      const Status s = DecodeMeasurement(f, 0x400, rx.measurement, m);
      std::string o = "GW_MEASUREMENT " + Outcome(s, before, rx.measurement.counters(), m.e2e.lost_before) + E2eRaw("Meas", f);
      if (!s.ok()) return o;
      const double na = kVolumeNotAvailable * 0.25;  // raw 16383 in the DBC's cm^3
      return o + Fmt(" MeasFsmState=%u MeasDeformationLevel=%s MeasHandVolume=%s MeasObjectVolume=%s "
                     "MeasIntersectionVolume=%s",
                     unsigned(m.fsm), G(m.deformation_level).c_str(), G(m.hand_volume * 1e6).c_str(),
                     G(m.object_found ? m.object_volume * 1e6 : na).c_str(),
                     G(m.object_found ? m.intersection_volume * 1e6 : na).c_str());
    }
    default:
      return "UNKNOWN invalid";
  }
}

std::string FloatList(const float* v, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += (i ? "," : "") + G(v[i]);
  return s;
}

// ---- Encoder directives: text <-> inputs, and the frames they encode to ----------------------

struct Directive {
  std::string kind;
  std::vector<std::pair<std::string, std::string>> kv;
  std::string Get(const std::string& key) const {
    for (const auto& [k, v] : kv) {
      if (k == key) return v;
    }
    FAIL("directive @" << kind << " has no " << key);
    return "";
  }
};

Directive ParseDirective(const std::string& line) {
  Directive d;
  std::istringstream in(line.substr(1));
  in >> d.kind;
  std::string tok;
  while (in >> tok) {
    const std::size_t eq = tok.find('=');
    d.kv.emplace_back(tok.substr(0, eq), eq == std::string::npos ? "" : tok.substr(eq + 1));
  }
  return d;
}

std::vector<double> Numbers(const std::string& csv) {
  std::vector<double> v;
  std::istringstream in(csv);
  std::string t;
  while (std::getline(in, t, ',')) v.push_back(std::strtod(t.c_str(), nullptr));
  return v;
}

// The frames the C++ encoders produce for directive `d` (CHECK-fails on an encoder error).
std::vector<CanFrame> Encode(const Directive& d) {
  std::vector<CanFrame> out;
  const auto counter = static_cast<std::uint8_t>(std::stoul(d.Get("counter")));
  if (d.kind == "joints") {
    std::vector<float> q;
    for (double v : Numbers(d.Get("joints"))) q.push_back(static_cast<float>(v));
    out.resize(kMaxJointFrames);
    const Result<std::size_t> n = EncodeJointSample(q, counter, 0x048, out);
    REQUIRE(n.ok());
    out.resize(*n);
  } else if (d.kind == "arm_pose") {
    ArmPose p;
    p.counter = counter;
    const std::vector<double> pos = Numbers(d.Get("position"));
    const std::vector<double> ori = Numbers(d.Get("orientation"));
    REQUIRE(pos.size() == 3);
    REQUIRE(ori.size() == 4);
    // The firmware's inputs are floats: the text holds floats, read back exactly.
    for (int i = 0; i < 3; ++i) p.position[i] = static_cast<float>(pos[static_cast<std::size_t>(i)]);
    for (int i = 0; i < 4; ++i) p.orientation[i] = static_cast<float>(ori[static_cast<std::size_t>(i)]);
    out.resize(2);
    REQUIRE(EncodeArmPose(p, 0x04C, 0x04D, out[0], out[1]).ok());
  } else if (d.kind == "event") {
    WireEvent e;
    e.kind = static_cast<WireEventKind>(std::stoul(d.Get("kind")));
    e.deformation_level = std::strtof(d.Get("deformation").c_str(), nullptr);
    e.intersection_level = std::strtof(d.Get("intersection").c_str(), nullptr);
    e.frame = static_cast<std::uint32_t>(std::stoul(d.Get("frame")));
    out.resize(1);
    REQUIRE(EncodeEvent(e, counter, 0x040, out[0]).ok());
  } else if (d.kind == "status") {
    StatusMessage s;
    s.state = static_cast<ModuleState>(std::stoul(d.Get("state")));
    s.fps = std::strtof(d.Get("fps").c_str(), nullptr);
    s.errors = static_cast<std::uint8_t>(std::stoul(d.Get("errors")));
    s.uptime_s = static_cast<std::uint32_t>(std::stoul(d.Get("uptime")));
    out.resize(1);
    REQUIRE(EncodeStatus(s, counter, 0x041, out[0]).ok());
  } else if (d.kind == "measurement") {
    MeasurementMessage m;
    m.fsm = static_cast<WireFsmState>(std::stoul(d.Get("fsm")));
    m.deformation_level = std::strtof(d.Get("deformation").c_str(), nullptr);
    m.object_found = d.Get("found") == "1";
    m.hand_volume = std::strtod(d.Get("hand").c_str(), nullptr);
    m.object_volume = std::strtod(d.Get("object").c_str(), nullptr);
    m.intersection_volume = std::strtod(d.Get("intersection").c_str(), nullptr);
    out.resize(1);
    REQUIRE(EncodeMeasurement(m, counter, 0x400, out[0]).ok());
  } else {
    FAIL("unknown directive @" << d.kind);
  }
  return out;
}

// ---- The generator -------------------------------------------------------------------------

class Writer {
 public:
  void Line(const std::string& s) { text_ += s + "\n"; }
  // A directive and the frames its encoder produces.
  void Encoded(const std::string& directive) {
    Line(directive);
    for (const CanFrame& f : Encode(ParseDirective(directive))) Frame(f);
  }
  void Frame(const CanFrame& f) { Line(Candump(f, index_++) + " " + Describe(f, rx_)); }
  // The last frame written, for making corrupted copies.
  CanFrame Last(const std::string& directive) { return Encode(ParseDirective(directive)).back(); }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  Receivers rx_;
  unsigned index_ = 0;
};

std::string Generate() {
  Writer w;
  w.Line("# graspwatch golden CAN vectors (issue #4): frames the C++ codecs in protocol/ encoded, with what");
  w.Line("# they decode to. Checked by protocol_golden_vectors_test (C++ codecs) and firmware_link_golden");
  w.Line("# (gwlink, firmware_link/). Generated; do not edit. Regenerate after an intended wire change:");
  w.Line("#   cmake --build build/host --target protocol_golden_vectors_update");
  w.Line("# Lines: '@<encoder> key=value ...' = an encoder's inputs (floats as the firmware has them),");
  w.Line("# followed by the frames it produced; '<candump -l line> <DBC message> <outcome> <Signal>=<value> ...'");
  w.Line("# = one frame, decoded in file order with one E2E receiver per message. outcome: ok | lost=N");
  w.Line("# (accepted, N frames lost before it) | crc (CRC mismatch) | repeated (counter repeated) |");
  w.Line("# invalid (E2E counter 15, a field out of range). Values in DBC physical units (%.9g); the E2E");
  w.Line("# *Crc / *Counter raw; JointsSlotN=none: no joint. E2E: AUTOSAR Profile 1, counters 0..14.");
  w.Line("# Default id plan: 040 GW_EVENT, 041 GW_STATUS, 048 GW_JOINTS, 04C/04D GW_ARM_POSE_*, 400 GW_MEASUREMENT.");

  // Joints: a 22-joint hand (8 frames, the last with one joint, incl. both range limits), a
  // 4-joint sample, and a 48-joint one (16 frames) with exact half-count ties (1/32 rad is
  // 312.5 counts), sub-count and subnormal values and the counter wrapping to 0.
  {
    float q[22];
    for (int j = 0; j < 22; ++j) q[j] = static_cast<float>(std::sin(0.7 * j) * 3.0);
    q[0] = 3.2767f;
    q[1] = -3.2767f;
    w.Encoded("@joints counter=200 joints=" + FloatList(q, 22));
    const float small[4] = {0.0f, -0.0f, 1.5707964f, -1.5707964f};
    w.Encoded("@joints counter=201 joints=" + FloatList(small, 4));
    float big[48];
    for (int j = 0; j < 48; ++j) big[j] = static_cast<float>(std::cos(1.3 * j) * 2.5 + 0.01 * j - 0.2);
    big[3] = 0.03125f;
    big[4] = -0.03125f;
    big[5] = 0.00005f;
    big[6] = -0.00004999f;
    big[7] = 1e-40f;
    big[8] = std::nextafter(3.27675f, 0.0f);  // 32767.4999 counts: the largest that encodes
    big[9] = -0.09375f; // -937.5 counts, an exact tie
    w.Encoded("@joints counter=255 joints=" + FloatList(big, 48));
    const float one[1] = {-2.0f};
    w.Encoded("@joints counter=0 joints=" + FloatList(one, 1));
  }

  // Arm poses: the rotation of 2 acos(0.8) about (1, 1, -1)/sqrt(3), range limits, an
  // unnormalized quaternion (norm 1.005), axis quaternions, then pseudo-random poses (a fixed
  // LCG) so the quaternion normalization is exercised well away from chosen values.
  {
    auto pose = [&](unsigned counter, const float* p, const float* q) {
      w.Encoded(Fmt("@arm_pose counter=%u position=", counter) + FloatList(p, 3) + " orientation=" + FloatList(q, 4));
    };
    const float s = static_cast<float>(std::sqrt((1.0 - 0.64) / 3.0));
    const float p0[3] = {0.5f, -0.25f, 1.2345f};
    const float q0[4] = {0.8f, s, s, -s};
    pose(42, p0, q0);
    const float p1[3] = {-3.2768f, 3.2767f, 0.00005f};
    const float q1[4] = {1.005f, 0.0f, 0.0f, 0.0f};
    pose(43, p1, q1);
    const float p2[3] = {0.0f, -0.03125f, 0.03125f};
    const float q2[4] = {0.5f, 0.5f, 0.5f, 0.5f};
    pose(44, p2, q2);
    const float q3[4] = {0.0f, 0.0f, 0.0f, -1.0f};
    pose(45, p2, q3);
    std::uint32_t seed = 12345;
    auto uniform = [&seed] {
      seed = seed * 1664525u + 1013904223u;
      return static_cast<double>(seed >> 8) / 16777216.0 * 2.0 - 1.0;  // [-1, 1)
    };
    for (unsigned k = 0; k < 12; ++k) {
      float p[3];
      for (float& v : p) v = static_cast<float>(uniform() * 3.2);
      double r[4];
      double n = 0.0;
      for (double& v : r) {
        v = uniform();
        n += v * v;
      }
      float q[4];
      const double scale = (1.0 + 0.009 * uniform()) / std::sqrt(n);  // |q| within 1 +- 0.009
      for (int i = 0; i < 4; ++i) q[i] = static_cast<float>(r[i] * scale);
      pose(254 + k, p, q);  // counters 254, 255, 0, 1, ...
    }
  }

  // Events: counters 0..3, then counter 3 again (repeated, rejected), a copy of counter 4 with
  // one payload bit flipped (CRC mismatch, rejected), then counter 6 (accepted, 2 lost: 4, 5).
  {
    const char* ev[] = {"@event counter=0 kind=2 deformation=0.5 intersection=0.25 frame=1193046",
                        "@event counter=1 kind=1 deformation=0 intersection=1 frame=0",
                        "@event counter=2 kind=3 deformation=0.12345 intersection=0.0061 frame=16777215",
                        "@event counter=3 kind=4 deformation=1 intersection=0 frame=77"};
    for (const char* d : ev) w.Encoded(d);
    w.Encoded("@event counter=3 kind=1 deformation=0.75 intersection=0.5 frame=78");
    CanFrame bad = w.Last("@event counter=4 kind=1 deformation=0.75 intersection=0.5 frame=79");
    bad.data[5] ^= 0x10;
    w.Line("# corrupted: @event counter=4 ... frame=79 with bit 44 flipped");
    w.Frame(bad);
    w.Encoded("@event counter=6 kind=2 deformation=0.333 intersection=0.6667 frame=80");
    w.Encoded("@event counter=7 kind=5 deformation=0 intersection=0 frame=81");  // calibration drift
  }

  // Status: states 0..4 with counters 0..4, then 4 again (repeated), a frame whose CRC byte is
  // corrupted, counter 14 (9 lost), a frame with counter 15 and a correct CRC (invalid: not a
  // Profile 1 counter), counter 0 (wraps 14 -> 0, accepted).
  {
    for (unsigned k = 0; k < 5; ++k) {
      const float fps = 29.97f + static_cast<float>(k) * 3.3f;
      w.Encoded(Fmt("@status counter=%u state=%u fps=%s errors=%u uptime=%u", k, k, G(fps).c_str(), (k * 5u) & 0x0Fu,
                    3600u * k + 17u));
    }
    w.Encoded("@status counter=4 state=2 fps=30 errors=0 uptime=20000");
    CanFrame bad = w.Last("@status counter=5 state=2 fps=30 errors=0 uptime=20001");
    bad.data[0] ^= 0xFF;
    w.Line("# corrupted: @status counter=5 ... uptime=20001 with the CRC byte inverted");
    w.Frame(bad);
    w.Encoded("@status counter=14 state=2 fps=655.35 errors=15 uptime=16777215");
    CanFrame c15 = w.Last("@status counter=0 state=2 fps=30 errors=0 uptime=20002");
    c15.data[1] = static_cast<std::uint8_t>(c15.data[1] | 0x0Fu);
    c15.data[0] = E2eCrc(kDataIdStatus, c15);
    w.Line("# invalid: @status counter=0 ... uptime=20002 with the counter set to 15, CRC recomputed");
    w.Frame(c15);
    w.Encoded("@status counter=0 state=1 fps=0.01 errors=8 uptime=20000000");
    w.Encoded("@status counter=1 state=2 fps=30 errors=16 uptime=20000001");  // calibration drift
    w.Encoded("@status counter=2 state=1 fps=29.5 errors=31 uptime=20000002");  // every flag
  }

  // Measurements (not decoded by the firmware; for the C++ side and the Wireshark dissector).
  {
    w.Encoded("@measurement counter=0 fsm=2 deformation=0.2 found=1 hand=0.001 object=6.5e-05 intersection=1.5e-06");
    w.Encoded("@measurement counter=1 fsm=0 deformation=0 found=0 hand=0.001 object=0 intersection=0");
    w.Encoded("@measurement counter=2 fsm=1 deformation=0.996 found=1 hand=0.0040955 object=0.00012337 "
              "intersection=1.3e-07");
    CanFrame bad = w.Last("@measurement counter=3 fsm=0 deformation=0.5 found=1 hand=0.0005 object=0.0001 intersection=0");
    bad.data[7] ^= 0x01;
    w.Line("# corrupted: @measurement counter=3 ... with bit 56 flipped");
    w.Frame(bad);
  }
  return w.text();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) v.push_back(l);
  return v;
}

bool ParseCandump(const std::string& line, CanFrame& f, std::string& rest) {
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = line.find(' ', sp1 + 1);
  const std::size_t hash = line.find('#', sp2);
  const std::size_t end = line.find(' ', hash);
  if (sp1 == std::string::npos || sp2 == std::string::npos || hash == std::string::npos || end == std::string::npos) {
    return false;
  }
  f = CanFrame{};
  f.id = static_cast<std::uint32_t>(std::stoul(line.substr(sp2 + 1, hash - sp2 - 1), nullptr, 16));
  const std::string hex = line.substr(hash + 1, end - hash - 1);
  f.len = static_cast<std::uint8_t>(hex.size() / 2);
  for (std::size_t i = 0; i < f.len && i < 8; ++i) {
    f.data[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
  }
  rest = line.substr(end + 1);
  return true;
}

std::string ReadFile(const char* path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_CASE("golden vectors: the checked-in file is what the C++ codecs produce") {
  const std::string generated = Generate();
  if (std::getenv("GW_GOLDEN_REGENERATE") != nullptr) {
    std::ofstream(kPath) << generated;
    MESSAGE("wrote " << kPath);
  }
  const std::vector<std::string> want = Lines(generated);
  const std::vector<std::string> have = Lines(ReadFile(kPath));
  INFO("regenerate with: cmake --build <build dir> --target protocol_golden_vectors_update");
  for (std::size_t i = 0; i < want.size() && i < have.size(); ++i) {
    INFO(kPath << ":" << i + 1);
    REQUIRE(have[i] == want[i]);
  }
  CHECK(have.size() == want.size());
}

TEST_CASE("golden vectors: every directive re-encodes and every frame decodes as the file says") {
  const std::vector<std::string> lines = Lines(ReadFile(kPath));
  REQUIRE(lines.size() > 50);
  Receivers rx;
  std::vector<CanFrame> expected;  // frames the last directive still has to see
  std::size_t next = 0;
  int frames = 0;
  int directives = 0;
  int crc = 0;
  int repeated = 0;
  int lost = 0;
  int invalid = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    INFO(kPath << ":" << i + 1 << ": " << line);
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '@') {
      CHECK(next == expected.size());  // the previous directive's frames all followed it
      expected = Encode(ParseDirective(line));
      next = 0;
      ++directives;
      continue;
    }
    CanFrame f;
    std::string rest;
    REQUIRE(ParseCandump(line, f, rest));
    ++frames;
    if (next < expected.size()) {
      const CanFrame& e = expected[next++];
      CHECK(e.id == f.id);
      CHECK(e.len == f.len);
      for (int b = 0; b < 8; ++b) CHECK(e.data[b] == f.data[b]);
    }
    CHECK(Describe(f, rx) == rest);
    crc += rest.find(" crc ") != std::string::npos;
    repeated += rest.find(" repeated ") != std::string::npos;
    lost += rest.find(" lost=") != std::string::npos;
    invalid += rest.find(" invalid") != std::string::npos;
  }
  CHECK(next == expected.size());
  CHECK(directives >= 30);
  CHECK(frames >= 75);
  // The vectors exercise every E2E outcome.
  CHECK(crc >= 3);
  CHECK(repeated >= 2);
  CHECK(lost >= 2);
  CHECK(invalid >= 1);
}

}  // namespace
}  // namespace gw::can
