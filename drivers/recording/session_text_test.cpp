#include "recording/session_text.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "testing/says.h"

namespace gw::rec {
namespace {

using ::gw::testing::Says;

template <typename T>
std::string Msg(const Result<T>& r) {
  return r.status().message();
}

const char kCamera[] = R"(image_width: 640
image_height: 480
camera_name: xtion
camera_matrix:
  rows: 3
  cols: 3
  data: [525.5, 0, 319.75, 0, 524.25, 239.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.1, -0.2, 0, 0, 0.05]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [525.5, 0, 319.75, 0, 0, 524.25, 239.5, 0, 0, 0, 1, 0]
depth_scale: 1000
)";

const char kRig[] = R"(base_link: hand_base
fingertip_links: [thumb_tip, index_tip, middle_tip]
palm_link: palm
camera_T_base: [0, -1, 0, 0.1,
                1,  0, 0, -0.2,
                0,  0, 1, 0.65,
                0,  0, 0, 1]
)";

}  // namespace

// ---- TUM lists -------------------------------------------------------------------------------

TEST_CASE("TUM list: comments, blank lines, CRLF, tabs") {
  const auto r = ParseTumList(
      "# depth maps\n# file: 'x.bag'\n# timestamp filename\n"
      "1305031102.160407 depth/1305031102.160407.png\r\n\n"
      "  1305031102.194330\tdepth/1305031102.194330.png  \n"
      "1305031102.194330 depth/b.png");
  REQUIRE(r.ok());
  REQUIRE(r->size() == 3);
  CHECK((*r)[0].timestamp == 1305031102.160407);
  CHECK((*r)[0].file == "depth/1305031102.160407.png");
  CHECK((*r)[0].line == 4);
  CHECK((*r)[1].file == "depth/1305031102.194330.png");
  CHECK((*r)[1].line == 6);
  CHECK((*r)[2].file == "depth/b.png");
  CHECK(ParseTumList("").ok());
  CHECK(ParseTumList("")->empty());
}

TEST_CASE("TUM list: errors name the file, the line and the field") {
  CHECK(Msg(ParseTumList("# c\n1.0 a.png\n0.5 b.png\n", "rgb.txt")) ==
        "rgb.txt line 3: timestamp 0.500000 is before the previous line's 1.000000");
  CHECK(Msg(ParseTumList("1.0\n")) == "depth.txt line 1: expected 'timestamp filename', got 1 field");
  CHECK(Msg(ParseTumList("1.0 a b\n")) == "depth.txt line 1: expected 'timestamp filename', got 3 fields");
  CHECK(Msg(ParseTumList("\n\nabc a.png\n")) == "depth.txt line 3: timestamp: 'abc' is not a finite number");
  CHECK(Msg(ParseTumList("nan a.png\n")) == "depth.txt line 1: timestamp: 'nan' is not a finite number");
  CHECK(Msg(ParseTumList("inf a.png\n")) == "depth.txt line 1: timestamp: 'inf' is not a finite number");
  CHECK(Msg(ParseTumList("1 /etc/passwd\n")) == "depth.txt line 1: filename: '/etc/passwd' is absolute");
  CHECK(Msg(ParseTumList("1 depth/../../x.png\n")) ==
        "depth.txt line 1: filename: 'depth/../../x.png' leaves the session folder ('..')");
  CHECK(Msg(ParseTumList("1 ..\n")) == "depth.txt line 1: filename: '..' leaves the session folder ('..')");
  CHECK(ParseTumList("1 a..png\n").ok());  // ".." inside a name is fine
  CHECK(Msg(ParseTumList(std::string_view("1 a\x01.png\n"))) ==
        "depth.txt line 1: filename: 'a?.png' has a control character");
}

TEST_CASE("TUM list: format then parse gives the same entries") {
  std::string text = FormatTumListHeader("depth maps");
  const std::vector<TumEntry> in = {{1305031102.160407, "depth/1305031102.160407.png", 0},
                                    {1305031102.194330, "depth/1305031102.194330.png", 0},
                                    {-2.5, "d/x.png", 0}};
  for (const auto& e : std::span(in).first(2)) text += FormatTumLine(e);
  const auto r = ParseTumList(text);
  REQUIRE(r.ok());
  REQUIRE(r->size() == 2);
  CHECK((*r)[1].timestamp == in[1].timestamp);
  CHECK((*r)[1].file == in[1].file);
  CHECK(FormatTumLine(in[2]) == "-2.500000 d/x.png\n");
  CHECK(FormatTimestamp(1700000000.25) == "1700000000.250000");
}

