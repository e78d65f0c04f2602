// calibrate's pure parts against analytic truth: the outlier rule, the quaternion average, the
// rig.yaml text edit (every other byte kept) and the atomic replace with its .bak.
#include "host/calibrate_job.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <doctest/doctest.h>

#include "config/yaml_config.h"
#include "recording/session_text.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d Pose(const Eigen::Vector3d& axis, double deg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  p.translation() = t;
  return p;
}

double Deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle() * 180.0 / kPi;
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

const char* kRig =
    "# the rig of cell 3\n"
    "base_link: hand_base   # the URDF's root\n"
    "fingertip_links: [thumb_tip, index_tip]\n"
    "palm_link: palm\n"
    "# camera <- hand base, row-major 4x4 (metres)\n"
    "camera_T_base: [0, -1, 0, 0.1,\n"
    "                1, 0, 0, -0.2,\n"
    "                0, 0, 1, 0.65,\n"
    "                0, 0, 0, 1]   # measured by hand\n"
    "extra_key: 7\n";

}  // namespace

TEST_CASE("RejectPoseOutliers: noisy poses kept, a 10 mm and a 3 deg frame rejected") {
  const Eigen::Isometry3d truth = Pose({1, 2, 3}, 40.0, {0.1, -0.05, 0.7});
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d w(n(rng), n(rng), n(rng));
    Eigen::Isometry3d p = truth;
    p.linear() = Eigen::AngleAxisd(0.02 * kPi / 180.0 * w.norm(), w.normalized()).toRotationMatrix() * p.linear();
    p.translation() += 0.0003 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    poses.push_back(p);
  }
  poses[4].translation() += Eigen::Vector3d(0.0, 0.010, 0.0);
  poses[11].linear() = Eigen::AngleAxisd(3.0 * kPi / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix() * poses[11].linear();
  const std::vector<bool> out = gw::host::RejectPoseOutliers(poses);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CAPTURE(i);
    CHECK(out[i] == (i == 4 || i == 11));
  }
  std::vector<Eigen::Isometry3d> kept;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (!out[i]) kept.push_back(poses[i]);
  const Eigen::Isometry3d mean = gw::host::AveragePoses(kept);
  CHECK((mean.translation() - truth.translation()).norm() < 0.0003);
  CHECK(Deg(mean.linear(), truth.linear()) < 0.02);
  const auto spread = gw::host::PoseSpread(kept, mean);
  for (int a = 3; a < 6; ++a) CHECK(spread(a) == doctest::Approx(0.0003).epsilon(0.5));
}

TEST_CASE("AveragePoses: the quaternion average of rotations +-a about one axis is the middle, q and -q alike") {
  const Eigen::Vector3d axis(0.3, -1.0, 0.2);
  const Eigen::Isometry3d mid = Pose(axis, 170.0, {0, 0, 1});  // near 180 deg: q's sign flips
  std::vector<Eigen::Isometry3d> poses;
  for (double a : {-8.0, 8.0, -3.0, 3.0}) {
    Eigen::Isometry3d p = mid;
    p.linear() = Eigen::AngleAxisd(a * kPi / 180.0, axis.normalized()).toRotationMatrix() * mid.linear();
    poses.push_back(p);
  }
  const Eigen::Isometry3d mean = gw::host::AveragePoses(poses);
  CHECK(Deg(mean.linear(), mid.linear()) < 1e-9);
}

TEST_CASE("MinBoardTags: half the board (at least 2), one for a one-tag board") {
  gw::calib::MarkerBoard b;
  b.tag_count = 1;
  CHECK(gw::host::MinBoardTags(b) == 1);
  b.tag_count = 4;
  CHECK(gw::host::MinBoardTags(b) == 2);
  b.tag_count = 2;
  CHECK(gw::host::MinBoardTags(b) == 2);
  b.tag_count = 9;
  CHECK(gw::host::MinBoardTags(b) == 5);
}

TEST_CASE("ReplaceCameraTBase: only the matrix changes; comments, other keys and the line after ] kept") {
  const Eigen::Isometry3d p = Pose({0, 0, 1}, 30.0, {0.123456789, -0.2, 0.8});
  const auto out = gw::host::ReplaceCameraTBase(kRig, p.matrix());
  REQUIRE(out.ok());
  const std::string text = *out;
  const std::string before(kRig);
  const std::size_t a = before.find("camera_T_base: [") + 15, b = before.find(']', a) + 1;
  // Everything outside [ ... ] byte for byte.
  CHECK(text.substr(0, a) == before.substr(0, a));
  CHECK(text.substr(text.find(']', a) + 1) == before.substr(b));
  const auto rig = gw::rec::ParseRigYaml(text);
  REQUIRE(rig.ok());
  CHECK(rig->camera_T_base.isApprox(p.matrix(), 1e-9));
  CHECK(rig->fingertip_links.size() == 2);
  // CRLF files keep CRLF.
  std::string crlf;
  for (char c : before) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const auto out2 = gw::host::ReplaceCameraTBase(crlf, p.matrix());
  REQUIRE(out2.ok());
  for (std::size_t i = 0; i < out2->size(); ++i)
    if ((*out2)[i] == '\n') REQUIRE((i > 0 && (*out2)[i - 1] == '\r'));
}

