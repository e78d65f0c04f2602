#include "kinematics/urdf_parser.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "kinematics/hand_model.h"
#include "testing/says.h"

namespace gw {
namespace {

using ::gw::testing::Says;

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

std::string ReadHand(const char* file) {
  std::ifstream f(std::string(GW_SOURCE_DIR) + "/board/hands/" + file);
  REQUIRE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Every joint's parent link is the root or the child of an earlier joint (one-pass FK order).
void CheckTopological(const HandModel& m) {
  std::vector<bool> placed(m.links().size(), false);
  placed[static_cast<std::size_t>(m.root_link())] = true;
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    const Joint& joint = m.joints()[j];
    CHECK(placed[static_cast<std::size_t>(joint.parent_link)]);
    CHECK_FALSE(placed[static_cast<std::size_t>(joint.child_link)]);
    placed[static_cast<std::size_t>(joint.child_link)] = true;
    CHECK(m.links()[static_cast<std::size_t>(joint.child_link)].parent_joint == static_cast<int>(j));
  }
  for (bool p : placed) CHECK(p);
}

TEST_CASE("Allegro v4 right URDF: 16 actuated joints joint_0.0..joint_15.0 with the md limits") {
  HandModel m;
  const Status s = HandModel::Parse(ReadHand("allegro_hand_v4_right.urdf"), m);
  REQUIRE_MESSAGE(s.ok(), s.message());
  CHECK(m.name() == "allegro_hand_v4_right");
  CHECK(m.links().size() == 21);   // palm + 16 + 4 tips
  CHECK(m.joints().size() == 20);  // 16 revolute + 4 fixed tips
  REQUIRE(m.num_actuated() == 16);
  for (int i = 0; i < 16; ++i) {
    const std::string name = "joint_" + std::to_string(i) + ".0";
    CHECK(m.actuated_name(static_cast<std::size_t>(i)) == name);  // CAN index == actuated index
    CHECK(m.FindActuated(name) == i);
  }
  CHECK(m.links()[static_cast<std::size_t>(m.root_link())].name.view() == "palm");
  CheckTopological(m);

  auto joint = [&](std::string_view n) -> const Joint& {
    const int j = m.FindJoint(n);
    REQUIRE(j >= 0);
    return m.joints()[static_cast<std::size_t>(j)];
  };
  // Finger limits from the md: J0 +-0.47, J1 -0.196..1.61, J2 -0.174..1.709, J3 -0.227..1.618.
  for (int f = 0; f < 3; ++f) {
    const std::string b = "joint_" + std::to_string(4 * f);
    CHECK(joint(b + ".0").lower == doctest::Approx(-0.47f));
    CHECK(joint(b + ".0").upper == doctest::Approx(0.47f));
    CHECK(joint(b + ".0").axis.isApprox(Eigen::Vector3f::UnitZ()));
    CHECK(joint("joint_" + std::to_string(4 * f + 1) + ".0").lower == doctest::Approx(-0.196f));
    CHECK(joint("joint_" + std::to_string(4 * f + 1) + ".0").upper == doctest::Approx(1.61f));
    CHECK(joint("joint_" + std::to_string(4 * f + 2) + ".0").upper == doctest::Approx(1.709f));
    CHECK(joint("joint_" + std::to_string(4 * f + 3) + ".0").lower == doctest::Approx(-0.227f));
  }
  CHECK(joint("joint_12.0").lower == doctest::Approx(0.263f));
  CHECK(joint("joint_12.0").upper == doctest::Approx(1.396f));
  CHECK(joint("joint_12.0").type == JointType::kRevolute);
  CHECK(joint("joint_3.0_tip").type == JointType::kFixed);
  CHECK(joint("joint_3.0_tip").actuated_index == -1);

  const std::string_view tips[] = {"link_15.0_tip", "link_3.0_tip", "link_7.0_tip",
                                   "link_11.0_tip"};
  REQUIRE(m.SetKeyLinks(tips, "palm").ok());
  CHECK(m.num_tips() == 4);
  CHECK(m.links()[static_cast<std::size_t>(m.tip_link(1))].name.view() == "link_3.0_tip");
  CHECK(m.palm_link() == m.root_link());
}

TEST_CASE("Shadow Hand E right URDF: 24 independent actuated joints with the md limits") {
  HandModel m;
  const Status s = HandModel::Parse(ReadHand("shadow_hand_e_right.urdf"), m);
  REQUIRE_MESSAGE(s.ok(), s.message());
  CHECK(m.name() == "shadow_hand_e_right");
  CHECK(m.links().size() == 30);
  CHECK(m.joints().size() == 29);
  // 2 wrist + 3 x 4 (FF, MF, RF) + 5 (LF) + 5 (TH); J1 and J2 independent (no mimic).
  REQUIRE(m.num_actuated() == 24);
  const std::vector<std::string> expected = {
      "rh_WRJ2", "rh_WRJ1", "rh_FFJ4", "rh_FFJ3", "rh_FFJ2", "rh_FFJ1", "rh_MFJ4", "rh_MFJ3",
      "rh_MFJ2", "rh_MFJ1", "rh_RFJ4", "rh_RFJ3", "rh_RFJ2", "rh_RFJ1", "rh_LFJ5", "rh_LFJ4",
      "rh_LFJ3", "rh_LFJ2", "rh_LFJ1", "rh_THJ5", "rh_THJ4", "rh_THJ3", "rh_THJ2", "rh_THJ1"};
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(m.actuated_name(i) == expected[i]);
  for (const Joint& j : m.joints()) CHECK(j.mimic_of == -1);
  CHECK(m.links()[static_cast<std::size_t>(m.root_link())].name.view() == "forearm");
  CheckTopological(m);

  auto joint = [&](std::string_view n) -> const Joint& {
    const int j = m.FindJoint(n);
    REQUIRE(j >= 0);
    return m.joints()[static_cast<std::size_t>(j)];
  };
  CHECK(joint("rh_WRJ2").lower == doctest::Approx(-30 * kDeg));
  CHECK(joint("rh_WRJ2").upper == doctest::Approx(10 * kDeg));
  CHECK(joint("rh_WRJ1").lower == doctest::Approx(-40 * kDeg));
  CHECK(joint("rh_WRJ1").upper == doctest::Approx(28 * kDeg));
  CHECK(joint("rh_FFJ4").lower == doctest::Approx(-20 * kDeg));
  CHECK(joint("rh_FFJ3").lower == doctest::Approx(-15 * kDeg));
  CHECK(joint("rh_FFJ3").upper == doctest::Approx(90 * kDeg));
  CHECK(joint("rh_MFJ1").lower == doctest::Approx(0.0f));
  CHECK(joint("rh_LFJ5").upper == doctest::Approx(45 * kDeg));
  CHECK(joint("rh_THJ5").lower == doctest::Approx(-60 * kDeg));
  CHECK(joint("rh_THJ4").upper == doctest::Approx(70 * kDeg));
  CHECK(joint("rh_THJ3").upper == doctest::Approx(12 * kDeg));
  CHECK(joint("rh_THJ2").lower == doctest::Approx(-40 * kDeg));
  CHECK(joint("rh_THJ1").lower == doctest::Approx(-15 * kDeg));
  // LFJ5 axis is x in the metacarpal frame pitched by -0.9599 about y.
  CHECK(joint("rh_LFJ5").axis.isApprox(Eigen::Vector3f::UnitX()));
  CHECK(joint("rh_LFJ5").origin.linear().col(0).isApprox(
      Eigen::Vector3f(std::cos(0.9599f), 0.0f, std::sin(0.9599f)), 1e-5f));

  const std::string_view tips[] = {"th_tip", "ff_tip", "mf_tip", "rf_tip", "lf_tip"};
  REQUIRE(m.SetKeyLinks(tips, "palm").ok());
  CHECK(m.num_tips() == 5);
  CHECK(m.links()[static_cast<std::size_t>(m.palm_link())].name.view() == "palm");
}

TEST_CASE("actuated order is document order even when joints are not parents-first") {
  // j_b (document first) hangs off link `a`, which j_a (document second) creates.
  const char* urdf = R"(<robot name="r">
    <link name="b"/><link name="base"/><link name="a"/>
    <joint name="j_b" type="continuous"><parent link="a"/><child link="b"/></joint>
    <joint name="j_a" type="prismatic"><parent link="base"/><child link="a"/>
      <limit lower="-0.1" upper="0.2"/></joint>
  </robot>)";
  HandModel m;
  const Status s = HandModel::Parse(urdf, m);
  REQUIRE_MESSAGE(s.ok(), s.message());
  REQUIRE(m.num_actuated() == 2);
  CHECK(m.actuated_name(0) == "j_b");
  CHECK(m.actuated_name(1) == "j_a");
  CHECK(m.joints()[0].name.view() == "j_a");  // stored parents-first
  CHECK(m.joints()[1].name.view() == "j_b");
  CHECK(m.links()[static_cast<std::size_t>(m.root_link())].name.view() == "base");
  CHECK(std::isinf(m.joints()[1].lower));
  CHECK(m.joints()[1].lower < 0);
  CHECK(m.joints()[1].axis.isApprox(Eigen::Vector3f::UnitX()));  // URDF default axis
  CHECK(m.joints()[0].lower == doctest::Approx(-0.1f));
  CHECK(m.actuated_name(2).empty());
  CheckTopological(m);
}

TEST_CASE("mimic joints are parsed, resolved to the master and not actuated") {
  const char* urdf = R"(<robot name="r">
    <link name="l0"/><link name="l1"/><link name="l2"/>
    <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
      <mimic joint="j1" multiplier="2" offset="0.1"/><limit lower="-3" upper="3"/></joint>
    <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/>
      <limit lower="-1" upper="1"/></joint>
  </robot>)";
  HandModel m;
  REQUIRE(HandModel::Parse(urdf, m).ok());
  REQUIRE(m.num_actuated() == 1);
  CHECK(m.actuated_name(0) == "j1");
  CHECK(m.FindActuated("j2") == -1);
  const Joint& j2 = m.joints()[static_cast<std::size_t>(m.FindJoint("j2"))];
  CHECK(j2.mimic_of == m.FindJoint("j1"));
  CHECK(j2.mimic_multiplier == doctest::Approx(2.0f));
  CHECK(j2.mimic_offset == doctest::Approx(0.1f));
  CHECK(j2.actuated_index == -1);
}

