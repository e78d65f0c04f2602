#include "recording/tum_session.h"

#include <doctest/doctest.h>

#include <sstream>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/alloc_counter.h"
#include "recording/png_io.h"
#include "recording/session_text.h"
#include "testing/says.h"

namespace gw::rec {
namespace {

using ::gw::testing::Says;

namespace fs = std::filesystem;

// A fresh folder under the system temp dir, removed at the end of the test.
struct TempDir {
  explicit TempDir(const std::string& name) {
    static int counter = 0;
    path = (fs::temp_directory_path() /
            ("gw_tum_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
               .string();
    fs::remove_all(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string path;
};

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

void WriteBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

bool HasWarning(const SessionInfo& info, const std::string& part) {
  for (const std::string& w : info.warnings) {
    if (Says(w, part)) return true;
  }
  return false;
}

constexpr int kW = 16, kH = 12;

SessionInfo MakeInfo() {
  SessionInfo info;
  info.intrinsics = {20.5f, 20.25f, 7.5f, 5.5f, kW, kH};
  info.depth_scale = 1000.0f;
  info.distortion = {0.01, -0.02, 0, 0, 0.003};
  info.urdf = "<robot name=\"h\"><link name=\"base\"/></robot>\n";
  info.base_link = "base";
  info.fingertip_links = {"tip_a", "tip_b"};
  info.palm_link = "palm";
  info.camera_T_base << 0, -1, 0, 0.125, 1, 0, 0, -0.5, 0, 0, 1, 0.75, 0, 0, 0, 1;
  info.joint_names = {"j0", "j1", "j2"};
  CanRecord a;
  a.timestamp = 1700000000.5;
  a.id = 0x123;
  a.len = 3;
  a.data[0] = 1, a.data[1] = 2, a.data[2] = 0xFF;
  a.interface = "can0";
  CanRecord b = a;
  b.id = 0x1ABCDEF0;
  b.extended = true;
  b.len = 0;
  CanRecord c = a;
  c.fd = true;
  c.fd_flags = 2;  // ESI
  c.len = 16;
  for (int i = 0; i < 16; ++i) c.data[i] = static_cast<std::uint8_t>(i * 17);
  info.can = {a, b, c};
  return info;
}

SessionFrame MakeFrame(std::size_t i, bool rgb, bool truth) {
  SessionFrame f;
  f.index = i;
  f.timestamp = 1700000000.5 + 0.25 * static_cast<double>(i);  // exact at 1 us
  f.depth.resize(kW * kH);
  for (std::size_t p = 0; p < f.depth.size(); ++p) f.depth[p] = static_cast<std::uint16_t>(p * 331 + i * 7919);
  f.depth[0] = 0;
  f.depth[1] = 65535;
  if (rgb) {
    f.rgb.resize(kW * kH * 3);
    for (std::size_t p = 0; p < f.rgb.size(); ++p) f.rgb[p] = static_cast<std::uint8_t>(p * 13 + i);
  }
  f.joints = {0.1f * static_cast<float>(i), -1.0f / 3.0f, 2.5f};
  f.has_truth = truth;
  f.truth = {i % 2 == 0, i >= 1, i == 3};
  return f;
}

Status WriteSession(const std::string& dir, const SessionInfo& info, int frames, bool rgb, bool truth) {
  auto w = CreateTumSession(dir);
  if (!w.ok()) return w.status();
  GW_RETURN_IF_ERROR((*w)->Begin(info));
  for (int i = 0; i < frames; ++i) GW_RETURN_IF_ERROR((*w)->Append(MakeFrame(i, rgb, truth)));
  return (*w)->Finish();
}

}  // namespace

TEST_CASE("TUM session: write a session and read it back exactly") {
  TempDir tmp("roundtrip");
  SessionInfo in = MakeInfo();
  in.object = "sponge";
  in.scenario = "slip";
  REQUIRE(WriteSession(tmp.path, in, 4, true, true).ok());
  for (const char* f : {"rgb.txt", "depth.txt", "camera.yaml", "hand.urdf", "rig.yaml", "joints.csv",
                        "truth.csv", "can.log", "session.yaml", "depth/1700000000.500000.png", "rgb/1700000001.250000.png"}) {
    CHECK_MESSAGE(fs::is_regular_file(tmp.path + "/" + f), f);
  }

  auto r = OpenTumSession(tmp.path);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  SessionReader& reader = **r;
  const SessionInfo& info = reader.info();
  CHECK(info.warnings.empty());
  CHECK(info.frames == 4);
  CHECK(info.has_rgb);
  CHECK(info.has_truth);
  CHECK(info.intrinsics.fx == in.intrinsics.fx);
  CHECK(info.intrinsics.fy == in.intrinsics.fy);
  CHECK(info.intrinsics.cx == in.intrinsics.cx);
  CHECK(info.intrinsics.cy == in.intrinsics.cy);
  CHECK(info.intrinsics.width == kW);
  CHECK(info.intrinsics.height == kH);
  CHECK(info.depth_scale == in.depth_scale);
  CHECK(info.distortion_model == in.distortion_model);
  CHECK(info.distortion == in.distortion);
  CHECK(info.urdf == in.urdf);
  CHECK(info.base_link == in.base_link);
  CHECK(info.fingertip_links == in.fingertip_links);
  CHECK(info.palm_link == in.palm_link);
  CHECK(info.camera_T_base == in.camera_T_base);
  CHECK(info.joint_names == in.joint_names);
  CHECK(info.object == "sponge");
  CHECK(info.scenario == "slip");
  REQUIRE(info.can.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(info.can[i].timestamp == in.can[i].timestamp);
    CHECK(info.can[i].id == in.can[i].id);
    CHECK(info.can[i].extended == in.can[i].extended);
    CHECK(info.can[i].fd == in.can[i].fd);
    CHECK(info.can[i].fd_flags == in.can[i].fd_flags);
    CHECK(info.can[i].len == in.can[i].len);
    CHECK(std::memcmp(info.can[i].data, in.can[i].data, in.can[i].len) == 0);
    CHECK(info.can[i].interface == in.can[i].interface);
  }

  SessionFrame out;
  FrameView view;
  for (std::size_t i = 0; i < 4; ++i) {
    const SessionFrame want = MakeFrame(i, true, true);
    REQUIRE(reader.Read(i, out).ok());
    CHECK(out.index == i);
    CHECK(out.timestamp == want.timestamp);
    CHECK(out.depth == want.depth);
    CHECK(out.rgb == want.rgb);
    CHECK(out.joints == want.joints);
    CHECK(out.has_truth);
    CHECK(out.truth.deformed == want.truth.deformed);
    CHECK(out.truth.contact == want.truth.contact);
    CHECK(out.truth.in_hand == want.truth.in_hand);
    REQUIRE(reader.View(i, view).ok());
    CHECK(view.index == i);
    CHECK(view.timestamp == want.timestamp);
    CHECK(std::vector<std::uint16_t>(view.depth.begin(), view.depth.end()) == want.depth);
    CHECK(std::vector<std::uint8_t>(view.rgb.begin(), view.rgb.end()) == want.rgb);
    CHECK(std::vector<float>(view.joints.begin(), view.joints.end()) == want.joints);
    CHECK(view.has_truth);
  }
  const Status s = reader.Read(4, out);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "frame 4 >= frames() = 4");
  CHECK(reader.View(99, view).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("TUM session: optional files are optional (no rgb, truth, can)") {
  TempDir tmp("minimal");
  SessionInfo in = MakeInfo();
  in.can.clear();
  REQUIRE(WriteSession(tmp.path, in, 2, false, false).ok());
  CHECK(!fs::exists(tmp.path + "/rgb.txt"));
  CHECK(!fs::exists(tmp.path + "/truth.csv"));
  CHECK(!fs::exists(tmp.path + "/can.log"));
  auto r = OpenTumSession(tmp.path);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  CHECK((*r)->info().frames == 2);
  CHECK(!(*r)->info().has_rgb);
  CHECK(!(*r)->info().has_truth);
  CHECK((*r)->info().can.empty());
  CHECK((*r)->info().warnings.empty());
  SessionFrame out;
  out.rgb = {1, 2, 3};
  REQUIRE((*r)->Read(1, out).ok());
  CHECK(out.rgb.empty());
  CHECK(!out.has_truth);
  CHECK(out.depth == MakeFrame(1, false, false).depth);
}

TEST_CASE("TUM session: a replay reads frames without allocating after the first") {
  TempDir tmp("alloc");
  REQUIRE(WriteSession(tmp.path, MakeInfo(), 4, true, true).ok());
  auto r = OpenTumSession(tmp.path);
  REQUIRE(r.ok());
  SessionFrame out;
  FrameView view;
  REQUIRE((*r)->Read(0, out).ok());
  REQUIRE((*r)->View(0, view).ok());
  alloc::Scope scope;
  for (std::size_t i = 1; i < 4; ++i) {
    REQUIRE((*r)->Read(i, out).ok());
    REQUIRE((*r)->View(i, view).ok());
  }
  CHECK(scope.allocations() == 0);
  CHECK(out.depth == MakeFrame(3, true, true).depth);
}

// A folder as the TUM benchmark ships it, plus ours, at three unrelated rates.
struct HandBuilt {
  TempDir tmp{"handbuilt"};
  // Depth frames; 9.90 and 10.20 are > 50 ms outside the joint samples (10.00 .. 10.10).
  std::vector<double> depth_t = {9.90, 10.00, 10.033, 10.066, 10.100, 10.140, 10.200};
  std::vector<double> rgb_t = {9.995, 10.05, 10.09};
  HandBuilt() {
    const std::string d = tmp.path;
    fs::create_directories(d + "/depth");
    fs::create_directories(d + "/rgb");
    WriteText(d + "/camera.yaml",
              "image_width: 4\nimage_height: 3\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
              "  data: [5, 0, 1.5, 0, 5, 1, 0, 0, 1]\ndistortion_model: plumb_bob\n"
              "distortion_coefficients:\n  rows: 1\n  cols: 0\n  data: []\n");
    WriteText(d + "/hand.urdf", "<robot name=\"h\"/>\n");
    WriteText(d + "/rig.yaml",
              "base_link: b\nfingertip_links: [t]\npalm_link: p\n"
              "camera_T_base: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n");
    std::string list = "# depth maps\n# timestamp filename\n";
    for (std::size_t i = 0; i < depth_t.size(); ++i) {
      const std::string name = "depth/" + FormatTimestamp(depth_t[i]) + ".png";
      list += FormatTimestamp(depth_t[i]) + " " + name + "\n";
      std::vector<std::uint8_t> png;
      REQUIRE(EncodeDepthPng(std::vector<std::uint16_t>(12, static_cast<std::uint16_t>(1000 + i)), 4, 3, png).ok());
      WriteBytes(d + "/" + name, png);
    }
    WriteText(d + "/depth.txt", list);
    list = "# color images\n";
    for (std::size_t i = 0; i < rgb_t.size(); ++i) {
      const std::string name = "rgb/" + FormatTimestamp(rgb_t[i]) + ".png";
      list += FormatTimestamp(rgb_t[i]) + " " + name + "\n";
      std::vector<std::uint8_t> png;
      REQUIRE(EncodeRgbPng(std::vector<std::uint8_t>(36, static_cast<std::uint8_t>(10 * (i + 1))), 4, 3, png).ok());
      WriteBytes(d + "/" + name, png);
    }
    WriteText(d + "/rgb.txt", list);
    // 50 Hz joints: sample k at 10.00 + 0.02 k has j0 = 0.1 k, j1 = 0.01 k^2.
    std::string joints = "timestamp,j0,j1\n";
    for (int k = 0; k <= 5; ++k) {
      joints += FormatTimestamp(10.0 + 0.02 * k) + "," + std::to_string(0.1 * k) + "," + std::to_string(0.01 * k * k) + "\n";
    }
    WriteText(d + "/joints.csv", joints);
    WriteText(d + "/truth.csv",
              "timestamp,deformed,contact,in_hand,note\n10.005,0,1,0,a\n10.110,1,1,1,b\n");
    WriteText(d + "/can.log", "(10.000000) can0 123#R\n(10.010000) can0 124#01\n");
  }
};

TEST_CASE("TUM session: association of rgb, joints and truth by timestamp") {
  HandBuilt h;
  auto r = OpenTumSession(h.tmp.path);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  const SessionInfo& info = (*r)->info();
  REQUIRE(info.frames == 5);  // 9.90 and 10.20 skipped
  CHECK(info.has_rgb);
  CHECK(info.has_truth);
  CHECK(info.joint_names == std::vector<std::string>{"j0", "j1"});
  REQUIRE(info.can.size() == 1);
  CHECK(info.can[0].id == 0x124);
  CHECK(info.warnings.size() == 5);
  CHECK(HasWarning(info, "2 depth frames of 7 skipped: no joint sample within 50 ms"));
  CHECK(HasWarning(info, "1 frame of 5 without an rgb image within 20 ms"));
  CHECK(HasWarning(info, "3 frames of 5 without a truth.csv row within 20 ms"));
  CHECK(HasWarning(info, "truth.csv: 1 extra column ignored (note)"));
  CHECK(HasWarning(info, "can.log: 1 remote (RTR) frame skipped"));

  // Expected by hand. Joints: between samples a and b, w = (t - t_a) / 0.02.
  struct Want {
    double t;
    std::uint16_t depth;  // which depth file
    int rgb;              // colour value, 0 = none
    double j0, j1;
    bool truth;
    bool contact;
  };
  const Want want[5] = {
      {10.000, 1001, 10, 0.0, 0.0, true, true},                  // sample 0; rgb 9.995; truth 10.005
      {10.033, 1002, 20, 0.1 + 0.65 * 0.1, 0.01 + 0.65 * 0.03, false, false},  // w = 0.013/0.02
      {10.066, 1003, 20, 0.3 + 0.3 * 0.1, 0.09 + 0.3 * 0.07, false, false},    // rgb 10.05 (16 ms)
      {10.100, 1004, 30, 0.5, 0.25, true, true},                 // sample 5; truth 10.110
      {10.140, 1005, 0, 0.5, 0.25, false, false},                // 40 ms after the last sample
  };
  SessionFrame out;
  for (std::size_t i = 0; i < 5; ++i) {
    CAPTURE(i);
    REQUIRE((*r)->Read(i, out).ok());
    CHECK(out.timestamp == doctest::Approx(want[i].t).epsilon(1e-12));
    CHECK(out.depth == std::vector<std::uint16_t>(12, want[i].depth));
    if (want[i].rgb == 0) {
      CHECK(out.rgb.empty());
    } else {
      CHECK(out.rgb == std::vector<std::uint8_t>(36, static_cast<std::uint8_t>(want[i].rgb)));
    }
    REQUIRE(out.joints.size() == 2);
    CHECK(out.joints[0] == doctest::Approx(want[i].j0).epsilon(1e-5));
    CHECK(out.joints[1] == doctest::Approx(want[i].j1).epsilon(1e-5));
    CHECK(out.has_truth == want[i].truth);
    CHECK(out.truth.contact == want[i].contact);
  }
  CHECK(out.joints[0] == 0.5f);  // exactly the last sample (clamped, not extrapolated)
  REQUIRE((*r)->Read(3, out).ok());
  CHECK(out.truth.deformed);
}

TEST_CASE("TUM session: a missing required file is kUnavailable, naming it and what it holds") {
  const std::pair<const char*, const char*> files[] = {
      {"camera.yaml", "camera intrinsics"}, {"hand.urdf", "URDF"}, {"rig.yaml", "camera_T_base"},
      {"depth.txt", "depth image list"},    {"joints.csv", "joint angles"}};
  for (const auto& [name, holds] : files) {
    HandBuilt h;
    fs::remove(h.tmp.path + "/" + name);
    auto r = OpenTumSession(h.tmp.path);
    REQUIRE(!r.ok());
    CHECK(r.status().code() == StatusCode::kUnavailable);
    const std::string m = r.status().message();
    CHECK_MESSAGE(Says(m, std::string(name) + " missing"), m);
    CHECK_MESSAGE(Says(m, holds), m);
  }
  CHECK(OpenTumSession("/nonexistent/gw_session").status().code() == StatusCode::kUnavailable);
}

TEST_CASE("TUM session: bad content is reported with the file and line") {
  {
    // A depth.txt line given twice would replay its frame twice.
    HandBuilt h;
    std::ifstream in(h.tmp.path + "/depth.txt");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string list = ss.str();
    const std::size_t last = list.rfind('\n', list.size() - 2);
    WriteText(h.tmp.path + "/depth.txt", list + list.substr(last + 1));
    auto r = OpenTumSession(h.tmp.path);
    REQUIRE_FALSE(r.ok());
    CHECK(std::string(r.status().message()).find("depth.txt line 10: timestamp") == 0);
    CHECK(std::string(r.status().message()).find("is not after line 9's") != std::string::npos);
  }
  {
    HandBuilt h;
    WriteText(h.tmp.path + "/joints.csv", "timestamp,j0,j1\n10.0,0,0\n10.02,0\n");
    auto r = OpenTumSession(h.tmp.path);
    CHECK(std::string(r.status().message()) == "joints.csv line 3: expected 3 columns (as the header), got 2");
  }
  {
    HandBuilt h;
    fs::remove(h.tmp.path + "/depth/10.066000.png");
    auto r = OpenTumSession(h.tmp.path);
    CHECK(r.status().code() == StatusCode::kUnavailable);
    CHECK(std::string(r.status().message()) == "depth.txt line 6: depth/10.066000.png does not exist");
  }
  {
    HandBuilt h;  // a depth image of the wrong size: found when the frame is read
    std::vector<std::uint8_t> png;
    REQUIRE(EncodeDepthPng(std::vector<std::uint16_t>(20, 1), 5, 4, png).ok());
    WriteBytes(h.tmp.path + "/depth/10.033000.png", png);
    auto r = OpenTumSession(h.tmp.path);
    REQUIRE(r.ok());
    SessionFrame out;
    const Status s = (*r)->Read(1, out);
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK(std::string(s.message()) == "depth/10.033000.png: PNG is 5x4, expected 4x3");
    REQUIRE(EncodeDepthPng(std::vector<std::uint16_t>(12, 1), 4, 3, png).ok());
    WriteBytes(h.tmp.path + "/depth/10.033000.png", std::vector<std::uint8_t>(png.begin(), png.end() - 20));
    CHECK((*r)->Read(1, out).code() == StatusCode::kDataLoss);
    fs::remove(h.tmp.path + "/depth/10.033000.png");
    const Status gone = (*r)->Read(1, out);
    CHECK(gone.code() == StatusCode::kUnavailable);
    CHECK(Says(gone, "cannot open depth/10.033000.png"));
    REQUIRE((*r)->Read(2, out).ok());  // the reader is still usable
  }
  {
    HandBuilt h;
    WriteText(h.tmp.path + "/rig.yaml", "base_link: b\n");
    CHECK(std::string(OpenTumSession(h.tmp.path).status().message()) ==
          "rig.yaml: palm_link missing (URDF link of the palm)");
  }
}

TEST_CASE("TUM session: a session appears at its name only complete; an unfinished one leaves nothing") {
  TempDir tmp("staged");
  const std::string dir = tmp.path + "/sub/s";  // parent folders are created
  const std::string staging = tmp.path + "/sub/.s.partial-" + std::to_string(::getpid());
  {
    auto w = CreateTumSession(dir);
    REQUIRE(w.ok());
    REQUIRE((*w)->Begin(MakeInfo()).ok());
    for (int i = 0; i < 3; ++i) REQUIRE((*w)->Append(MakeFrame(i, true, true)).ok());
    // Mid-write (a SIGKILL here would leave this): nothing at the name, the frames in the
    // hidden staging folder.
    CHECK_FALSE(fs::exists(dir));
    CHECK(fs::exists(staging + "/depth.txt"));
    REQUIRE((*w)->Finish().ok());
    CHECK(fs::exists(dir + "/depth.txt"));
    CHECK_FALSE(fs::exists(staging));
  }
  auto r = OpenTumSession(dir);
  REQUIRE(r.ok());
  CHECK((*r)->info().frames == 3);
  // A writer destroyed before Finish (a failed convert) removes its staging folder.
  const std::string other = tmp.path + "/t";
  {
    auto w = CreateTumSession(other);
    REQUIRE(w.ok());
    REQUIRE((*w)->Begin(MakeInfo()).ok());
    REQUIRE((*w)->Append(MakeFrame(0, false, false)).ok());
  }
  CHECK_FALSE(fs::exists(other));
  CHECK_FALSE(fs::exists(tmp.path + "/.t.partial-" + std::to_string(::getpid())));
  // An empty folder at the name is replaced by the finished session.
  fs::create_directories(other);
  REQUIRE(WriteSession(other, MakeInfo(), 2, false, false).ok());
  CHECK(fs::exists(other + "/joints.csv"));
  // Something written at the name meanwhile is not overwritten: Finish fails, the session is
  // kept under its staging name, which the message gives.
  const std::string raced = tmp.path + "/u";
  auto w = CreateTumSession(raced);
  REQUIRE(w.ok());
  REQUIRE((*w)->Begin(MakeInfo()).ok());
  REQUIRE((*w)->Append(MakeFrame(0, false, false)).ok());
  fs::create_directories(raced);
  WriteText(raced + "/mine", "x");
  const Status s = (*w)->Finish();
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(Says(s, ".u.partial-"));
  w = Result<std::unique_ptr<SessionWriter>>(Unavailable("released"));
  CHECK(fs::exists(tmp.path + "/.u.partial-" + std::to_string(::getpid()) + "/depth.txt"));
  CHECK(fs::exists(raced + "/mine"));
}

TEST_CASE("TUM session: the writer refuses what it cannot write, before writing it") {
  TempDir tmp("writer");
  fs::create_directories(tmp.path);
  WriteText(tmp.path + "/x", "");
  CHECK(CreateTumSession(tmp.path).status().code() == StatusCode::kFailedPrecondition);
  fs::remove(tmp.path + "/x");

  auto w = CreateTumSession(tmp.path);  // an empty folder is fine
  REQUIRE(w.ok());
  SessionWriter& writer = **w;
  CHECK(writer.Append(MakeFrame(0, true, true)).code() == StatusCode::kFailedPrecondition);
  CHECK(writer.Finish().code() == StatusCode::kFailedPrecondition);

  SessionInfo bad = MakeInfo();
  bad.camera_T_base(2, 2) = -1.0;
  Status s = writer.Begin(bad);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(Says(s, "reflection"));
  bad = MakeInfo();
  bad.intrinsics.fx = 0.0f;
  CHECK(Says(writer.Begin(bad), "focal lengths must be > 0"));
  bad = MakeInfo();
  bad.joint_names = {"a,b"};
  CHECK(writer.Begin(bad).code() == StatusCode::kInvalidArgument);
  bad = MakeInfo();
  bad.can[0].id = 0x800;
  CHECK(Says(writer.Begin(bad), "can[0]"));
  bad = MakeInfo();
  bad.can[1].interface = "can 1";
  CHECK(Says(writer.Begin(bad), "can[1]"));
  CHECK(fs::is_empty(tmp.path));  // nothing written so far

  REQUIRE(writer.Begin(MakeInfo()).ok());
  CHECK(writer.Begin(MakeInfo()).code() == StatusCode::kFailedPrecondition);
  SessionFrame f = MakeFrame(1, true, true);
  s = writer.Append(f);
  CHECK(std::string(s.message()) == "frame index 1, expected 0 (frames in order)");
  REQUIRE(writer.Append(MakeFrame(0, true, true)).ok());
  f = MakeFrame(1, true, true);
  f.timestamp = MakeFrame(0, true, true).timestamp + 4e-7;  // same file name at 1 us
  CHECK(Says(writer.Append(f), "not after the previous frame"));
  f = MakeFrame(1, true, true);
  f.depth.pop_back();
  CHECK(std::string(writer.Append(f).message()) == "frame 1: depth has 191 samples, expected 16x12");
  f = MakeFrame(1, true, true);
  f.rgb.resize(5);
  CHECK(writer.Append(f).code() == StatusCode::kInvalidArgument);
  f = MakeFrame(1, true, true);
  f.joints.push_back(0.0f);
  CHECK(std::string(writer.Append(f).message()) == "frame 1: 4 joint values, expected 3 (joint_names)");
  f = MakeFrame(1, true, true);
  f.joints[1] = NAN;
  CHECK(writer.Append(f).code() == StatusCode::kInvalidArgument);
  REQUIRE(writer.Append(MakeFrame(1, false, false)).ok());  // frames may lack colour or truth
  REQUIRE(writer.Finish().ok());
  CHECK(writer.Finish().code() == StatusCode::kFailedPrecondition);
  CHECK(writer.Append(MakeFrame(2, true, true)).code() == StatusCode::kFailedPrecondition);

  auto r = OpenTumSession(tmp.path);
  REQUIRE(r.ok());
  CHECK((*r)->info().frames == 2);
  SessionFrame out;
  REQUIRE((*r)->Read(1, out).ok());
  CHECK(out.rgb.empty());
  CHECK(!out.has_truth);
  CHECK(HasWarning((*r)->info(), "1 frame of 2 without an rgb image"));
  CHECK(HasWarning((*r)->info(), "1 frame of 2 without a truth.csv row"));
}

TEST_CASE("TUM session: board.yaml is optional and kept verbatim") {
  TempDir tmp("board");
  SessionInfo in = MakeInfo();
  REQUIRE(WriteSession(tmp.path, in, 2, false, false).ok());
  CHECK(!fs::exists(tmp.path + "/board.yaml"));
  {
    auto r = OpenTumSession(tmp.path);
    REQUIRE_MESSAGE(r.ok(), r.status().message());
    CHECK((*r)->info().board_yaml.empty());
  }
  TempDir tmp2("board2");
  in.board_yaml = "# the board\nfamily: tag36h11\r\ntag_size: 0.04\n";
  REQUIRE(WriteSession(tmp2.path, in, 2, false, false).ok());
  REQUIRE(fs::is_regular_file(tmp2.path + "/board.yaml"));
  auto r = OpenTumSession(tmp2.path);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  CHECK((*r)->info().board_yaml == in.board_yaml);
}

}  // namespace gw::rec