// ---- camera.yaml -----------------------------------------------------------------------------

TEST_CASE("camera.yaml: the ROS camera_info fields, K mapped to fx fy cx cy") {
  const auto r = ParseCameraYaml(kCamera);
  REQUIRE_MESSAGE(r.ok(), Msg(r));
  CHECK(r->intrinsics.width == 640);
  CHECK(r->intrinsics.height == 480);
  CHECK(r->intrinsics.fx == 525.5f);
  CHECK(r->intrinsics.fy == 524.25f);
  CHECK(r->intrinsics.cx == 319.75f);
  CHECK(r->intrinsics.cy == 239.5f);
  CHECK(r->camera_name == "xtion");
  CHECK(r->distortion_model == "plumb_bob");
  CHECK(r->distortion == std::vector<double>{0.1, -0.2, 0, 0, 0.05});
  CHECK(r->depth_scale == 1000.0f);
  CHECK(r->warnings.empty());
}

TEST_CASE("camera.yaml: defaults, warnings, round trip") {
  std::string text = kCamera;
  text = text.substr(0, text.find("depth_scale"));  // absent: TUM's 5000
  text += "extra_key: 1\nother: [1]\n";
  text.replace(text.find("[525.5, 0,"), 10, "[525.5, 0.5,");
  const auto r = ParseCameraYaml(text);
  REQUIRE_MESSAGE(r.ok(), Msg(r));
  CHECK(r->depth_scale == 5000.0f);
  REQUIRE(r->warnings.size() == 2);
  CHECK(r->warnings[0] == "camera.yaml: 2 unknown keys ignored ('extra_key', 'other')");
  CHECK(Says(r->warnings[1], "skew K[1] = 0.5 ignored"));

  CameraYaml c;
  c.intrinsics = {570.3422f, 570.3422f, 319.5f, 239.5f, 640, 480};
  c.intrinsics.fx = 0.1f + 0.2f;  // no short decimal: the shortest round-trip form is needed
  c.distortion = {1e-7, -0.333333333333};
  c.distortion_model = "rational polynomial: \"x\"";
  c.camera_name = "cam #1";
  c.depth_scale = 1000.0f / 3.0f;
  const auto back = ParseCameraYaml(FormatCameraYaml(c));
  REQUIRE_MESSAGE(back.ok(), Msg(back));
  CHECK(back->intrinsics.fx == c.intrinsics.fx);
  CHECK(back->intrinsics.fy == c.intrinsics.fy);
  CHECK(back->intrinsics.cx == c.intrinsics.cx);
  CHECK(back->intrinsics.cy == c.intrinsics.cy);
  CHECK(back->intrinsics.width == 640);
  CHECK(back->distortion == c.distortion);
  CHECK(back->distortion_model == c.distortion_model);
  CHECK(back->camera_name == c.camera_name);
  CHECK(back->depth_scale == c.depth_scale);
  CHECK(back->warnings.empty());
  CHECK(FormatCameraYaml(*back) == FormatCameraYaml(c));
}