// Parses `urdf`, expects failure with `code`, and the message to mention each of `parts`.
void ExpectError(const std::string& urdf, StatusCode code, std::vector<std::string_view> parts) {
  HandModel m;
  const Status s = HandModel::Parse(urdf, m);
  CHECK_FALSE(s.ok());
  CHECK(s.code() == code);
  for (std::string_view p : parts) CHECK_MESSAGE(Says(s, p), s.message(), " lacks ", p);
  CHECK(m.empty());
  CHECK(m.num_actuated() == 0);
}

std::string Robot(const std::string& body) { return "<robot name=\"r\">\n" + body + "\n</robot>"; }

const char* kRevLimit = "<limit lower=\"-1\" upper=\"1\"/>";

std::string Rev(const std::string& name, const std::string& parent, const std::string& child,
                const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + kRevLimit + extra + "</joint>\n";
}

TEST_CASE("bad URDFs fail with a message naming the culprit") {
  SUBCASE("malformed XML") {
    ExpectError("<robot name=\"r\">\n<link name=\"a\">\n</robot>", StatusCode::kInvalidArgument,
                {"malformed XML", "line"});
    ExpectError("", StatusCode::kInvalidArgument, {"malformed XML"});
  }
  SUBCASE("root element is not robot") {
    ExpectError("<model><link name=\"a\"/></model>", StatusCode::kInvalidArgument, {"<model>"});
  }
  SUBCASE("cycle through all links (no root)") {
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/>" + Rev("ab", "a", "b") +
                      Rev("ba", "b", "a")),
                StatusCode::kInvalidArgument, {"cycle"});
  }
  SUBCASE("cycle beside a valid tree") {
    ExpectError(Robot("<link name=\"root\"/><link name=\"x\"/><link name=\"y\"/><link name=\"z\"/>" +
                      Rev("rx", "root", "x") + Rev("yz", "y", "z") + Rev("zy", "z", "y")),
                StatusCode::kInvalidArgument, {"cycle", "'yz'"});
  }
  SUBCASE("self loop") {
    ExpectError(Robot("<link name=\"root\"/><link name=\"x\"/>" + Rev("xx", "x", "x")),
                StatusCode::kInvalidArgument, {"cycle", "'xx'"});
  }
  SUBCASE("unknown link") {
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/>" + Rev("j", "a", "palmz")),
                StatusCode::kInvalidArgument, {"unknown child link 'palmz'", "'j'", "line"});
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/>" + Rev("j", "nope", "b")),
                StatusCode::kInvalidArgument, {"unknown parent link 'nope'"});
  }
  SUBCASE("two roots") {
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" + Rev("j", "a", "b")),
                StatusCode::kInvalidArgument, {"more than one root", "'a'", "'c'"});
  }
  SUBCASE("a link with two parents") {
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" + Rev("j1", "a", "c") +
                      Rev("j2", "b", "c")),
                StatusCode::kInvalidArgument, {"'c' has two parents", "'j1'", "'j2'"});
  }
  SUBCASE("too many links") {
    std::string body;
    for (int i = 0; i <= 64; ++i) body += "<link name=\"l" + std::to_string(i) + "\"/>\n";
    ExpectError(Robot(body), StatusCode::kResourceExhausted, {"more than 64 links", "'l64'"});
  }
  SUBCASE("bad numbers") {
    const std::string links = "<link name=\"a\"/><link name=\"b\"/>";
    ExpectError(Robot(links + Rev("j", "a", "b", "<origin xyz=\"0.1 abc 0\"/>")),
                StatusCode::kInvalidArgument, {"bad number", "xyz", "0.1 abc 0", "'j'"});
    ExpectError(Robot(links + Rev("j", "a", "b", "<origin rpy=\"0 0\"/>")),
                StatusCode::kInvalidArgument, {"rpy", "needs 3 numbers"});
    ExpectError(Robot(links + Rev("j", "a", "b", "<origin xyz=\"0 0 0 1\"/>")),
                StatusCode::kInvalidArgument, {"bad number", "xyz"});
    ExpectError(Robot(links + Rev("j", "a", "b", "<origin xyz=\"0 nan 0\"/>")),
                StatusCode::kInvalidArgument, {"bad number"});
    ExpectError(Robot(links + Rev("j", "a", "b", "<origin xyz=\"0 1e60 0\"/>")),
                StatusCode::kInvalidArgument, {"bad number"});
    ExpectError(Robot(links + "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child "
                              "link=\"b\"/><limit lower=\"${-pi}\" upper=\"1\"/></joint>"),
                StatusCode::kInvalidArgument, {"bad number", "lower"});
  }
  SUBCASE("missing joint name / type, unsupported type") {
    const std::string links = "<link name=\"a\"/><link name=\"b\"/>";
    ExpectError(Robot(links + "<joint type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"),
                StatusCode::kInvalidArgument, {"missing name"});
    ExpectError(Robot(links + "<joint name=\"j\"><parent link=\"a\"/><child link=\"b\"/></joint>"),
                StatusCode::kInvalidArgument, {"'j'", "missing type"});
    ExpectError(Robot(links + "<joint name=\"j\" type=\"floating\"><parent link=\"a\"/><child "
                              "link=\"b\"/></joint>"),
                StatusCode::kInvalidArgument, {"unsupported joint type 'floating'"});
    ExpectError(Robot(links + "<joint name=\"j\" type=\"planar\"><parent link=\"a\"/><child "
                              "link=\"b\"/></joint>"),
                StatusCode::kInvalidArgument, {"unsupported joint type 'planar'"});
    ExpectError(Robot(links + "<joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child "
                              "link=\"b\"/></joint>"),
                StatusCode::kInvalidArgument, {"unknown joint type 'hinge'"});
  }
  SUBCASE("revolute without limit, zero axis, inverted limits, missing parent") {
    const std::string links = "<link name=\"a\"/><link name=\"b\"/>";
    ExpectError(Robot(links + "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child "
                              "link=\"b\"/></joint>"),
                StatusCode::kInvalidArgument, {"'j'", "needs <limit>"});
    ExpectError(Robot(links + Rev("j", "a", "b", "<axis xyz=\"0 0 0\"/>")),
                StatusCode::kInvalidArgument, {"zero <axis"});
    ExpectError(Robot(links + "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child "
                              "link=\"b\"/><limit lower=\"1\" upper=\"-1\"/></joint>"),
                StatusCode::kInvalidArgument, {"lower 1 > upper -1"});
    ExpectError(Robot(links + "<joint name=\"j\" type=\"fixed\"><child link=\"b\"/></joint>"),
                StatusCode::kInvalidArgument, {"missing <parent"});
  }
  SUBCASE("duplicates and bad mimic") {
    ExpectError(Robot("<link name=\"a\"/><link name=\"a\"/>"), StatusCode::kInvalidArgument,
                {"'a'", "duplicate link"});
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" + Rev("j", "a", "b") +
                      Rev("j", "b", "c")),
                StatusCode::kInvalidArgument, {"'j'", "duplicate joint"});
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/>" +
                      Rev("j", "a", "b", "<mimic joint=\"ghost\"/>")),
                StatusCode::kInvalidArgument, {"unknown joint 'ghost'"});
    ExpectError(Robot("<link name=\"a\"/><link name=\"b\"/>" +
                      Rev("j", "a", "b", "<mimic joint=\"j\"/>")),
                StatusCode::kInvalidArgument, {"fixed or a mimic"});
  }
  SUBCASE("name too long") {
    ExpectError(Robot("<link name=\"" + std::string(48, 'x') + "\"/>"), StatusCode::kInvalidArgument,
                {"longer than 47"});
    HandModel m;
    CHECK(HandModel::Parse(Robot("<link name=\"" + std::string(47, 'x') + "\"/>"), m).ok());
    CHECK(m.links()[0].name.view() == std::string(47, 'x'));
  }
  SUBCASE("no links") {
    ExpectError(Robot(""), StatusCode::kInvalidArgument, {"no <link>"});
  }
}

