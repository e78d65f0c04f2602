// The marker board end to end: the simulator draws the board's tags with their family's real
// bits (libapriltag's tables), libapriltag detects them, calibration/board_pose estimates
// camera_T_board; checked against the pose the board was drawn at.
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "calibration/board_pose.h"
#include "markerboard/apriltag_detector.h"
#include "markerboard/board_yaml.h"
#include "sim/kinect_noise.h"
#include "sim/marker_render.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

gw::calib::MarkerBoard ExampleBoard() {
  const auto b = gw::board::LoadBoardYaml(std::string(GW_SOURCE_DIR) + "/board/boards/hand_base_4tags.yaml");
  REQUIRE(b.ok());
  return *b;
}

std::vector<gw::calib::TagPattern> Patterns(const gw::calib::MarkerBoard& b) {
  std::vector<gw::calib::TagPattern> out;
  for (std::size_t i = 0; i < b.tag_count; ++i) {
    const auto p = gw::board::AprilTagPattern(b.family, b.tags[i].id);
    REQUIRE(p.ok());
    out.push_back(*p);
  }
  return out;
}

Eigen::Isometry3d Pose(double distance, double tilt_deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(tilt_deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  t.translation() = offset + Eigen::Vector3d(0, 0, distance);
  return t;
}

struct Rendered {
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint16_t> depth;
};

Rendered Render(const gw::Intrinsics& k, const gw::calib::MarkerBoard& b, const std::vector<gw::calib::TagPattern>& p,
                const Eigen::Isometry3d& pose, std::uint32_t seed) {
  Rendered r;
  r.rgb.assign(3u * k.width * k.height, 120);  // a grey background
  r.depth.assign(static_cast<std::size_t>(k.width) * k.height, 0);
  gw::sim::MarkerBoardScene s;
  s.board = b;
  s.patterns = p;
  s.camera_T_board = pose;
  s.seed = seed;
  REQUIRE(gw::sim::RenderMarkerBoard(k, s, r.rgb, r.depth, 1000.0f).ok());
  return r;
}

}  // namespace

TEST_CASE("AprilTagPattern: tag36h11's layout (black border, white ring, 36 data bits)") {
  const auto p = gw::board::AprilTagPattern(gw::calib::TagFamily::kTag36h11, 0);
  REQUIRE(p.ok());
  CHECK(p->width_at_border == 8);
  CHECK(p->total_width == 10);
  CHECK(p->min_coord == -1);
  int border_black = 0, ring_white = 0, data_white = 0;
  for (int y = -1; y <= 8; ++y) {
    for (int x = -1; x <= 8; ++x) {
      const bool outer = x == -1 || y == -1 || x == 8 || y == 8;
      const bool border = !outer && (x == 0 || y == 0 || x == 7 || y == 7);
      if (outer) ring_white += p->White(x, y);
      else if (border) border_black += !p->White(x, y);
      else data_white += p->White(x, y);
    }
  }
  CHECK(ring_white == 36);
  CHECK(border_black == 28);
  CHECK(data_white > 0);
  CHECK(data_white < 36);
  CHECK(!gw::board::AprilTagPattern(gw::calib::TagFamily::kTag36h11, 587).ok());
}