TEST_CASE("camera.yaml: errors name the line and the key") {
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kCamera;
    t.replace(t.find(from), from.size(), to);
    return ParseCameraYaml(t);
  };
  CHECK(Msg(with("image_width: 640", "image_width: 0")) == "camera.yaml line 1: image_width: 0 outside 1..8192");
  CHECK(Msg(with("image_height: 480", "image_height: 9000")) ==
        "camera.yaml line 2: image_height: 9000 outside 1..8192");
  CHECK(Msg(with("image_width: 640", "image_width: 64.5")) ==
        "camera.yaml line 1: image_width: '64.5' is not a finite integer");
  CHECK(Msg(with("image_width: 640", "image_wdth: 640")) ==
        "camera.yaml: image_width missing (image size, pixels)");
  CHECK(Msg(with("[525.5, 0, 319.75", "[-525.5, 0, 319.75")) ==
        "camera.yaml line 7: camera_matrix: focal lengths must be > 0, got fx -525.5 fy 524.25");
  CHECK(Msg(with("[525.5, 0, 319.75", "[.nan, 0, 319.75")) ==
        "camera.yaml line 7: camera_matrix: '.nan' is not a finite number");
  CHECK(Msg(with("[525.5, 0, 319.75", "[1e39, 0, 319.75")) ==
        "camera.yaml line 7: camera_matrix fx: '1e39' is not a finite number");
  CHECK(Msg(with("0, 0, 1]\ndistortion_model", "0, 1]\ndistortion_model")) ==
        "camera.yaml line 7: camera_matrix: rows x cols = 3 x 3 but data has 8 numbers");
  CHECK(Msg(with("0, 0, 1]\ndistortion_model", "0, 0, 2]\ndistortion_model")) ==
        "camera.yaml line 7: camera_matrix: not a pinhole K (expected [fx s cx 0 fy cy 0 0 1])");
  CHECK(Msg(with("cols: 5", "cols: 4")) ==
        "camera.yaml line 12: distortion_coefficients: rows x cols = 1 x 4 but data has 5 numbers");
  CHECK(Msg(with("depth_scale: 1000", "depth_scale: -1")) ==
        "camera.yaml line 21: depth_scale: must be > 0 (raw units per metre), got -1");
  CHECK(Msg(with("camera_name: xtion", "camera_name: [a, b]")) ==
        "camera.yaml line 3: camera_name: expected a non-empty name");
  CHECK(Says(Msg(with("image_height: 480", "image_height: [480")), "camera.yaml line"));
  CHECK(Says(Msg(with("image_height: 480", "image_height: [480")), "YAML: "));
  CHECK(Msg(ParseCameraYaml("")) == "camera.yaml: expected a mapping of 'key: value' lines");
  CHECK(Msg(ParseCameraYaml("- a\n- b\n")) == "camera.yaml: expected a mapping of 'key: value' lines");
}

// ---- rig.yaml --------------------------------------------------------------------------------

TEST_CASE("rig.yaml: links and a row-major camera_T_base; round trip") {
  const auto r = ParseRigYaml(kRig);
  REQUIRE_MESSAGE(r.ok(), Msg(r));
  CHECK(r->base_link == "hand_base");
  CHECK(r->palm_link == "palm");
  CHECK(r->fingertip_links == std::vector<std::string>{"thumb_tip", "index_tip", "middle_tip"});
  CHECK(r->camera_T_base(0, 1) == -1.0);
  CHECK(r->camera_T_base(1, 0) == 1.0);
  CHECK(r->camera_T_base(0, 3) == 0.1);
  CHECK(r->camera_T_base(1, 3) == -0.2);
  CHECK(r->camera_T_base(2, 3) == 0.65);
  CHECK(r->warnings.empty());

  RigYaml rig = *r;
  const double a = 0.3;  // a rotation about z with irrational entries
  rig.camera_T_base.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  rig.fingertip_links = {"f1", "with space", "null", "-dash", "1"};
  const auto back = ParseRigYaml(FormatRigYaml(rig));
  REQUIRE_MESSAGE(back.ok(), Msg(back));
  CHECK(back->camera_T_base == rig.camera_T_base);
  CHECK(back->fingertip_links == rig.fingertip_links);
  CHECK(back->base_link == rig.base_link);

  const auto warn = ParseRigYaml(std::string(kRig) + "camera: x\n");
  REQUIRE(warn.ok());
  CHECK(warn->warnings == std::vector<std::string>{"rig.yaml: 1 unknown key ignored ('camera')"});
}