TEST_CASE("a failed parse empties a previously loaded model") {
  HandModel m;
  REQUIRE(HandModel::Parse(Robot("<link name=\"a\"/>"), m).ok());
  CHECK_FALSE(m.empty());
  CHECK(m.root_link() == 0);
  CHECK_FALSE(HandModel::Parse("<robot>", m).ok());
  CHECK(m.empty());
  CHECK(m.root_link() == -1);
}

TEST_CASE("SetKeyLinks rejects unknown tip or palm names and keeps the previous choice") {
  HandModel m;
  REQUIRE(HandModel::Parse(ReadHand("allegro_hand_v4_right.urdf"), m).ok());
  const std::string_view good[] = {"link_3.0_tip"};
  REQUIRE(m.SetKeyLinks(good, "palm").ok());

  const std::string_view bad[] = {"link_3.0_tip", "index_tipx"};
  const Status s = m.SetKeyLinks(bad, "palm");
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK_MESSAGE(Says(s, "index_tipx"), s.message());
  CHECK(m.num_tips() == 1);

  const Status p = m.SetKeyLinks(good, "hand_palm");
  CHECK(p.code() == StatusCode::kInvalidArgument);
  CHECK_MESSAGE(Says(p, "palm link 'hand_palm'"), p.message());

  const std::string_view seven[] = {"palm", "palm", "palm", "palm", "palm", "palm", "palm"};
  CHECK(m.SetKeyLinks(seven, "palm").code() == StatusCode::kResourceExhausted);
  CHECK(m.num_tips() == 1);
}