TEST_CASE("rendered board: libapriltag finds every tag; corners and pose match the drawn pose") {
  const gw::Intrinsics k;
  const gw::calib::MarkerBoard b = ExampleBoard();
  const auto patterns = Patterns(b);
  auto det = gw::board::AprilTagDetector::Create(b.family);
  REQUIRE(det.ok());
  struct Case { double distance, tilt; Eigen::Vector3d axis, offset; double pos_tol_m, rot_tol_deg; };
  const Case cases[] = {{0.5, 20.0, {1, 0, 0}, {0.03, -0.02, 0}, 0.003, 1.0},
                        {0.5, 35.0, {1, 1, 0}, {-0.05, 0.03, 0}, 0.003, 1.0},
                        {0.8, 25.0, {0, 1, 0.2}, {0.06, 0.04, 0}, 0.005, 1.5},
                        {1.0, 15.0, {1, -1, 0}, {-0.04, 0.02, 0}, 0.008, 2.0}};
  std::uint32_t seed = 1;
  for (const Case& c : cases) {
    const Eigen::Isometry3d truth = Pose(c.distance, c.tilt, c.axis, c.offset);
    const Rendered r = Render(k, b, patterns, truth, seed++);
    std::vector<gw::calib::TagDetection> tags;
    REQUIRE((*det)->DetectRgb(r.rgb, k.width, k.height, tags).ok());
    REQUIRE(tags.size() == 4);
    // Corners against the analytic projection of the drawn board.
    Eigen::Vector2d bias = Eigen::Vector2d::Zero();
    double sq = 0.0;
    for (const auto& t : tags) {
      const int i = gw::calib::FindBoardTag(b, t.id);
      REQUIRE(i >= 0);
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector3d p = truth * (b.tags[i].board_T_tag * gw::calib::TagCorner(b.tag_size, j));
        const Eigen::Vector2d e = t.corners[j] - gw::calib::ProjectPinhole(k, p);
        bias += e / 16.0;
        sq += e.squaredNorm() / 16.0;
      }
    }
    const auto pose = gw::calib::EstimateBoardPose(k, b, tags);
    REQUIRE(pose.ok());
    const gw::calib::DepthView view{r.depth, 1000.0f};
    const auto with_depth = gw::calib::EstimateBoardPose(k, b, tags, {}, &view);
    REQUIRE(with_depth.ok());
    const double pos = (pose->camera_T_board.translation() - truth.translation()).norm();
    const double pos_d = (with_depth->camera_T_board.translation() - truth.translation()).norm();
    const double rot = Eigen::AngleAxisd(pose->camera_T_board.linear() * truth.linear().transpose()).angle() * 180 / kPi;
    const double sig = std::sqrt(pose->covariance.block<3, 3>(3, 3).trace());
    MESSAGE("at ", c.distance, " m, tilt ", c.tilt, " deg: corner RMS ", std::sqrt(sq), " px (bias ", bias.x(), ", ",
            bias.y(), "), position error ", pos * 1000, " mm (predicted sigma ", sig * 1000, " mm), with depth plane ",
            pos_d * 1000, " mm, rotation error ", rot, " deg, reprojection RMS ", pose->rms_px, " px");
    CHECK(std::sqrt(sq) < 0.3);
    CHECK(bias.norm() < 0.1);
    CHECK(pos < c.pos_tol_m);
    CHECK(pos_d < c.pos_tol_m);
    CHECK(rot < c.rot_tol_deg);
    const Eigen::Isometry3d base = gw::calib::CameraTBase(*pose, b);
    CHECK((base.translation() - (truth * b.board_T_base).translation()).norm() < c.pos_tol_m + 0.002);
  }
}

