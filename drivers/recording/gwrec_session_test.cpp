// The .gwrec reader and writer: exact round trips, zero-copy views into the mapping, every
// semantic check on hand-built buffers (generated builder API), truncations and byte flips
// (run under ASan + UBSan), the size limit, 0 allocations per View/Read in steady state, and the
// fuzz seed corpus (tests/fuzz/corpus/gwrec) being exactly what this writer writes.
#include "recording/gwrec_session.h"
#include "recording/gwrec_checksum.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/alloc_counter.h"
#include "gwrec_generated.h"
#include "testing/says.h"

namespace {

using ::gw::testing::Says;

namespace fs = std::filesystem;
namespace fb = gw::gwrec;
using gw::StatusCode;
using gw::rec::CanRecord;
using gw::rec::FrameView;
using gw::rec::SessionFrame;
using gw::rec::SessionInfo;

// A byte buffer that starts on an 8-byte boundary, as the reader requires.
class Bytes {
 public:
  Bytes() = default;
  Bytes(const std::uint8_t* p, std::size_t n) : words_((n + 7) / 8 + 1), size_(n) {
    if (n != 0) std::memcpy(words_.data(), p, n);
  }
  explicit Bytes(const std::string& s)
      : Bytes(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()) {}
  std::uint8_t* data() { return reinterpret_cast<std::uint8_t*>(words_.data()); }
  [[nodiscard]] std::span<const std::uint8_t> span() const {
    return {reinterpret_cast<const std::uint8_t*>(words_.data()), size_};
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] Bytes Prefix(std::size_t n) const { return Bytes(span().data(), n); }