// --- <collision> shapes ---------------------------------------------------------------------

// "<collision>[origin]<geometry>geometry</geometry></collision>".
std::string Collision(const std::string& geometry, const std::string& origin = "") {
  return "<collision>" + origin + "<geometry>" + geometry + "</geometry></collision>";
}

// Line (1-based) of the first occurrence of `what` in `text`.
int LineOf(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

TEST_CASE("collision elements: cylinder -> capsule, sphere, box, several per link, mesh skipped") {
  const std::string urdf = Robot(
      "<link name=\"base\">\n"
      "  <visual><geometry><box size=\"9 9 9\"/></geometry></visual>\n" +
      Collision("<cylinder radius=\"0.02\" length=\"0.1\"/>",
                "<origin xyz=\"0.1 0.2 0.3\" rpy=\"0.5 -0.25 1.5\"/>") + "\n" +
      Collision("<mesh filename=\"package://hand/palm.stl\"/>") + "\n" +
      Collision("<box size=\"0.02 0.04 0.06\"/>", "<origin xyz=\"0 0 -0.05\"/>") + "\n"
      "</link>\n"
      "<link name=\"tip\">" + Collision("<sphere radius=\"0.012\"/>") + "</link>\n"
      "<link name=\"bare\"/>\n" +
      Rev("j", "base", "tip") + Rev("k", "base", "bare"));
  HandModel m;
  const Status s = HandModel::Parse(urdf, m);
  REQUIRE_MESSAGE(s.ok(), s.message());
  REQUIRE(m.shapes().size() == 3);
  CHECK(m.skipped_meshes() == 1);

  const LinkShape& cyl = m.shapes()[0];
  CHECK(cyl.link == m.FindLink("base"));
  CHECK(cyl.type == ShapeType::kCapsule);
  CHECK(cyl.size.x() == doctest::Approx(0.02f));
  CHECK(cyl.size.y() == doctest::Approx(0.05f));  // half the cylinder length
  CHECK(cyl.size.z() == 0.0f);
  const Eigen::Matrix3f r = (Eigen::AngleAxisf(1.5f, Eigen::Vector3f::UnitZ()) *
                             Eigen::AngleAxisf(-0.25f, Eigen::Vector3f::UnitY()) *
                             Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitX()))
                                .toRotationMatrix();
  CHECK(cyl.origin.linear().isApprox(r, 1e-6f));
  CHECK(cyl.origin.translation().isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f)));

  const LinkShape& box = m.shapes()[1];  // the mesh in between left no slot
  CHECK(box.link == m.FindLink("base"));
  CHECK(box.type == ShapeType::kBox);
  CHECK(box.size.isApprox(Eigen::Vector3f(0.01f, 0.02f, 0.03f)));  // half extents
  CHECK(box.origin.linear().isIdentity());
  CHECK(box.origin.translation().isApprox(Eigen::Vector3f(0, 0, -0.05f)));

  const LinkShape& sph = m.shapes()[2];
  CHECK(sph.link == m.FindLink("tip"));
  CHECK(sph.type == ShapeType::kSphere);
  CHECK(sph.size.x() == doctest::Approx(0.012f));
  CHECK(sph.origin.matrix().isIdentity());
  CHECK(std::string_view(ShapeTypeName(ShapeType::kCapsule)) == "capsule");
  CHECK(std::string_view(ShapeTypeName(ShapeType::kBox)) == "box");

  // A failed parse also clears the shapes.
  CHECK_FALSE(HandModel::Parse("<robot>", m).ok());
  CHECK(m.shapes().empty());
  CHECK(m.skipped_meshes() == 0);
}