TEST_CASE("rig.yaml: each check says what failed") {
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kRig;
    t.replace(t.find(from), from.size(), to);
    return ParseRigYaml(t);
  };
  CHECK(Msg(with("0,  0, 0, 1]", "0,  0, 0.5, 1]")) ==
        "rig.yaml line 4: camera_T_base: last row must be 0 0 0 1, got 0 0 0.5 1");
  CHECK(Msg(with("[0, -1, 0, 0.1", "[0, -1.1, 0, 0.1")) ==
        "rig.yaml line 4: camera_T_base: 3x3 block not orthonormal (max |R^T R - I| = 0.21 > 1e-3)");
  CHECK(Msg(with("0,  0, 1, 0.65", "0,  0, -1, 0.65")) ==
        "rig.yaml line 4: camera_T_base: 3x3 block has det -1: a reflection, not a rotation");
  CHECK(Msg(with("0,  0, 0, 1]", "0,  0, 0]")) ==
        "rig.yaml line 4: camera_T_base: expected 16 numbers (row-major 4x4), got 15");
  CHECK(Msg(with("0.65", "x")) == "rig.yaml line 6: camera_T_base: 'x' is not a finite number");
  CHECK(Msg(with("[thumb_tip, index_tip, middle_tip]", "[]")) ==
        "rig.yaml line 2: fingertip_links: expected a list of 1..8 link names");
  CHECK(Msg(with("[thumb_tip, index_tip, middle_tip]", "[a, b, c, d, e, f, g, h, i]")) ==
        "rig.yaml line 2: fingertip_links: expected a list of 1..8 link names");
  CHECK(Msg(with("[thumb_tip, index_tip, middle_tip]", "[a, b, a]")) ==
        "rig.yaml line 2: fingertip_links: 'a' listed twice");
  CHECK(Msg(with("palm_link: palm", "palm_link: \"\"")) == "rig.yaml line 3: palm_link: expected a non-empty name");
  CHECK(Msg(with("palm_link: palm", "palm_link: \"a\\tb\"")) ==
        "rig.yaml line 3: palm_link: 'a?b' contains a control character");
  CHECK(Msg(with("base_link: hand_base\n", "")) == "rig.yaml: base_link missing (URDF link of the hand's base)");
  CHECK(Msg(with("palm_link: palm", "palm_link: {a: 1}")) == "rig.yaml line 3: palm_link: expected a non-empty name");
  // A key given twice: yaml-cpp keeps both and a lookup would silently take the first.
  CHECK(Msg(with("palm_link: palm\n", "palm_link: palm\npalm_link: other\n")) ==
        "rig.yaml line 4: 'palm_link' given twice (first at line 3)");
}

TEST_CASE("camera.yaml: a key given twice, also inside a block, names both lines") {
  const std::string cam = "image_width: 4\nimage_height: 3\ncamera_matrix:\n  rows: 3\n  rows: 3\n";
  CHECK(Msg(ParseCameraYaml(cam)) == "camera.yaml line 5: 'rows' given twice (first at line 4)");
  CHECK(Msg(ParseCameraYaml("image_width: 4\nimage_width: 5\n")) ==
        "camera.yaml line 2: 'image_width' given twice (first at line 1)");
}

// ---- joints.csv ------------------------------------------------------------------------------

TEST_CASE("joints.csv: header names, rows, round trip of floats") {
  const auto r = ParseJointsCsv("timestamp, j1 ,j2\r\n1.5,0.25,-1\n\n2.0, 3e-2 ,1e1\n");
  REQUIRE_MESSAGE(r.ok(), Msg(r));
  CHECK(r->names == std::vector<std::string>{"j1", "j2"});
  REQUIRE(r->rows.size() == 2);
  CHECK(r->rows[0].timestamp == 1.5);
  CHECK(r->rows[0].values == std::vector<float>{0.25f, -1.0f});
  CHECK(r->rows[1].values == std::vector<float>{0.03f, 10.0f});

  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-3.2f, 3.2f);
  const std::vector<std::string> names = {"a", "b", "c"};
  std::string text = FormatJointsHeader(names);
  std::vector<std::vector<float>> rows;
  for (int i = 0; i < 50; ++i) {
    rows.push_back({u(rng), u(rng), std::nextafter(u(rng), 10.0f)});
    text += FormatJointsRow(100.0 + i * 0.01, rows.back());
  }
  const auto back = ParseJointsCsv(text);
  REQUIRE(back.ok());
  CHECK(back->names == names);
  REQUIRE(back->rows.size() == 50);
  for (int i = 0; i < 50; ++i) CHECK(back->rows[i].values == rows[i]);  // bit-exact
  CHECK(ParseJointsCsv("timestamp\n1\n2\n")->rows.size() == 2);       // a hand without joints
}