// The optics' blur and the exposure. A step edge blurred by a Gaussian of sigma px rises from
// 10 % to 90 % over 2.563 sigma_eff (2 x 1.2816), sigma_eff^2 = sigma^2 + the 4x4 supersampling
// box's variance (15/192 px^2). Measured on the first falling (white -> black) tag edge of the
// middle row of a fronto-parallel board at 0.3 m (cells ~9 px: the edges do not interact), no
// noise. The white and black levels are the plateaus the image shows. Then a blurred, dimmer
// board with noise is still found and solved.
TEST_CASE("rendered board: blur widens a tag edge as a Gaussian PSF; exposure levels; still found and solved") {
  const gw::Intrinsics k;
  const gw::calib::MarkerBoard b = ExampleBoard();
  const auto patterns = Patterns(b);
  const Eigen::Isometry3d near = Pose(0.3, 0.0, {1, 0, 0}, {0.0, 0.0, 0});
  auto render = [&](double sigma, std::uint8_t white, std::uint8_t black, double noise, const Eigen::Isometry3d& pose) {
    std::vector<std::uint8_t> rgb(3u * k.width * k.height, 120);
    gw::sim::MarkerBoardScene s;
    s.board = b;
    s.patterns = patterns;
    s.camera_T_board = pose;
    s.noise_grey = noise;
    s.blur_sigma = sigma;
    s.white = white;
    s.black = black;
    REQUIRE(gw::sim::RenderMarkerBoard(k, s, rgb).ok());
    return rgb;
  };
  int v = k.height / 2;
  const auto sharp = render(0.0, 200, 40, 0.0, near);
  auto at = [&](const std::vector<std::uint8_t>& img, int u) {
    return static_cast<double>(img[3u * (static_cast<std::size_t>(v) * k.width + u)]);
  };
  // The first edge from the left where 6 px of white are followed by 6 px of black, on the first
  // row below the middle that has one (the middle row runs between the tags).
  int edge = -1;
  for (v = k.height / 2; v < k.height && edge < 0; ++v) {
    for (int u = 6; u + 7 < k.width && edge < 0; ++u) {
      bool ok = true;
      for (int i = 1; i <= 6; ++i) ok = ok && at(sharp, u - i) >= 199.0 && at(sharp, u + i) <= 41.0;
      if (ok) edge = u;
    }
  }
  --v;  // the row the edge was found on
  REQUIRE(edge > 0);
  CHECK(at(sharp, edge - 4) == doctest::Approx(200.0).epsilon(0.005));  // the exposure's white
  CHECK(at(sharp, edge + 4) == doctest::Approx(40.0).epsilon(0.03));    // and black
  for (const double sigma : {1.0, 2.0}) {
    const auto img = render(sigma, 200, 40, 0.0, near);
    const double w = at(img, edge - 8), bl = at(img, edge + 8);  // this edge's plateaus
    double hi = -1, lo = -1;
    for (int u = edge - 8; u < edge + 8; ++u) {
      const double f = (at(img, u) - bl) / (w - bl), g = (at(img, u + 1) - bl) / (w - bl);
      if (hi < 0 && f >= 0.9 && g < 0.9) hi = u + (f - 0.9) / (f - g);
      if (lo < 0 && f >= 0.1 && g < 0.1) lo = u + (f - 0.1) / (f - g);
    }
    REQUIRE(hi > 0);
    REQUIRE(lo > 0);
    const double want = 2.563 * std::sqrt(sigma * sigma + 15.0 / 192.0);
    MESSAGE("blur sigma ", sigma, " px: 10-90 % edge width ", lo - hi, " px (Gaussian: ", want, ")");
    CHECK(lo - hi == doctest::Approx(want).epsilon(0.15));
  }
  // Blurred (1.0 px), dimmer (white 170, black 60) and noisy, at 0.8 m: every tag found, the pose
  // within the sharp board's tolerance at that distance (the cases above: 5 mm, 1.5 deg).
  const Eigen::Isometry3d truth = Pose(0.8, 25.0, {0, 1, 0.2}, {0.06, 0.04, 0});
  const auto img = render(1.0, 170, 60, 2.0, truth);
  auto det = gw::board::AprilTagDetector::Create(b.family);
  REQUIRE(det.ok());
  std::vector<gw::calib::TagDetection> tags;
  REQUIRE((*det)->DetectRgb(img, k.width, k.height, tags).ok());
  CHECK(tags.size() == 4);
  const auto pose = gw::calib::EstimateBoardPose(k, b, tags);
  REQUIRE(pose.ok());
  const double pos = (pose->camera_T_board.translation() - truth.translation()).norm();
  const double rot = Eigen::AngleAxisd(pose->camera_T_board.linear() * truth.linear().transpose()).angle() * 180 / kPi;
  MESSAGE("blurred board at 0.8 m: position error ", pos * 1000, " mm, rotation ", rot, " deg, RMS ", pose->rms_px, " px");
  CHECK(pos < 0.005);
  CHECK(rot < 1.5);
}

TEST_CASE("a single tagStandard41h12 tag is drawn and found") {
  const gw::Intrinsics k;
  gw::calib::MarkerBoard b;
  b.family = gw::calib::TagFamily::kTagStandard41h12;
  b.tag_size = 0.05;
  b.tag_count = 1;
  b.tags[0].id = 1234;
  const auto patterns = Patterns(b);
  CHECK(patterns[0].total_width == 9);
  CHECK(patterns[0].min_coord == -2);
  auto det = gw::board::AprilTagDetector::Create(b.family);
  REQUIRE(det.ok());
  const Eigen::Isometry3d truth = Pose(0.5, 20.0, {0, 1, 0}, {0.02, 0.01, 0});
  const Rendered r = Render(k, b, patterns, truth, 9);
  std::vector<gw::calib::TagDetection> tags;
  REQUIRE((*det)->DetectRgb(r.rgb, k.width, k.height, tags).ok());
  REQUIRE(tags.size() == 1);
  CHECK(tags[0].id == 1234);
  const gw::calib::DepthView view{r.depth, 1000.0f};
  const auto pose = gw::calib::EstimateBoardPose(k, b, tags, {}, &view);
  REQUIRE(pose.ok());
  CHECK(pose->used_depth_plane);
  const double pos = (pose->camera_T_board.translation() - truth.translation()).norm();
  const double rot = Eigen::AngleAxisd(pose->camera_T_board.linear() * truth.linear().transpose()).angle() * 180 / kPi;
  MESSAGE("single 41h12 tag at 0.5 m with depth plane: position error ", pos * 1000, " mm, rotation error ", rot, " deg");
  CHECK(pos < 0.004);
  CHECK(rot < 3.0);
}