TEST_CASE("bad collision elements fail naming the link and the line") {
  auto check = [](const std::string& collision, std::vector<std::string_view> parts,
                  const std::string& line_of) {
    const std::string urdf = Robot("<link name=\"root\"/>\n<link name=\"finger\">\n" + collision +
                                   "\n</link>\n" + Rev("j", "root", "finger"));
    const std::string line = "(line " + std::to_string(LineOf(urdf, line_of)) + ")";
    parts.push_back("link 'finger'");
    parts.push_back(line);
    ExpectError(urdf, StatusCode::kInvalidArgument, parts);
  };
  check(Collision("<cylinder radius=\"-0.01\" length=\"0.1\"/>"), {"radius > 0"}, "<cylinder");
  check(Collision("<cylinder radius=\"0\" length=\"0.1\"/>"), {"radius > 0"}, "<cylinder");
  check(Collision("<cylinder radius=\"0.01\" length=\"-0.1\"/>"), {"length >= 0"}, "<cylinder");
  check(Collision("<cylinder radius=\"0.01\"/>"), {"<cylinder> needs length="}, "<cylinder");
  check(Collision("<cylinder radius=\"0.01 0.02\" length=\"0.1\"/>"), {"bad number", "radius"},
        "<cylinder");
  check(Collision("<cylinder radius=\"abc\" length=\"0.1\"/>"), {"bad number"}, "<cylinder");
  check(Collision("<sphere radius=\"-1\"/>"), {"radius > 0"}, "<sphere");
  check(Collision("<sphere radius=\"inf\"/>"), {"bad number"}, "<sphere");
  check(Collision("<sphere/>"), {"needs radius="}, "<sphere");
  check(Collision("<box size=\"0.1 0.1\"/>"), {"size", "needs 3 numbers"}, "<box");
  check(Collision("<box size=\"0.1 -0.1 0.1\"/>"), {"negative size"}, "<box");
  check(Collision("<box/>"), {"needs size="}, "<box");
  check(Collision("<capsule radius=\"0.1\" length=\"0.1\"/>"), {"unknown geometry <capsule>"},
        "<capsule");
  check(Collision("\n<sphere radius=\"0.1\"/>\n<box size=\"1 1 1\"/>"), {"more than one shape"},
        "<box");
  check(Collision(""), {"empty <geometry>"}, "<geometry");
  check("<collision>\n<origin xyz=\"0 0 0\"/></collision>", {"without <geometry>"}, "<collision");
  check(Collision("<sphere radius=\"0.1\"/>", "<origin xyz=\"0 x 0\"/>"), {"bad number", "xyz"},
        "<collision");
}