TEST_CASE("ReplaceCameraTBase refuses what it cannot edit safely") {
  const Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  auto err = [&](const std::string& t) {
    const auto r = gw::host::ReplaceCameraTBase(t, m);
    return r.ok() ? std::string() : std::string(r.status().message());
  };
  const std::string head = "base_link: b\nfingertip_links: [t]\npalm_link: p\n";
  CHECK(err(head).find("camera_T_base") != std::string::npos);  // missing: not a rig.yaml
  std::string block = head + "camera_T_base:\n";
  for (int i = 0; i < 16; ++i) block += std::string("  - ") + (i % 5 == 0 ? "1" : "0") + "\n";
  CHECK(err(block).find("flow sequence") != std::string::npos);  // valid YAML, but not [ ... ]
  CHECK(err(head + "camera_T_base: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\ncamera_T_base: [1]\n").size() > 0);
  CHECK(!gw::host::ReplaceCameraTBase(head + "camera_T_base: [1,0,0,0, 0,1,0,0, # x\n 0,0,1,0, 0,0,0,1]\n", m).ok());
  CHECK(err(head + "camera_T_base: [1,0,0,0, 0,1,0,0, # x\n 0,0,1,0, 0,0,0,1]\n").find("comment") != std::string::npos);
  CHECK(err("not: [yaml").size() > 0);
}

TEST_CASE("ReplaceFileKeepingBackup: new text in place, the old one as .bak, no temporary left, mode kept") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("gw_calibrate_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "rig.yaml").string();
  { std::ofstream(path) << kRig; }
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  REQUIRE(gw::host::ReplaceFileKeepingBackup(path, "new\n", kRig).ok());
  CHECK(Slurp(path) == "new\n");
  CHECK(Slurp(path + ".bak") == kRig);
  CHECK((fs::status(path).permissions() & fs::perms::all) ==
        (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 2);
  // A file that is not there: an error, nothing created.
  CHECK(!gw::host::ReplaceFileKeepingBackup((dir / "none.yaml").string(), "x", "y").ok());
  CHECK(!fs::exists(dir / "none.yaml.bak"));
  fs::remove_all(dir);
}

TEST_CASE("ReplaceCameraTBase: a graspwatch.yaml's hand.camera_T_base, indented, its comment kept") {
  const std::string cfg =
      "# deployment\n"
      "hand:\n"
      "  palm: palm\n"
      "  camera_T_base: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]  # Eq. 3\n"
      "camera:\n"
      "  fx: 525  # px\n";
  const Eigen::Isometry3d p = Pose({1, 1, 0}, 25.0, {0.01, 0.02, 0.9});
  const auto out = gw::host::ReplaceCameraTBase(cfg, p.matrix(), "graspwatch.yaml");
  REQUIRE_MESSAGE(out.ok(), out.status().message());
  const std::size_t a = cfg.find('['), b = cfg.find(']') + 1;
  CHECK(out->substr(0, a) == cfg.substr(0, a));
  CHECK(out->substr(out->find(']') + 1) == cfg.substr(b));
  const auto parsed = gw::ParseConfig(*out, ".", gw::DefaultDeploymentConfig(""));
  REQUIRE(parsed.ok());
  CHECK(parsed->pipeline.camera_T_base.matrix().cast<double>().isApprox(p.matrix(), 1e-6));
  // The continuation rows line up under the '[' of the indented key.
  const std::size_t column = cfg.find('[') - cfg.rfind('\n', cfg.find('['));  // 1 past the '['
  CHECK(out->find("\n" + std::string(column, ' ') + "0.") != std::string::npos);
  // A graspwatch.yaml without the key: nothing to replace (the built-in default is not in the text).
  const auto none = gw::host::ReplaceCameraTBase("hand:\n  palm: palm\n", p.matrix(), "graspwatch.yaml");
  REQUIRE(!none.ok());
  CHECK(std::string(none.status().message()).find("no camera_T_base key under hand:") != std::string::npos);
}