TEST_CASE("a single tag nearly fronto-parallel: the depth plane (Kinect noise) picks the right minimum") {
  const gw::Intrinsics k;
  gw::calib::MarkerBoard b;
  b.tag_size = 0.04;
  b.tag_count = 1;
  b.tags[0].id = 5;
  const auto patterns = Patterns(b);
  auto det = gw::board::AprilTagDetector::Create(b.family);
  REQUIRE(det.ok());
  gw::sim::KinectNoise kinect;  // the simulator's Kinect v1 model, depth_scale 5000
  int trials = 0, image_wrong = 0, depth_wrong = 0;
  double worst_depth_deg = 0.0;
  for (int t = 0; t < 12; ++t) {
    const Eigen::Isometry3d truth = Pose(1.0, 12.0, {std::cos(t), std::sin(t), 0}, {0.08, -0.04, 0});
    Rendered r;
    r.rgb.assign(3u * k.width * k.height, 120);
    r.depth.assign(static_cast<std::size_t>(k.width) * k.height, 0);
    gw::sim::MarkerBoardScene s;
    s.board = b;
    s.patterns = patterns;
    s.camera_T_board = truth;
    s.plate_margin = 0.02;
    s.seed = 100 + t;
    REQUIRE(gw::sim::RenderMarkerBoard(k, s, r.rgb, r.depth, 5000.0f).ok());
    std::vector<float> ideal(r.depth.size());
    for (std::size_t i = 0; i < ideal.size(); ++i) ideal[i] = r.depth[i] / 5000.0f;
    std::vector<std::uint16_t> noisy(r.depth.size());
    REQUIRE(kinect.Apply(ideal, {}, k, 7, static_cast<std::uint32_t>(t), noisy).ok());
    std::vector<gw::calib::TagDetection> tags;
    REQUIRE((*det)->DetectRgb(r.rgb, k.width, k.height, tags).ok());
    REQUIRE(tags.size() == 1);
    ++trials;
    const auto image_only = gw::calib::EstimateBoardPose(k, b, tags);
    const gw::calib::DepthView view{noisy, 5000.0f};
    const auto with_depth = gw::calib::EstimateBoardPose(k, b, tags, {}, &view);
    REQUIRE(image_only.ok());
    REQUIRE(with_depth.ok());
    CHECK(with_depth->used_depth_plane);
    const auto deg = [&](const Eigen::Isometry3d& e) {
      return Eigen::AngleAxisd(e.linear() * truth.linear().transpose()).angle() * 180 / kPi;
    };
    if (deg(image_only->camera_T_board) > 8.0) ++image_wrong;
    if (deg(with_depth->camera_T_board) > 8.0) ++depth_wrong;
    worst_depth_deg = std::max(worst_depth_deg, deg(with_depth->camera_T_board));
  }
  MESSAGE("one 40 mm tag at 1 m, tilted 12 deg, ", trials, " poses: image-only picks the mirrored pose ", image_wrong,
          " times, with the Kinect depth plane ", depth_wrong, " times (worst rotation error ", worst_depth_deg, " deg)");
  CHECK(depth_wrong == 0);
}

TEST_CASE("detector and renderer refuse bad input") {
  auto det = gw::board::AprilTagDetector::Create(gw::calib::TagFamily::kTag36h11);
  REQUIRE(det.ok());
  std::vector<gw::calib::TagDetection> tags;
  std::vector<std::uint8_t> img(100);
  CHECK((*det)->Detect(img, 20, 20, tags).code() == gw::StatusCode::kInvalidArgument);
  CHECK((*det)->Detect(img, 10, 10, tags).ok());
  CHECK(tags.empty());
  gw::board::AprilTagOptions o;
  o.max_hamming = 4;
  CHECK(!gw::board::AprilTagDetector::Create(gw::calib::TagFamily::kTag36h11, o).ok());
  const gw::Intrinsics k;
  gw::sim::MarkerBoardScene s;
  s.board = ExampleBoard();
  std::vector<std::uint8_t> rgb(3u * k.width * k.height);
  CHECK(gw::sim::RenderMarkerBoard(k, s, rgb).code() == gw::StatusCode::kInvalidArgument);  // no patterns
}