 private:
  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A fresh folder under the system temp dir, removed at scope exit.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("gwrec_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] std::string File(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// ---- sessions built through the public writer

SessionInfo MakeInfo(std::uint16_t w, std::uint16_t h, std::size_t joints, bool with_can) {
  SessionInfo info;
  info.intrinsics.width = w;
  info.intrinsics.height = h;
  info.intrinsics.fx = 12.5f;
  info.intrinsics.fy = 12.75f;
  info.intrinsics.cx = 0.5f * static_cast<float>(w) - 0.25f;
  info.intrinsics.cy = 0.5f * static_cast<float>(h) + 0.125f;
  info.depth_scale = 1000.0f;
  info.distortion_model = "plumb_bob";
  info.distortion = {0.1, -0.25, 0.001, -0.002, 0.0625};
  info.object = "sponge";
  info.scenario = "grasp";
  info.urdf = "<robot name=\"h\"><link name=\"base\"/></robot>";
  info.base_link = "base";
  info.fingertip_links = {"tip_a", "tip_b"};
  info.palm_link = "palm";
  info.camera_T_base << 0, -1, 0, 0.1, 1, 0, 0, -0.2, 0, 0, 1, 0.75, 0, 0, 0, 1;
  for (std::size_t j = 0; j < joints; ++j) info.joint_names.push_back("joint_" + std::to_string(j));
  if (with_can) {
    CanRecord a;
    a.timestamp = 0.001;
    a.id = 0x123;
    a.len = 8;
    for (int k = 0; k < 8; ++k) a.data[k] = static_cast<std::uint8_t>(0xA0 + k);
    a.interface = "can0";
    CanRecord b;
    b.timestamp = 0.002;
    b.id = 0x1ABCDEF0;
    b.extended = true;
    b.fd = true;
    b.fd_flags = 3;  // BRS + ESI
    b.len = 64;
    for (int k = 0; k < 64; ++k) b.data[k] = static_cast<std::uint8_t>(3 * k + 1);
    b.interface = "can1";
    CanRecord c;  // zero-length classic frame, same interface as a (shared string)
    c.timestamp = 0.002;
    c.id = 0x7FF;
    c.interface = "can0";
    info.can = {a, b, c};
  }
  return info;
}

SessionFrame MakeFrame(const SessionInfo& info, std::size_t i, bool rgb, bool truth) {
  std::mt19937 rng(static_cast<unsigned>(1000 + i));
  const std::size_t n = std::size_t{info.intrinsics.width} * info.intrinsics.height;
  SessionFrame f;
  f.index = i;
  f.timestamp = 1.5 + 0.0333 * static_cast<double>(i);
  f.depth.resize(n);
  for (auto& d : f.depth) d = static_cast<std::uint16_t>(rng() % 65536);
  if (rgb) {
    f.rgb.resize(3 * n);
    for (auto& c : f.rgb) c = static_cast<std::uint8_t>(rng() % 256);
  }
  // One multiplication of an exact integer, one rounding: the same float on every target. (The
  // former `x * 1e-4f - 1.0f` was contracted to one fused multiply-subtract by GCC on aarch64,
  // rounding once instead of twice, so the joints - and the seed corpus bytes - differed from
  // x86-64's. The writer and reader were exact; the test's input was not.)
  for (std::size_t j = 0; j < info.joint_names.size(); ++j)
    f.joints.push_back(static_cast<float>(static_cast<int>(rng() % 20000) - 10000) * 1e-4f);
  f.has_truth = truth;
  if (truth) f.truth = {i % 2 == 1, i % 3 != 0, i >= 2};
  return f;
}

void Write(const std::string& path, const SessionInfo& info,
           const std::vector<SessionFrame>& frames) {
  auto w = gw::rec::CreateGwrecSession(path);
  REQUIRE(w.ok());
  REQUIRE((*w)->Begin(info).ok());
  for (const SessionFrame& f : frames) {
    const gw::Status s = (*w)->Append(f);
    REQUIRE_MESSAGE(s.ok(), s.message());
  }
  const gw::Status s = (*w)->Finish();
  REQUIRE_MESSAGE(s.ok(), s.message());
}

void CheckInfoEqual(const SessionInfo& a, const SessionInfo& b) {
  CHECK(a.intrinsics.width == b.intrinsics.width);
  CHECK(a.intrinsics.height == b.intrinsics.height);
  CHECK(a.intrinsics.fx == b.intrinsics.fx);
  CHECK(a.intrinsics.fy == b.intrinsics.fy);
  CHECK(a.intrinsics.cx == b.intrinsics.cx);
  CHECK(a.intrinsics.cy == b.intrinsics.cy);
  CHECK(a.depth_scale == b.depth_scale);
  CHECK(a.distortion_model == b.distortion_model);
  CHECK(a.distortion == b.distortion);
  CHECK(a.urdf == b.urdf);
  CHECK(a.object == b.object);
  CHECK(a.scenario == b.scenario);
  CHECK(a.base_link == b.base_link);
  CHECK(a.fingertip_links == b.fingertip_links);
  CHECK(a.palm_link == b.palm_link);
  CHECK(a.camera_T_base == b.camera_T_base);
  CHECK(a.joint_names == b.joint_names);
  REQUIRE(a.can.size() == b.can.size());
  for (std::size_t i = 0; i < a.can.size(); ++i) {
    CAPTURE(i);
    CHECK(a.can[i].timestamp == b.can[i].timestamp);
    CHECK(a.can[i].id == b.can[i].id);
    CHECK(a.can[i].extended == b.can[i].extended);
    CHECK(a.can[i].fd == b.can[i].fd);
    CHECK(a.can[i].fd_flags == b.can[i].fd_flags);
    CHECK(a.can[i].len == b.can[i].len);
    CHECK(std::memcmp(a.can[i].data, b.can[i].data, sizeof(a.can[i].data)) == 0);
    CHECK(a.can[i].interface == b.can[i].interface);
  }
}

void CheckFrameEqual(const SessionFrame& want, const SessionFrame& got) {
  CHECK(got.index == want.index);
  CHECK(got.timestamp == want.timestamp);
  CHECK(got.depth == want.depth);
  CHECK(got.rgb == want.rgb);
  CHECK(got.joints == want.joints);
  CHECK(got.has_truth == want.has_truth);
  CHECK(got.truth.deformed == want.truth.deformed);
  CHECK(got.truth.contact == want.truth.contact);
  CHECK(got.truth.in_hand == want.truth.in_hand);
}

void CheckViewEqual(const SessionFrame& want, const FrameView& v) {
  CHECK(v.index == want.index);
  CHECK(v.timestamp == want.timestamp);
  CHECK(std::vector<std::uint16_t>(v.depth.begin(), v.depth.end()) == want.depth);
  CHECK(std::vector<std::uint8_t>(v.rgb.begin(), v.rgb.end()) == want.rgb);
  CHECK(std::vector<float>(v.joints.begin(), v.joints.end()) == want.joints);
  CHECK(v.has_truth == want.has_truth);
  CHECK(v.truth.deformed == want.truth.deformed);
  CHECK(v.truth.contact == want.truth.contact);
  CHECK(v.truth.in_hand == want.truth.in_hand);
}

// Reads every frame both ways and compares with what was written.
void CheckSession(gw::rec::SessionReader& r, const SessionInfo& info,
                  const std::vector<SessionFrame>& frames) {
  CheckInfoEqual(r.info(), info);
  REQUIRE(r.info().frames == frames.size());
  bool rgb = false, truth = false;
  for (const SessionFrame& f : frames) {
    rgb = rgb || !f.rgb.empty();
    truth = truth || f.has_truth;
  }
  CHECK(r.info().has_rgb == rgb);
  CHECK(r.info().has_truth == truth);
  CHECK(r.info().warnings.empty());
  SessionFrame got;
  FrameView view;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CAPTURE(i);
    REQUIRE(r.Read(i, got).ok());
    CheckFrameEqual(frames[i], got);
    REQUIRE(r.View(i, view).ok());
    CheckViewEqual(frames[i], view);
  }
}

// The address range of this process's mapping of `path` (from /proc/self/maps).
bool FindMapping(const std::string& path, std::uintptr_t& begin, std::uintptr_t& end) {
  std::ifstream maps("/proc/self/maps");
  const std::string want = fs::canonical(path).string();
  std::string line;
  while (std::getline(maps, line)) {
    if (line.size() < want.size() || line.compare(line.size() - want.size(), want.size(), want) != 0)
      continue;
    std::uintptr_t b = 0, e = 0;
    if (std::sscanf(line.c_str(), "%" SCNxPTR "-%" SCNxPTR, &b, &e) != 2) continue;
    begin = b;
    end = e;
    return true;
  }
  return false;
}

// ---- hand-built buffers (the generated builder API), valid unless a field is spoilt

struct SpecFrame {
  double t;
  std::size_t depth, rgb, joints;
  bool truth;
};
struct SpecCan {
  double t;
  std::uint32_t id;
  bool extended, fd;
  std::uint8_t len;
  std::size_t data;
};
struct Spec {
  std::string identifier = "GWRC";
  // Format 1 (no checksum trailer): these buffers test the checks behind the trailer, and a
  // spoilt byte must reach them (gwrec_checksum_test.cpp tests the trailer itself).
  std::uint32_t version = gw::rec::kGwrecFormatVersionUnchecked;
  bool camera = true;
  std::uint16_t width = 16, height = 12;
  float fx = 500.0f, fy = 500.0f, cx = 8.0f, cy = 6.0f, depth_scale = 5000.0f;
  bool rig = true, pose = true;
  std::array<double, 16> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1};
  std::size_t joint_names = 3;
  bool frames_vector = true;
  std::vector<SpecFrame> frames = {{0.0, 192, 576, 3, true},
                                   {0.1, 192, 0, 3, false},
                                   {0.1, 192, 576, 3, true},
                                   {0.3, 192, 576, 3, false}};
  std::vector<SpecCan> can = {{0.0, 0x123, false, false, 8, 8},
                              {0.05, 0x1ABCDEF, true, true, 64, 64},
                              {0.05, 0x7FF, false, false, 0, 0}};
};

Bytes Build(const Spec& spec) {
  flatbuffers::FlatBufferBuilder b;
  std::vector<flatbuffers::Offset<fb::CanFrame>> can;
  for (const SpecCan& c : spec.can) {
    const std::vector<std::uint8_t> data(c.data, 7);
    can.push_back(fb::CreateCanFrame(b, c.t, c.id, c.extended, c.fd, c.len, b.CreateVector(data),
                                     b.CreateString("can0")));
  }
  const auto can_vec = b.CreateVector(can);
  flatbuffers::Offset<fb::Camera> camera;
  if (spec.camera)
    camera = fb::CreateCamera(b, spec.width, spec.height, spec.fx, spec.fy, spec.cx, spec.cy,
                              spec.depth_scale, b.CreateString("plumb_bob"));
  flatbuffers::Offset<fb::Rig> rig;
  const fb::Matrix4d pose(flatbuffers::span<const double, 16>(spec.m.data(), 16));
  if (spec.rig)
    rig = fb::CreateRig(b, b.CreateString("base"), 0, b.CreateString("palm"),
                        spec.pose ? &pose : nullptr);
  std::vector<std::string> names;
  for (std::size_t j = 0; j < spec.joint_names; ++j) names.push_back("j" + std::to_string(j));
  const auto names_vec = b.CreateVectorOfStrings(names);
  std::vector<flatbuffers::Offset<fb::Frame>> frames;
  for (const SpecFrame& f : spec.frames) {
    const auto depth = b.CreateVector(std::vector<std::uint16_t>(f.depth, 1000));
    flatbuffers::Offset<flatbuffers::Vector<std::uint8_t>> rgb;
    if (f.rgb != 0) rgb = b.CreateVector(std::vector<std::uint8_t>(f.rgb, 9));
    const auto joints = b.CreateVector(std::vector<float>(f.joints, 0.25f));
    const fb::Truth truth(true, false, true);
    frames.push_back(fb::CreateFrame(b, f.t, depth, rgb, joints, f.truth ? &truth : nullptr));
  }
  flatbuffers::Offset<flatbuffers::Vector<flatbuffers::Offset<fb::Frame>>> frames_vec;
  if (spec.frames_vector) frames_vec = b.CreateVector(frames);
  const auto root = fb::CreateRecording(b, spec.version, camera, rig, b.CreateString("<robot/>"),
                                        names_vec, frames_vec, can_vec);
  b.Finish(root, spec.identifier.c_str());
  return Bytes(b.GetBufferPointer(), b.GetSize());
}

// Opens a hand-built buffer: the error, or OK.
gw::Status OpenStatus(const Spec& spec) {
  const Bytes bytes = Build(spec);
  auto r = gw::rec::OpenGwrecBuffer(bytes.span());
  return r.ok() ? gw::Status::Ok() : r.status();
}

// Expects the buffer to be refused with kDataLoss and a message containing `what`.
void ExpectRefused(const Spec& spec, const std::string& what) {
  const gw::Status s = OpenStatus(spec);
  CAPTURE(what);
  CAPTURE(s.message());
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(Says(s, "buffer: "));
  CHECK(Says(s, what));
}

// After a successful open, every view lies inside the buffer and has the verified sizes.
void CheckViewsInside(gw::rec::SessionReader& r, std::span<const std::uint8_t> buf) {
  const auto inside = [&](const void* p, std::size_t bytes) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    return bytes == 0 || (b >= buf.data() && b + bytes <= buf.data() + buf.size());
  };
  const std::size_t pixels = std::size_t{r.info().intrinsics.width} * r.info().intrinsics.height;
  FrameView v;
  SessionFrame f;
  for (std::size_t i = 0; i < r.info().frames; ++i) {
    REQUIRE(r.View(i, v).ok());
    REQUIRE(v.depth.size() == pixels);
    REQUIRE((v.rgb.empty() || v.rgb.size() == 3 * pixels));
    REQUIRE(v.joints.size() == r.info().joint_names.size());
    REQUIRE(inside(v.depth.data(), v.depth.size_bytes()));
    REQUIRE(inside(v.rgb.data(), v.rgb.size_bytes()));
    REQUIRE(inside(v.joints.data(), v.joints.size_bytes()));
    REQUIRE(r.Read(i, f).ok());
  }
}

