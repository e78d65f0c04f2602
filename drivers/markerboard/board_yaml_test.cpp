#include "markerboard/board_yaml.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <doctest/doctest.h>

namespace {

const char* kGood = R"(family: tag36h11
tag_size: 0.04
tags:
  - id: 0
    position: [-0.035, -0.035, 0.0]
  - id: 7
    position: [0.035, 0.0, 0.001]
    rpy_deg: [0, 0, 90]
MA_T_FA:
  position: [0.0, 0.05, 0.02]
  rotation: [1, 0, 0, 0, 0, -1, 0, 1, 0]
)";

// The message of parsing `text` (which must fail).
std::string Error(const std::string& text) {
  const auto r = gw::board::ParseBoardYaml(text);
  REQUIRE(!r.ok());
  CHECK(r.status().code() == gw::StatusCode::kInvalidArgument);
  return r.status().message();
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("board.yaml: a good board") {
  const auto r = gw::board::ParseBoardYaml(kGood);
  REQUIRE(r.ok());
  CHECK(r->family == gw::calib::TagFamily::kTag36h11);
  CHECK(r->tag_size == 0.04);
  REQUIRE(r->tag_count == 2);
  CHECK(r->tags[1].id == 7);
  CHECK(r->tags[1].board_T_tag.translation().z() == 0.001);
  // rpy_deg yaw 90: x -> y.
  CHECK((r->tags[1].board_T_tag.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  CHECK(r->tags[0].board_T_tag.linear().isIdentity(0.0));
  CHECK(r->board_T_base.linear()(1, 2) == -1.0);
  CHECK(r->board_T_base.translation().y() == 0.05);
}

TEST_CASE("board.yaml: format and parse round trip, bit for bit") {
  const auto r = gw::board::ParseBoardYaml(kGood);
  REQUIRE(r.ok());
  const std::string text = gw::board::FormatBoardYaml(*r);
  const auto back = gw::board::ParseBoardYaml(text);
  REQUIRE(back.ok());
  CHECK(back->tags[1].board_T_tag.matrix() == r->tags[1].board_T_tag.matrix());
  CHECK(back->board_T_base.matrix() == r->board_T_base.matrix());
  CHECK(gw::board::FormatBoardYaml(*back) == text);
}

TEST_CASE("board.yaml: errors name the file, the line and the key") {
  const std::string g = kGood;
  CHECK(Error(Replace(g, "family: tag36h11", "family: tag25h9")) ==
        "board.yaml line 1: family: unknown 'tag25h9' (tag36h11 or tagStandard41h12)");
  CHECK(Error(Replace(g, "tag_size: 0.04", "tag_size: -0.04")) == "board.yaml line 2: tag_size: -0.04 m must be > 0 and <= 10");
  CHECK(Error(Replace(g, "tag_size: 0.04", "tag_size: 0")).find("line 2: tag_size") != std::string::npos);
  CHECK(Error(Replace(g, "tag_size: 0.04", "tag_size: .nan")).find("line 2: tag_size: '.nan' is not a finite") != std::string::npos);
  CHECK(Error(Replace(g, "id: 7", "id: 0")) == "board.yaml line 6: id: tag 0 listed twice (first at line 4)");
  CHECK(Error(Replace(g, "id: 7", "id: 587")) == "board.yaml line 6: id: 587 outside tag36h11's 0..586");
  CHECK(Error(Replace(g, "tag_size: 0.04\n", "tag_size: 0.04\ncolour: red\n")) == "board.yaml line 3: board: unknown key 'colour'");
  CHECK(Error(Replace(g, "tag_size: 0.04\n", "tag_size: 0.04\ntag_size: 0.05\n")) ==
        "board.yaml line 3: board: 'tag_size' given twice (first at line 2)");
  CHECK(Error(Replace(g, "    rpy_deg: [0, 0, 90]", "    rpy_deg: [0, 0, 90]\n    size: 3")) ==
        "board.yaml line 9: tags[1]: unknown key 'size'");
  CHECK(Error(Replace(g, "[1, 0, 0, 0, 0, -1, 0, 1, 0]", "[1, 0, 0, 0, 2, 0, 0, 0, 1]"))
            .find("line 11: rotation: not a rotation matrix") != std::string::npos);
  CHECK(Error(Replace(g, "[1, 0, 0, 0, 0, -1, 0, 1, 0]", "[1, 0, 0, 0, 1, 0, 0, 0, -1]"))
            .find("line 11: rotation: det -1: a reflection") != std::string::npos);
  CHECK(Error(Replace(g, "[1, 0, 0, 0, 0, -1, 0, 1, 0]", "[1, 0, 0]")) == "board.yaml line 11: rotation: expected a list of 9 numbers");
  CHECK(Error(Replace(g, "    rpy_deg: [0, 0, 90]", "    rpy_deg: [0, 0, 90]\n    rotation: [1,0,0,0,1,0,0,0,1]"))
            .find("not both") != std::string::npos);
  CHECK(Error(Replace(g, "position: [0.035, 0.0, 0.001]", "position: [0.035, x, 0.001]")) ==
        "board.yaml line 7: position: 'x' is not a finite number");
  CHECK(Error(Replace(g, "position: [0.035, 0.0, 0.001]", "position: [0.035, 0.0, 11]")) ==
        "board.yaml line 7: tags[1]: position 11 m outside -10..10");
  CHECK(Error(Replace(g, "MA_T_FA:", "MB_T_FA:")).find("unknown key 'MB_T_FA'") != std::string::npos);
  CHECK(Error(g.substr(0, g.find("MA_T_FA:"))).find("MA_T_FA missing") != std::string::npos);
  CHECK(Error("tags: [").find("board.yaml line") != std::string::npos);  // YAML syntax
  CHECK(Error("- 1\n- 2\n") == "board.yaml: expected a mapping of 'key: value' lines");
  CHECK(Error("family: tag36h11\ntag_size: 0.04\ntags: []\nMA_T_FA: {position: [0,0,0]}\n").find("1..64 tags") !=
        std::string::npos);
}

TEST_CASE("board.yaml: slightly rounded rotations are orthonormalised, and 64 tags is the limit") {
  const std::string g = Replace(kGood, "[1, 0, 0, 0, 0, -1, 0, 1, 0]", "[0.7071, -0.7071, 0, 0.7071, 0.7071, 0, 0, 0, 1]");
  const auto r = gw::board::ParseBoardYaml(g);
  REQUIRE(r.ok());
  const Eigen::Matrix3d m = r->board_T_base.linear();
  CHECK((m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(m(0, 0) == doctest::Approx(std::sqrt(0.5)).epsilon(1e-9));
  std::string many = "family: tagStandard41h12\ntag_size: 0.02\ntags:\n";
  for (int i = 0; i < 65; ++i) many += "  - {id: " + std::to_string(i) + ", position: [" + std::to_string(i * 0.03) + ", 0, 0]}\n";
  many += "MA_T_FA: {position: [0, 0, 0]}\n";
  CHECK(Error(many).find("1..64 tags") != std::string::npos);
}

TEST_CASE("board.yaml: the example board and the bounded reader") {
  const auto r = gw::board::LoadBoardYaml(std::string(GW_SOURCE_DIR) + "/board/boards/hand_base_4tags.yaml");
  REQUIRE(r.ok());
  CHECK(r->tag_count == 4);
  CHECK(r->tag_size == 0.04);
  CHECK(r->tags[2].board_T_tag.translation().isApprox(Eigen::Vector3d(0.035, 0.035, 0.0)));
  const auto missing = gw::board::LoadBoardYaml("/nonexistent/board.yaml");
  CHECK(missing.status().code() == gw::StatusCode::kUnavailable);
  const auto dir = gw::board::LoadBoardYaml(GW_SOURCE_DIR);
  CHECK(std::string(dir.status().message()).find("directory") != std::string::npos);
}