TEST_CASE("joints.csv: errors name the line and the column") {
  CHECK(Msg(ParseJointsCsv("timestamp,a,b\n1,0,0\n2,0\n")) ==
        "joints.csv line 3: expected 3 columns (as the header), got 2");
  CHECK(Msg(ParseJointsCsv("timestamp,a,b\n1,0,0\n2,0,0,0\n")) ==
        "joints.csv line 3: expected 3 columns (as the header), got 4");
  CHECK(Msg(ParseJointsCsv("timestamp,a,b\n2,0,0\n1,0,0\n")) ==
        "joints.csv line 3: timestamp 1.000000 is before the previous row's 2.000000");
  CHECK(Msg(ParseJointsCsv("timestamp,a,b\n1,0,x\n")) ==
        "joints.csv line 2: column 3 ('b'): 'x' is not a finite float");
  CHECK(Msg(ParseJointsCsv("timestamp,a,b\n1,0,1e40\n")) ==
        "joints.csv line 2: column 3 ('b'): '1e40' is not a finite float");
  CHECK(Msg(ParseJointsCsv("timestamp,a,b\n1,nan,0\n")) ==
        "joints.csv line 2: column 2 ('a'): 'nan' is not a finite float");
  CHECK(Msg(ParseJointsCsv("\n\ntime,a\n")) == "joints.csv line 3: header: first column must be 'timestamp', got 'time'");
  CHECK(Msg(ParseJointsCsv("timestamp,a,,b\n")) == "joints.csv line 1: header column 3: expected a joint name, got ''");
  CHECK(Msg(ParseJointsCsv("timestamp,a,a\n")) == "joints.csv line 1: header column 3: joint 'a' listed twice");
  CHECK(Msg(ParseJointsCsv(" \n")) == "joints.csv: empty: expected a header 'timestamp,<joint names>'");
}

// ---- truth.csv -------------------------------------------------------------------------------

TEST_CASE("truth.csv: columns in any order, extras ignored and listed") {
  const auto r = ParseTruthCsv("in_hand,note,timestamp,contact,deformed\n1,x,1.0,0,1\n0,y,2.0,1,0\n");
  REQUIRE_MESSAGE(r.ok(), Msg(r));
  REQUIRE(r->rows.size() == 2);
  CHECK(r->rows[0].timestamp == 1.0);
  CHECK(r->rows[0].truth.in_hand);
  CHECK(!r->rows[0].truth.contact);
  CHECK(r->rows[0].truth.deformed);
  CHECK(!r->rows[1].truth.in_hand);
  CHECK(r->rows[1].truth.contact);
  CHECK(r->ignored_columns == std::vector<std::string>{"note"});

  const FrameTruth t{true, false, true};
  const auto back = ParseTruthCsv(FormatTruthHeader() + FormatTruthRow(5.25, t));
  REQUIRE(back.ok());
  CHECK(back->rows[0].timestamp == 5.25);
  CHECK(back->rows[0].truth.deformed);
  CHECK(!back->rows[0].truth.contact);
  CHECK(back->rows[0].truth.in_hand);
  CHECK(back->ignored_columns.empty());
}

TEST_CASE("truth.csv: errors") {
  CHECK(Msg(ParseTruthCsv("timestamp,deformed,contact\n")) == "truth.csv line 1: header: column 'in_hand' missing");
  CHECK(Msg(ParseTruthCsv("timestamp,deformed,contact,in_hand,contact\n")) ==
        "truth.csv line 1: header column 5: 'contact' listed twice");
  CHECK(Msg(ParseTruthCsv("timestamp,deformed,contact,in_hand\n1,0,0,0\n2,0,2,0\n")) ==
        "truth.csv line 3: contact: expected 0 or 1, got '2'");
  CHECK(Msg(ParseTruthCsv("timestamp,deformed,contact,in_hand\n1,0,0\n")) ==
        "truth.csv line 2: expected 4 columns (as the header), got 3");
  CHECK(Msg(ParseTruthCsv("timestamp,deformed,contact,in_hand\n3,0,0,0\n1,0,0,0\n")) ==
        "truth.csv line 3: timestamp 1.000000 is before the previous row's 3.000000");
  CHECK(Msg(ParseTruthCsv("")) == "truth.csv: empty: expected a header 'timestamp,deformed,contact,in_hand'");
}