// ---- the fuzz seeds: three tiny 4x3 sessions

struct Seed {
  const char* name;
  SessionInfo info;
  std::vector<SessionFrame> frames;
};

std::vector<Seed> Seeds() {
  std::vector<Seed> seeds;
  {
    Seed s{"depth_only.gwrec", MakeInfo(4, 3, 2, false), {}};
    s.info.distortion.clear();
    for (std::size_t i = 0; i < 3; ++i) s.frames.push_back(MakeFrame(s.info, i, false, false));
    seeds.push_back(s);
  }
  {
    Seed s{"rgb_truth_can.gwrec", MakeInfo(4, 3, 3, true), {}};
    for (std::size_t i = 0; i < 3; ++i) s.frames.push_back(MakeFrame(s.info, i, true, true));
    seeds.push_back(s);
  }
  {
    Seed s{"mixed_no_joints.gwrec", MakeInfo(4, 3, 0, true), {}};
    for (std::size_t i = 0; i < 4; ++i) s.frames.push_back(MakeFrame(s.info, i, i % 2 == 0, i == 1));
    seeds.push_back(s);
  }
  return seeds;
}

}  // namespace

TEST_CASE("gwrec: round trip with rgb, truth and CAN records, every field exact") {
  TempDir dir;
  const SessionInfo info = MakeInfo(16, 12, 5, true);
  std::vector<SessionFrame> frames;
  for (std::size_t i = 0; i < 5; ++i) frames.push_back(MakeFrame(info, i, true, true));
  const std::string path = dir.File("a.gwrec");
  Write(path, info, frames);
  CHECK(!fs::exists(path + ".tmp"));
  auto r = gw::rec::OpenGwrecSession(path);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  CheckSession(**r, info, frames);
  // The file carries its identifier at byte 4 and is exactly the FlatBuffers buffer.
  const std::string bytes = Slurp(path);
  CHECK(bytes.substr(4, 4) == "GWRC");
}