TEST_CASE("more than kMaxShapes collision shapes is kResourceExhausted") {
  std::string body;
  for (std::size_t i = 0; i < kMaxShapes; ++i) body += Collision("<sphere radius=\"0.01\"/>");
  HandModel m;
  REQUIRE(HandModel::Parse(Robot("<link name=\"a\">" + body + "</link>"), m).ok());
  CHECK(m.shapes().size() == kMaxShapes);
  // Meshes do not use a slot.
  REQUIRE(HandModel::Parse(Robot("<link name=\"a\">" + body +
                                 Collision("<mesh filename=\"x.stl\"/>") + "</link>"), m).ok());
  CHECK(m.skipped_meshes() == 1);
  ExpectError(Robot("<link name=\"a\">" + body + "</link><link name=\"b\">" +
                    Collision("<sphere radius=\"0.01\"/>") + "</link>" + Rev("j", "a", "b")),
              StatusCode::kResourceExhausted, {"more than 64 collision shapes", "link 'b'"});
}

// Capsule end points of a shape in its link frame.
std::pair<Eigen::Vector3f, Eigen::Vector3f> CapsuleEnds(const LinkShape& s) {
  const Eigen::Vector3f h = s.origin.linear().col(2) * s.size.y();
  return {s.origin.translation() - h, s.origin.translation() + h};
}