// ---- can.log ---------------------------------------------------------------------------------

TEST_CASE("candump: classic, extended, remote, FD, error frames") {
  const auto r = ParseCandump(
      "(1700000000.123456) can0 123#DEADBEEF\n"
      "(1700000000.200000) can1 1ABCDEF0#0102\n"
      "(1700000000.300000) can0 7FF#\n"
      "(1700000000.400000) can0 123#R\n"
      "(1700000000.450000) can0 123#R4\n"
      "(1700000000.500000) vcan0 456##1" + std::string(24, 'a') + "\n"
      "\n"
      "(1700000000.600000) can0 20000080#0000000000000000\n"
      "(0000000005.000000) can0 001#11.22.33\r\n");
  REQUIRE_MESSAGE(r.ok(), Msg(r));
  REQUIRE(r->records.size() == 5);
  CHECK(r->remote_frames == 2);
  CHECK(r->error_frames == 1);
  const CanRecord& a = r->records[0];
  CHECK(a.timestamp == 1700000000.123456);
  CHECK(a.interface == "can0");
  CHECK(a.id == 0x123);
  CHECK(!a.extended);
  CHECK(!a.fd);
  CHECK(a.len == 4);
  CHECK(a.data[0] == 0xDE);
  CHECK(a.data[3] == 0xEF);
  CHECK(r->records[1].extended);
  CHECK(r->records[1].id == 0x1ABCDEF0);
  CHECK(r->records[1].interface == "can1");
  CHECK(r->records[2].len == 0);
  CHECK(r->records[3].fd);
  CHECK(r->records[3].fd_flags == 1);  // "##1": bit-rate switch
  CHECK(a.fd_flags == 0);
  CHECK(r->records[3].len == 12);
  CHECK(r->records[3].data[11] == 0xAA);
  CHECK(r->records[4].timestamp == 5.0);
  CHECK(r->records[4].len == 3);
  CHECK(r->records[4].data[2] == 0x33);

  // Format -> parse: the same records (and candump's own text for the classic one).
  CHECK(FormatCandumpLine(a) == "(1700000000.123456) can0 123#DEADBEEF\n");
  CHECK(FormatCandumpLine(r->records[4]) == "(0000000005.000000) can0 001#112233\n");
  std::string text;
  for (const CanRecord& c : r->records) text += FormatCandumpLine(c);
  const auto back = ParseCandump(text);
  REQUIRE(back.ok());
  REQUIRE(back->records.size() == r->records.size());
  for (std::size_t i = 0; i < back->records.size(); ++i) {
    const CanRecord& x = back->records[i];
    const CanRecord& y = r->records[i];
    CHECK(x.timestamp == y.timestamp);
    CHECK(x.id == y.id);
    CHECK(x.extended == y.extended);
    CHECK(x.fd == y.fd);
    CHECK(x.fd_flags == y.fd_flags);
    CHECK(x.len == y.len);
    CHECK(std::memcmp(x.data, y.data, 64) == 0);
    CHECK(x.interface == y.interface);
  }
}

TEST_CASE("candump: unrepresentable records give a line ParseCandump rejects") {
  const auto r = ParseCandump("(1.000000) can0 456##1" + std::string(16, '0') + "\n(3.000000) can0 456##3\n");
  REQUIRE_MESSAGE(r.ok(), Msg(r));
  REQUIRE(r->records.size() == 2);
  // The FD flags nibble survives (CanRecord::fd_flags).
  CHECK(FormatCandumpLine(r->records[0]) == "(0000000001.000000) can0 456##10000000000000000\n");
  CHECK(FormatCandumpLine(r->records[1]) == "(0000000003.000000) can0 456##3\n");
  CanRecord bad = r->records[0];
  bad.timestamp = -1.0;
  CHECK(FormatCandumpLine(bad) == "(invalid) CanRecord timestamp -1.000000 s outside 0 .. 1e12\n");
  CHECK(!ParseCandump(FormatCandumpLine(bad)).ok());
  bad.timestamp = std::nan("");
  CHECK(!ParseCandump(FormatCandumpLine(bad)).ok());
  bad = r->records[0];
  bad.len = 9;
  CHECK(!ParseCandump(FormatCandumpLine(bad)).ok());
  bad = r->records[0];
  bad.interface = "";
  CHECK(!ParseCandump(FormatCandumpLine(bad)).ok());
  bad = r->records[0];
  bad.fd = false;
  bad.id = 0x800;
  CHECK(!ParseCandump(FormatCandumpLine(bad)).ok());
}