TEST_CASE("gwrec: round trip without rgb, truth, CAN or joints; mixed frames") {
  TempDir dir;
  {
    const SessionInfo info = MakeInfo(16, 12, 0, false);
    std::vector<SessionFrame> frames;
    for (std::size_t i = 0; i < 3; ++i) frames.push_back(MakeFrame(info, i, false, false));
    Write(dir.File("b.gwrec"), info, frames);
    auto r = gw::rec::OpenGwrecSession(dir.File("b.gwrec"));
    REQUIRE_MESSAGE(r.ok(), r.status().message());
    CheckSession(**r, info, frames);
    CHECK(!(*r)->info().has_rgb);
    CHECK(!(*r)->info().has_truth);
  }
  {
    SessionInfo info = MakeInfo(16, 12, 2, false);
    info.distortion.clear();
    info.distortion_model.clear();
    info.fingertip_links.clear();
    std::vector<SessionFrame> frames;
    for (std::size_t i = 0; i < 4; ++i) frames.push_back(MakeFrame(info, i, i != 2, i == 3));
    frames[2].timestamp = frames[1].timestamp;  // equal timestamps are allowed
    Write(dir.File("c.gwrec"), info, frames);
    auto r = gw::rec::OpenGwrecSession(dir.File("c.gwrec"));
    REQUIRE_MESSAGE(r.ok(), r.status().message());
    CheckSession(**r, info, frames);
    CHECK((*r)->info().has_rgb);
    CHECK((*r)->info().has_truth);
  }
}

TEST_CASE("gwrec: View is zero-copy: spans point into the file's mapping") {
  TempDir dir;
  const SessionInfo info = MakeInfo(16, 12, 3, true);
  std::vector<SessionFrame> frames;
  for (std::size_t i = 0; i < 3; ++i) frames.push_back(MakeFrame(info, i, true, i == 0));
  const std::string path = dir.File("v.gwrec");
  Write(path, info, frames);
  const std::string file = Slurp(path);
  auto r = gw::rec::OpenGwrecSession(path);
  REQUIRE(r.ok());
  std::uintptr_t begin = 0, end = 0;
  REQUIRE(FindMapping(path, begin, end));
  FrameView v;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CAPTURE(i);
    REQUIRE((*r)->View(i, v).ok());
    const auto d = reinterpret_cast<std::uintptr_t>(v.depth.data());
    REQUIRE(d >= begin);
    REQUIRE(d + v.depth.size_bytes() <= begin + file.size());
    CHECK(d % alignof(std::uint16_t) == 0);
    // The bytes at that offset of the file are the frame's depth, little-endian.
    CHECK(std::memcmp(file.data() + (d - begin), frames[i].depth.data(), v.depth.size_bytes()) == 0);
    const auto c = reinterpret_cast<std::uintptr_t>(v.rgb.data());
    CHECK((c >= begin && c + v.rgb.size_bytes() <= begin + file.size()));
    const auto j = reinterpret_cast<std::uintptr_t>(v.joints.data());
    CHECK((j >= begin && j + v.joints.size_bytes() <= begin + file.size()));
    CheckViewEqual(frames[i], v);
  }
  // Two views of the same frame are the same memory.
  FrameView again;
  REQUIRE((*r)->View(1, again).ok());
  REQUIRE((*r)->View(1, v).ok());
  CHECK(again.depth.data() == v.depth.data());
}

TEST_CASE("gwrec: frame index out of range is kInvalidArgument for View and Read") {
  TempDir dir;
  const SessionInfo info = MakeInfo(4, 3, 1, false);
  Write(dir.File("o.gwrec"), info, {MakeFrame(info, 0, false, false), MakeFrame(info, 1, false, false)});
  auto r = gw::rec::OpenGwrecSession(dir.File("o.gwrec"));
  REQUIRE(r.ok());
  FrameView v;
  SessionFrame f;
  for (std::size_t i : {std::size_t{2}, std::size_t{3}, std::numeric_limits<std::size_t>::max()}) {
    const gw::Status a = (*r)->View(i, v);
    const gw::Status b = (*r)->Read(i, f);
    CHECK(a.code() == StatusCode::kInvalidArgument);
    CHECK(b.code() == StatusCode::kInvalidArgument);
    CHECK(Says(a, "out of range"));
  }
  CHECK((*r)->View(1, v).ok());
}

TEST_CASE("gwrec: files that cannot be opened are kUnavailable naming the file; a folder is not a file") {
  TempDir dir;
  auto missing = gw::rec::OpenGwrecSession(dir.File("missing.gwrec"));
  REQUIRE(!missing.ok());
  CHECK(missing.status().code() == StatusCode::kUnavailable);
  CHECK(Says(missing.status(), "missing.gwrec"));
  auto folder = gw::rec::OpenGwrecSession(dir.path().string());
  REQUIRE(!folder.ok());
  CHECK(folder.status().code() == StatusCode::kInvalidArgument);
  CHECK(Says(folder.status(), "it is a directory, not a file"));
  // Not a .gwrec: kDataLoss naming the file.
  std::ofstream(dir.File("text.gwrec")) << "this is not a flatbuffer at all";
  auto text = gw::rec::OpenGwrecSession(dir.File("text.gwrec"));
  REQUIRE(!text.ok());
  CHECK(text.status().code() == StatusCode::kDataLoss);
  CHECK(Says(text.status(), "text.gwrec: not a .gwrec: file identifier"));
  std::ofstream(dir.File("short.gwrec")) << "GWRC";
  auto shortf = gw::rec::OpenGwrecSession(dir.File("short.gwrec"));
  REQUIRE(!shortf.ok());
  CHECK(shortf.status().code() == StatusCode::kDataLoss);
  CHECK(Says(shortf.status(), "too short"));
}