// The board/hands body: every bone (parent origin -> child origin, longer than 1 um) is a
// capsule of radius link_r on the parent link, each tip link has a sphere of tip_r at its
// origin, and the palm carries `palm` (a, b, r) capsules. Nothing else.
// Joints named in `no_bone` are exempt (a bone that would stick out of the hand's body).
void CheckHandBody(const HandModel& m, float link_r, float tip_r,
                   std::span<const std::string_view> tips,
                   const std::vector<std::tuple<Eigen::Vector3f, Eigen::Vector3f, float>>& palm,
                   std::span<const std::string_view> no_bone = {}) {
  std::vector<bool> used(m.shapes().size(), false);
  auto find_capsule = [&](int link, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float r) {
    for (std::size_t i = 0; i < m.shapes().size(); ++i) {
      const LinkShape& s = m.shapes()[i];
      if (used[i] || s.link != link || s.type != ShapeType::kCapsule) continue;
      const auto [sa, sb] = CapsuleEnds(s);
      if ((sa - a).norm() < 1e-6f && (sb - b).norm() < 1e-6f && std::fabs(s.size.x() - r) < 1e-7f) {
        used[i] = true;
        return true;
      }
    }
    return false;
  };
  for (const Joint& j : m.joints()) {
    const Eigen::Vector3f t = j.origin.translation();
    if (t.norm() <= 1e-6f) continue;
    if (std::find(no_bone.begin(), no_bone.end(), j.name.view()) != no_bone.end()) continue;
    CHECK_MESSAGE(find_capsule(j.parent_link, Eigen::Vector3f::Zero(), t, link_r), "bone of ",
                  j.name.view());
  }
  for (const auto& [a, b, r] : palm) {
    CHECK_MESSAGE(find_capsule(m.FindLink("palm"), a, b, r), "palm capsule ", a.transpose());
  }
  for (std::string_view tip : tips) {
    bool found = false;
    for (std::size_t i = 0; i < m.shapes().size(); ++i) {
      const LinkShape& s = m.shapes()[i];
      if (used[i] || s.link != m.FindLink(tip) || s.type != ShapeType::kSphere) continue;
      if (s.origin.translation().norm() < 1e-9f && std::fabs(s.size.x() - tip_r) < 1e-7f) {
        used[i] = found = true;
        break;
      }
    }
    CHECK_MESSAGE(found, "tip sphere of ", tip);
  }
  for (std::size_t i = 0; i < used.size(); ++i) CHECK_MESSAGE(used[i], "unexpected shape ", i);
}

