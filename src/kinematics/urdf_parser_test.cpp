#include "kinematics/urdf_parser.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "kinematics/hand_model.h"

namespace gw {
namespace {

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

std::string ReadHand(const char* file) {
  std::ifstream f(std::string(GW_SOURCE_DIR) + "/board/hands/" + file);
  REQUIRE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

bool Contains(const Status& s, std::string_view what) {
  return std::string_view(s.message()).find(what) != std::string_view::npos;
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
  for (std::string_view p : parts) CHECK_MESSAGE(Contains(s, p), s.message(), " lacks ", p);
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
  CHECK_MESSAGE(Contains(s, "index_tipx"), s.message());
  CHECK(m.num_tips() == 1);

  const Status p = m.SetKeyLinks(good, "hand_palm");
  CHECK(p.code() == StatusCode::kInvalidArgument);
  CHECK_MESSAGE(Contains(p, "palm link 'hand_palm'"), p.message());

  const std::string_view seven[] = {"palm", "palm", "palm", "palm", "palm", "palm", "palm"};
  CHECK(m.SetKeyLinks(seven, "palm").code() == StatusCode::kResourceExhausted);
  CHECK(m.num_tips() == 1);
}

}  // namespace
}  // namespace gw