TEST_CASE("gwrec: a valid hand-built buffer opens (the spec the checks below spoil)") {
  const Bytes bytes = Build(Spec{});
  auto r = gw::rec::OpenGwrecBuffer(bytes.span());
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  CHECK((*r)->info().frames == 4);
  CHECK((*r)->info().can.size() == 3);
  CheckViewsInside(**r, bytes.span());
  // Format 1 has no checksums: said, not hidden.
  REQUIRE((*r)->info().warnings.size() == 1);
  CHECK(Says((*r)->info().warnings[0], "no checksums"));
}

TEST_CASE("gwrec: format 2 needs its checksum trailer; with one appended the same buffer opens") {
  Spec spec;
  spec.version = gw::rec::kGwrecFormatVersion;
  const Bytes bare = Build(spec);
  const gw::Status s = OpenStatus(spec);
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(Says(s, "checksum trailer missing"));
  std::vector<std::uint8_t> file(bare.span().begin(), bare.span().end());
  std::vector<std::uint8_t> trailer(gw::rec::GwrecTrailerBytes(file.size(), 64));
  REQUIRE(gw::rec::WriteGwrecTrailer(bare.span(), 64, trailer).ok());
  file.insert(file.end(), trailer.begin(), trailer.end());
  const Bytes with(file.data(), file.size());
  auto r = gw::rec::OpenGwrecBuffer(with.span());
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  CHECK((*r)->info().frames == 4);
  CHECK((*r)->info().warnings.empty());
  // A format-1 reader's view (the buffer without the trailer) and this one agree.
  CheckViewsInside(**r, with.span().first(bare.size()));
}

TEST_CASE("gwrec: each semantic check refuses a hand-built buffer, naming the field") {
  Spec s;
  SUBCASE("identifier") {
    s.identifier = "XXXX";
    ExpectRefused(s, "file identifier \"XXXX\", expected \"GWRC\"");
  }
  SUBCASE("version") {
    s.version = 3;
    ExpectRefused(s, "format version 3 not supported (this build reads 1 and 2)");
    s.version = 0;
    ExpectRefused(s, "format version 0");
  }
  SUBCASE("camera missing") {
    s.camera = false;
    ExpectRefused(s, "camera missing");
  }
  SUBCASE("camera size") {
    s.width = 0;
    ExpectRefused(s, "camera: size 0x12 outside 1..8192");
    s.width = 16;
    s.height = 8193;
    ExpectRefused(s, "camera: size 16x8193");
  }
  SUBCASE("focal length") {
    s.fx = 0.0f;
    ExpectRefused(s, "camera: focal length fx=0");
    s.fx = 500.0f;
    s.fy = std::numeric_limits<float>::quiet_NaN();
    ExpectRefused(s, "must be finite and > 0");
  }
  SUBCASE("principal point") {
    s.cy = std::numeric_limits<float>::infinity();
    ExpectRefused(s, "camera: principal point");
  }
  SUBCASE("depth scale") {
    s.depth_scale = -1.0f;
    ExpectRefused(s, "camera: depth_scale -1");
  }
  SUBCASE("rig") {
    s.rig = false;
    ExpectRefused(s, "rig missing");
  }
  SUBCASE("camera_T_base missing") {
    s.pose = false;
    ExpectRefused(s, "rig.camera_T_base missing");
  }
  SUBCASE("camera_T_base not finite") {
    s.m[6] = std::numeric_limits<double>::quiet_NaN();
    ExpectRefused(s, "rig.camera_T_base[1][2] is not finite");
  }
  SUBCASE("camera_T_base last row") {
    s.m[14] = 0.5;
    ExpectRefused(s, "rig.camera_T_base: last row is 0 0 0.5 1, expected 0 0 0 1");
  }
  SUBCASE("camera_T_base a scale") {
    s.m[0] = 2.0;
    ExpectRefused(s, "rig.camera_T_base: 3x3 block not orthonormal (max |R^T R - I| = 3 > 1e-3)");
  }
  SUBCASE("camera_T_base a reflection") {
    s.m[0] = -1.0;  // the identity with x mirrored: orthonormal, det -1
    ExpectRefused(s, "rig.camera_T_base: 3x3 block has det -1: a reflection, not a rotation");
  }
  SUBCASE("no frames") {
    s.frames.clear();
    ExpectRefused(s, "no frames");
    s.frames_vector = false;
    ExpectRefused(s, "no frames");
  }
  SUBCASE("depth size") {
    s.frames[2].depth = 191;
    ExpectRefused(s, "frame 2: depth has 191 values, expected width*height = 192");
    s.frames[2].depth = 0;
    ExpectRefused(s, "frame 2: depth has 0 values");
  }
  SUBCASE("rgb size") {
    s.frames[1].rgb = 192;
    ExpectRefused(s, "frame 1: rgb has 192 bytes, expected 0 or width*height*3 = 576");
  }
  SUBCASE("joints") {
    s.frames[3].joints = 2;
    ExpectRefused(s, "frame 3: 2 joint values for 3 joint names");
  }
  SUBCASE("timestamp not finite") {
    s.frames[1].t = std::numeric_limits<double>::infinity();
    ExpectRefused(s, "frame 1: timestamp is not finite");
    s.frames[1].t = std::numeric_limits<double>::quiet_NaN();
    ExpectRefused(s, "frame 1: timestamp is not finite");
  }
  SUBCASE("timestamp decreasing") {
    s.frames[3].t = 0.05;
    ExpectRefused(s, "frame 3: timestamp 0.050000 before the previous frame's 0.100000");
  }
  SUBCASE("CAN len over 64") {
    s.can[1].len = 65;
    s.can[1].data = 65;
    ExpectRefused(s, "can[1]: len 65 exceeds 64 (CAN FD)");
  }
  SUBCASE("classic CAN len over 8") {
    s.can[0].len = 9;
    s.can[0].data = 9;
    ExpectRefused(s, "can[0]: len 9 exceeds 8 (classic CAN)");
  }
  SUBCASE("CAN len over data") {
    s.can[1].data = 3;
    ExpectRefused(s, "can[1]: len 64 but only 3 data bytes");
  }
  SUBCASE("CAN id") {
    s.can[0].id = 0x800;
    ExpectRefused(s, "can[0]: id 0x800 exceeds 11 bits");
    s.can[0].id = 0x20000000;
    s.can[0].extended = true;
    ExpectRefused(s, "can[0]: id 0x20000000 exceeds 29 bits");
  }
  SUBCASE("CAN timestamps") {
    s.can[2].t = 0.01;
    ExpectRefused(s, "can[2]: timestamp 0.010000 before the previous record's 0.050000");
    s.can[2].t = std::numeric_limits<double>::quiet_NaN();
    ExpectRefused(s, "can[2]: timestamp is not finite");
  }
}