TEST_CASE("board/hands collision bodies are the simulator's body model") {
  using Cap = std::tuple<Eigen::Vector3f, Eigen::Vector3f, float>;
  {
    HandModel m;
    REQUIRE(HandModel::Parse(ReadHand("allegro_hand_v4_right.urdf"), m).ok());
    CHECK(m.shapes().size() == 28);  // 20 bones + 4 tips + 3 palm + 1 wrist
    CHECK(m.skipped_meshes() == 0);
    std::vector<Cap> palm;
    for (float y : {-0.04f, 0.0f, 0.04f}) {
      palm.emplace_back(Eigen::Vector3f(-0.012f, y, -0.085f), Eigen::Vector3f(-0.012f, y, -0.008f),
                        0.017f);
    }
    palm.emplace_back(Eigen::Vector3f(-0.012f, 0, -0.17f), Eigen::Vector3f(-0.012f, 0, -0.1f), 0.028f);
    const std::string_view tips[] = {"link_3.0_tip", "link_7.0_tip", "link_11.0_tip",
                                     "link_15.0_tip"};
    CheckHandBody(m, 0.0095f, 0.012f, tips, palm);
  }
  {
    HandModel m;
    REQUIRE(HandModel::Parse(ReadHand("shadow_hand_e_right.urdf"), m).ok());
    CHECK(m.shapes().size() == 32);  // 23 non-zero bones + 5 tips + 3 palm + 1 wrist
    std::vector<Cap> palm;
    for (float x : {-0.024f, 0.0f, 0.024f}) {
      palm.emplace_back(Eigen::Vector3f(x, 0, 0.015f), Eigen::Vector3f(x, 0, 0.085f), 0.015f);
    }
    palm.emplace_back(Eigen::Vector3f(0, 0, -0.2f), Eigen::Vector3f(0, 0, -0.03f), 0.035f);
    const std::string_view tips[] = {"ff_tip", "mf_tip", "rf_tip", "lf_tip", "th_tip"};
    CheckHandBody(m, 0.009f, 0.01f, tips, palm);
  }
  {
    HandModel m;
    REQUIRE(HandModel::Parse(ReadHand("robotiq_3f_gripper.urdf"), m).ok());
    CHECK(m.num_actuated() == 11);
    CHECK(m.shapes().size() == 20);  // 15 bones + 3 tips + 2 palm housing
    CHECK(m.skipped_meshes() == 0);
    std::vector<Cap> palm;
    for (float x : {0.02f, -0.02f}) {
      palm.emplace_back(Eigen::Vector3f(x, 0.03f, 0.057f), Eigen::Vector3f(x, -0.03f, 0.057f), 0.035f);
    }
    const std::string_view tips[] = {"finger_middle_tip", "finger_1_tip", "finger_2_tip"};
    const std::string_view no_bone[] = {"palm_surface_joint"};  // inside the palm, to its surface
    CheckHandBody(m, 0.011f, 0.012f, tips, palm, no_bone);
  }
}

}  // namespace
}  // namespace gw

#include <memory>
#include <random>

#include "testing/mutate.h"

namespace gw {
namespace {

TEST_CASE("mutated URDFs: a model or an error with a message, never a crash") {
  std::ifstream f(std::string(GW_SOURCE_DIR) + "/board/hands/allegro_hand_v4_right.urdf");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string urdf = ss.str();
  REQUIRE(!urdf.empty());
  std::mt19937 rng(2016);
  auto model = std::make_unique<HandModel>();
  int rejected = 0;
  for (int i = 0; i < 1500; ++i) {
    const std::string m = testing::Mutate(urdf, rng);
    const Status s = HandModel::Parse(m, *model);
    if (!s.ok()) {
      ++rejected;
      CHECK(std::string(s.message()).size() > 0);
    } else {
      CHECK(model->num_actuated() <= kMaxJoints);
    }
  }
  CHECK(rejected > 100);  // the mutations do break the file
}

}  // namespace
}  // namespace gw