TEST_CASE("candump: bad lines name the line and field") {
  auto line2 = [](const std::string& l) { return Msg(ParseCandump("(1.000000) can0 123#00\n" + l + "\n")); };
  CHECK(line2("(1.5) can0 800#00") == "can.log line 2: id: standard id 0x800 > 0x7FF");
  CHECK(line2("(1.5) can0 12#00") == "can.log line 2: id: expected 3 (standard) or 8 (extended) hex digits, got '12'");
  CHECK(line2("(1.5) can0 12G#00") == "can.log line 2: id: expected 3 (standard) or 8 (extended) hex digits, got '12G'");
  CHECK(line2("(1.5) can0 4FFFFFFF#00") == "can.log line 2: id: extended id 0x4FFFFFFF > 0x1FFFFFFF");
  CHECK(line2("(1.5) can0 123#001122334455667788") ==
        "can.log line 2: data: expected up to 8 hex byte pairs, got '001122334455667788'");
  CHECK(line2("(1.5) can0 123#ABC") == "can.log line 2: data: expected up to 8 hex byte pairs, got 'ABC'");
  CHECK(line2("(1.5) can0 123#0011_9") == "can.log line 2: data: raw DLC suffix '_' is not supported");
  CHECK(line2("(1.5) can0 123##1" + std::string(18, '0')) ==
        "can.log line 2: CAN FD data: 9 bytes is not a valid FD length");
  CHECK(line2("(1.5) can0 123##") == "can.log line 2: CAN FD: expected a flags hex digit after '##'");
  CHECK(line2("(1.5) can0 123#R9") == "can.log line 2: remote frame: expected R or R<0..8>, got 'R9'");
  CHECK(line2("1.5 can0 123#00") == "can.log line 2: timestamp: expected (seconds.micros), got '1.5'");
  CHECK(line2("(-1.5) can0 123#00") == "can.log line 2: timestamp: expected (seconds.micros), got '(-1.5)'");
  CHECK(line2("(1.5) can0") == "can.log line 2: expected '(timestamp) interface id#data', got 2 fields");
  CHECK(line2("(1.5) can0 12300") == "can.log line 2: frame: expected id#data, got '12300'");
}

}  // namespace gw::rec

TEST_CASE("session.yaml: labels, optional keys, errors name the line") {
  const auto r = gw::rec::ParseSessionYaml("object: sponge\nscenario: slip\n");
  REQUIRE(r.ok());
  CHECK(r->object == "sponge");
  CHECK(r->scenario == "slip");
  CHECK(r->warnings.empty());
  const auto back = gw::rec::ParseSessionYaml(gw::rec::FormatSessionYaml(*r));
  REQUIRE(back.ok());
  CHECK(back->object == "sponge");
  CHECK(back->scenario == "slip");
  const auto empty = gw::rec::ParseSessionYaml(gw::rec::FormatSessionYaml({}));
  REQUIRE(empty.ok());
  CHECK(empty->object.empty());
  const auto extra = gw::rec::ParseSessionYaml("object: glass\nsurface: wet\n");
  REQUIRE(extra.ok());
  CHECK(extra->warnings.size() == 1);
  const auto bad = gw::rec::ParseSessionYaml("scenario: grasp\nobject: [1, 2]\n");
  REQUIRE_FALSE(bad.ok());
  CHECK(std::string(bad.status().message()).find("session.yaml") == 0);
  CHECK(std::string(bad.status().message()).find("line 2") != std::string::npos);
  CHECK(std::string(bad.status().message()).find("object") != std::string::npos);
}