TEST_CASE("gwrec: buffers the Verifier or the framing refuse") {
  const Bytes good = Build(Spec{});
  SUBCASE("too short") {
    for (std::size_t n : {0, 1, 8, 15}) {
      auto r = gw::rec::OpenGwrecBuffer(good.Prefix(n).span());
      REQUIRE(!r.ok());
      CHECK(r.status().code() == StatusCode::kDataLoss);
      CHECK(Says(r.status(), "too short"));
    }
  }
  SUBCASE("root offset out of the buffer") {
    Bytes bad = good;
    const std::uint32_t off = 0x7FFFFFF0u;
    std::memcpy(bad.data(), &off, 4);
    auto r = gw::rec::OpenGwrecBuffer(bad.span());
    REQUIRE(!r.ok());
    CHECK(r.status().code() == StatusCode::kDataLoss);
    CHECK(Says(r.status(), "FlatBuffers verification failed"));
  }
  SUBCASE("misaligned") {
    std::vector<std::uint64_t> words(good.size() / 8 + 2);
    auto* p = reinterpret_cast<std::uint8_t*>(words.data()) + 2;
    std::memcpy(p, good.span().data(), good.size());
    auto r = gw::rec::OpenGwrecBuffer({p, good.size()});
    REQUIRE(!r.ok());
    CHECK(r.status().code() == StatusCode::kInvalidArgument);
    CHECK(Says(r.status(), "8-byte aligned"));
  }
}

TEST_CASE("gwrec: every truncation is refused, never a crash") {
  TempDir dir;
  const Seed seed = Seeds()[1];
  Write(dir.File("t.gwrec"), seed.info, seed.frames);
  const Bytes file(Slurp(dir.File("t.gwrec")));
  REQUIRE(file.size() > 200);
  std::size_t refused = 0;
  for (std::size_t n = 0; n < file.size(); ++n) {
    CAPTURE(n);
    const Bytes cut = file.Prefix(n);
    auto r = gw::rec::OpenGwrecBuffer(cut.span());
    if (!r.ok()) {
      ++refused;
      CHECK(r.status().message()[0] != '\0');
      continue;
    }
  }
  // The trailer states the file's length, so even a cut of the last byte is found (format 1
  // let a cut of FlatBuffers' trailing padding through).
  CHECK(refused == file.size());
}

TEST_CASE("gwrec: a single-byte change at any offset is refused, naming where") {
  TempDir dir;
  const Seed seed = Seeds()[1];
  Write(dir.File("f.gwrec"), seed.info, seed.frames);
  const Bytes file(Slurp(dir.File("f.gwrec")));
  std::size_t buffer_bytes = 0;
  REQUIRE(gw::rec::VerifyGwrecTrailer(file.span(), buffer_bytes).ok());
  REQUIRE(buffer_bytes < gw::rec::kGwrecSectionBytes);  // one section: its range is the buffer
  const std::string range = "bytes 0.." + std::to_string(buffer_bytes - 1) + " corrupt (CRC-32 of section 1/1)";
  std::size_t refused = 0, named = 0;
  for (std::size_t at = 0; at < file.size(); ++at) {
    for (std::uint8_t x : {std::uint8_t{0x01}, std::uint8_t{0x80}, std::uint8_t{0xFF}}) {
      CAPTURE(at);
      Bytes bad = file;
      bad.data()[at] ^= x;
      auto r = gw::rec::OpenGwrecBuffer(bad.span());
      // CRC-32 detects every error burst of up to 32 bits: no flip may get through (format 1
      // let most flips in the payload through as data).
      REQUIRE(!r.ok());
      ++refused;
      CHECK(r.status().code() == StatusCode::kDataLoss);
      const std::string m = r.status().message();
      if (at < buffer_bytes) {
        CHECK_MESSAGE(Says(m, range), m);
        named += Says(m, range);
      } else {
        CHECK_MESSAGE(Says(m, "checksum trailer"), m);
        named += Says(m, "checksum trailer");
      }
    }
  }
  CHECK(refused == 3 * file.size());
  CHECK(named == refused);
}

TEST_CASE("gwrec writer: input is checked with the reader's rules; a refused frame adds nothing") {
  TempDir dir;
  const std::string path = dir.File("w.gwrec");
  const SessionInfo info = MakeInfo(16, 12, 2, true);
  auto w = gw::rec::CreateGwrecSession(path);
  REQUIRE(w.ok());
  SessionFrame f0 = MakeFrame(info, 0, true, true);
  CHECK((*w)->Append(f0).code() == StatusCode::kFailedPrecondition);
  CHECK((*w)->Finish().code() == StatusCode::kFailedPrecondition);
  {
    SessionInfo bad = info;
    bad.intrinsics.width = 0;
    const gw::Status s = (*w)->Begin(bad);
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK(Says(s, "camera: size 0x12"));
    bad = info;
    bad.camera_T_base(3, 0) = 1.0;
    CHECK(Says((*w)->Begin(bad), "last row"));
    bad = info;
    bad.can[0].len = 9;
    CHECK(Says((*w)->Begin(bad), "can[0]: len 9 exceeds 8"));
    bad = info;
    bad.can[2].timestamp = 0.0;
    CHECK(Says((*w)->Begin(bad), "can[2]: timestamp"));
    bad = info;
    bad.can[0].fd_flags = 1;  // BRS on a classic frame
    CHECK(Says((*w)->Begin(bad), "can[0]: fd_flags 0x1"));
  }
  REQUIRE((*w)->Begin(info).ok());
  CHECK((*w)->Begin(info).code() == StatusCode::kFailedPrecondition);
  CHECK((*w)->Finish().code() == StatusCode::kFailedPrecondition);  // no frames yet
  REQUIRE((*w)->Append(f0).ok());
  SessionFrame f1 = MakeFrame(info, 1, false, false);
  {
    SessionFrame bad = f1;
    bad.index = 2;
    CHECK(Says((*w)->Append(bad), "frame index 2, expected 1"));
    bad = f1;
    bad.depth.pop_back();
    const gw::Status s = (*w)->Append(bad);
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK(Says(s, "frame 1: depth has 191 values"));
    bad = f1;
    bad.rgb.resize(10);
    CHECK(Says((*w)->Append(bad), "frame 1: rgb has 10 bytes"));
    bad = f1;
    bad.joints.push_back(0.0f);
    CHECK(Says((*w)->Append(bad), "frame 1: 3 joint values for 2 joint names"));
    bad = f1;
    bad.timestamp = f0.timestamp - 1.0;
    CHECK(Says((*w)->Append(bad), "before the previous frame's"));
    bad.timestamp = std::numeric_limits<double>::quiet_NaN();
    CHECK(Says((*w)->Append(bad), "not finite"));
  }
  REQUIRE((*w)->Append(f1).ok());
  CHECK(!fs::exists(path));  // nothing on disk before Finish
  REQUIRE((*w)->Finish().ok());
  CHECK((*w)->Finish().code() == StatusCode::kFailedPrecondition);
  CHECK((*w)->Append(MakeFrame(info, 2, false, false)).code() == StatusCode::kFailedPrecondition);
  CHECK(!fs::exists(path + ".tmp"));
  auto r = gw::rec::OpenGwrecSession(path);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  CheckSession(**r, info, {f0, f1});
}

TEST_CASE("gwrec writer: a file that cannot be written is kUnavailable and leaves nothing") {
  TempDir dir;
  const std::string path = dir.File("no/such/dir/x.gwrec");
  const SessionInfo info = MakeInfo(4, 3, 0, false);
  auto w = gw::rec::CreateGwrecSession(path);
  REQUIRE(w.ok());
  REQUIRE((*w)->Begin(info).ok());
  REQUIRE((*w)->Append(MakeFrame(info, 0, false, false)).ok());
  const gw::Status s = (*w)->Finish();
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(Says(s, "x.gwrec.partial-"));
  CHECK(!fs::exists(path));
  // Destroying a writer that never finished writes nothing.
  { auto w2 = gw::rec::CreateGwrecSession(dir.File("never.gwrec")); REQUIRE(w2.ok()); }
  CHECK(!fs::exists(dir.File("never.gwrec")));
  CHECK(fs::is_empty(dir.path()));
  CHECK(gw::rec::CreateGwrecSession(dir.File("y.gwrec"), 100).status().code() ==
        StatusCode::kInvalidArgument);
  CHECK(gw::rec::CreateGwrecSession(dir.File("y.gwrec"), gw::rec::kGwrecMaxBytes + 1)
            .status()
            .code() == StatusCode::kInvalidArgument);
}

TEST_CASE("gwrec writer: an existing recording is replaced only when asked; a killed write's partial file is cleaned up") {
  TempDir dir;
  const std::string path = dir.File("s.gwrec");
  const SessionInfo info = MakeInfo(4, 3, 0, false);
  auto write = [&](bool overwrite, int frames) {
    auto w = gw::rec::CreateGwrecSession(path, gw::rec::kGwrecMaxBytes, overwrite);
    if (!w.ok()) return w.status();
    GW_RETURN_IF_ERROR((*w)->Begin(info));
    for (int i = 0; i < frames; ++i) GW_RETURN_IF_ERROR((*w)->Append(MakeFrame(info, static_cast<std::size_t>(i), false, false)));
    return (*w)->Finish();
  };
  REQUIRE(write(false, 2).ok());
  const auto size2 = fs::file_size(path);
  const gw::Status refused = write(false, 3);
  CHECK(refused.code() == StatusCode::kFailedPrecondition);
  CHECK(Says(refused, "exists"));
  CHECK(fs::file_size(path) == size2);  // untouched
  REQUIRE(write(true, 3).ok());
  CHECK(fs::file_size(path) > size2);
  // A file that appears at the name while writing is not replaced: Finish fails and the
  // recording is kept under its partial name.
  const std::string other = dir.File("o.gwrec");
  auto w = gw::rec::CreateGwrecSession(other);
  REQUIRE(w.ok());
  REQUIRE((*w)->Begin(info).ok());
  REQUIRE((*w)->Append(MakeFrame(info, 0, false, false)).ok());
  { std::ofstream(other) << "mine"; }
  const gw::Status raced = (*w)->Finish();
  CHECK(raced.code() == StatusCode::kFailedPrecondition);
  CHECK(Says(raced, "o.gwrec.partial-"));
  CHECK(fs::file_size(other) == 4);
  CHECK(fs::exists(other + ".partial-" + std::to_string(::getpid())));
  // The partial file of a process that is gone (pid 2^22 + 1 is above Linux's pid_max default
  // of 4194304) is removed when the recording is created again; a live process's is kept.
  const std::string dead = path + ".partial-4194305", live = path + ".partial-1";
  { std::ofstream(dead) << "x"; }
  { std::ofstream(live) << "x"; }
  REQUIRE(write(true, 1).ok());
  CHECK_FALSE(fs::exists(dead));
  CHECK(fs::exists(live));  // pid 1 (init) is alive
}

TEST_CASE("gwrec writer: the size limit refuses a frame before it is passed, saying how many fit") {
  TempDir dir;
  const std::string path = dir.File("big.gwrec");
  constexpr std::size_t kLimit = 32 * 1024;
  const SessionInfo info = MakeInfo(16, 12, 4, true);
  auto w = gw::rec::CreateGwrecSession(path, kLimit);
  REQUIRE(w.ok());
  REQUIRE((*w)->Begin(info).ok());
  std::vector<SessionFrame> frames;
  gw::Status refused;
  for (std::size_t i = 0; i < 1000; ++i) {
    SessionFrame f = MakeFrame(info, i, true, true);
    refused = (*w)->Append(f);
    if (!refused.ok()) break;
    frames.push_back(f);
  }
  REQUIRE(!refused.ok());
  CHECK(refused.code() == StatusCode::kResourceExhausted);
  CAPTURE(refused.message());
  std::size_t fit = 0;
  const char* p = std::strstr(refused.message(), "; ");
  REQUIRE(p != nullptr);
  REQUIRE(std::sscanf(p, "; %zu frames of", &fit) == 1);
  CHECK(fit == frames.size());
  CHECK(frames.size() > 10);
  // Still usable: the frames before the refusal make a valid file within the limit.
  REQUIRE((*w)->Finish().ok());
  const std::size_t size = fs::file_size(path);
  const std::size_t frame_bytes = 2 * 192 + 576 + 4 * 4;
  CHECK(size <= kLimit);
  CHECK(size + 2 * (frame_bytes + 128) > kLimit);  // the estimate is not wildly conservative
  auto r = gw::rec::OpenGwrecSession(path);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  CheckSession(**r, info, frames);
  // A header alone over the limit is refused at Begin.
  auto w2 = gw::rec::CreateGwrecSession(dir.File("h.gwrec"), 4096);
  REQUIRE(w2.ok());
  SessionInfo fat = info;
  fat.urdf.assign(8000, 'x');
  const gw::Status s = (*w2)->Begin(fat);
  CHECK(s.code() == StatusCode::kResourceExhausted);
  CHECK(Says(s, "header"));
}

TEST_CASE("gwrec: View and Read make 0 allocations in steady state") {
  TempDir dir;
  const SessionInfo info = MakeInfo(16, 12, 3, true);
  std::vector<SessionFrame> frames;
  for (std::size_t i = 0; i < 6; ++i) frames.push_back(MakeFrame(info, i, i % 3 != 1, i % 2 == 0));
  Write(dir.File("z.gwrec"), info, frames);
  auto r = gw::rec::OpenGwrecSession(dir.File("z.gwrec"));
  REQUIRE(r.ok());
  gw::rec::SessionReader& reader = **r;
  FrameView v;
  SessionFrame f;
  REQUIRE(reader.View(0, v).ok());
  REQUIRE(reader.Read(0, f).ok());  // sizes the vectors (frame 0 has rgb)
  std::uint64_t checksum = 0;
  std::size_t failures = 0;
  gw::alloc::Scope scope;
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (!reader.View(i, v).ok()) ++failures;
      checksum += v.depth[i] + v.joints.size() + v.rgb.size();
      if (!reader.Read(i, f).ok()) ++failures;
      checksum += f.depth[i];
    }
  }
  if (!reader.View(frames.size(), v).ok()) ++failures;  // the error path allocates nothing either
  CHECK(scope.allocations() == 0);
  CHECK(failures == 1);
  CHECK(checksum != 0);
}

TEST_CASE("gwrec: the fuzz seed corpus is exactly what this writer writes") {
  // GW_REGEN_GWREC_CORPUS=1 rewrites tests/fuzz/corpus/gwrec/ after an intended format change.
  const fs::path corpus = fs::path(GW_SOURCE_DIR) / "tests/fuzz/corpus/gwrec";
  const bool regen = std::getenv("GW_REGEN_GWREC_CORPUS") != nullptr;
  TempDir dir;
  for (const Seed& seed : Seeds()) {
    CAPTURE(seed.name);
    const std::string path = dir.File(seed.name);
    Write(path, seed.info, seed.frames);
    const std::string written = Slurp(path);
    CHECK(written.size() < 4096);
    if (regen) {
      fs::create_directories(corpus);
      fs::copy_file(path, corpus / seed.name, fs::copy_options::overwrite_existing);
    }
    REQUIRE(fs::exists(corpus / seed.name));
    CHECK(Slurp(corpus / seed.name) == written);
    auto r = gw::rec::OpenGwrecSession((corpus / seed.name).string());
    REQUIRE_MESSAGE(r.ok(), r.status().message());
    CheckSession(**r, seed.info, seed.frames);
  }
}

TEST_CASE("gwrec: the board's text round-trips; without a board the file is the same bytes as before the field") {
  TempDir dir;
  SessionInfo info = MakeInfo(16, 12, 2, false);
  std::vector<SessionFrame> frames;
  for (std::size_t i = 0; i < 2; ++i) frames.push_back(MakeFrame(info, i, true, false));
  Write(dir.File("plain.gwrec"), info, frames);
  info.board_yaml = "family: tag36h11\ntag_size: 0.04\n# a comment\n";
  Write(dir.File("board.gwrec"), info, frames);
  auto with = gw::rec::OpenGwrecSession(dir.File("board.gwrec"));
  REQUIRE_MESSAGE(with.ok(), with.status().message());
  CHECK((*with)->info().board_yaml == info.board_yaml);
  auto plain = gw::rec::OpenGwrecSession(dir.File("plain.gwrec"));
  REQUIRE_MESSAGE(plain.ok(), plain.status().message());
  CHECK((*plain)->info().board_yaml.empty());
  // No board: the field is absent (not an empty string); FlatBuffers writes no vtable slot for a
  // trailing absent field, so the bytes are those of a build without the field.
  const std::string a = Slurp(dir.File("plain.gwrec")), b = Slurp(dir.File("board.gwrec"));
  const auto* plain_root = gw::gwrec::GetRecording(a.data());
  const auto* board_root = gw::gwrec::GetRecording(b.data());
  CHECK(plain_root->board_yaml() == nullptr);
  REQUIRE(board_root->board_yaml() != nullptr);
  CHECK(board_root->board_yaml()->str() == info.board_yaml);
  CHECK(a.find("tag36h11") == std::string::npos);
}
