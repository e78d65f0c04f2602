#include "calibration/board_pose.h"

#include <cmath>
#include <cstring>
#include <vector>

#include <doctest/doctest.h>

#include "core/alloc_counter.h"
#include "tracking/rng.h"

namespace {

using gw::calib::BoardPose;
using gw::calib::MarkerBoard;
using gw::calib::TagDetection;

constexpr double kPi = 3.14159265358979323846;

// The example board (board/boards/hand_base_4tags.yaml): four 40 mm tags, centres 70 mm apart.
MarkerBoard FourTags() {
  MarkerBoard b;
  b.tag_size = 0.04;
  b.tag_count = 4;
  const double xy[4][2] = {{-0.035, -0.035}, {0.035, -0.035}, {0.035, 0.035}, {-0.035, 0.035}};
  for (int i = 0; i < 4; ++i) {
    b.tags[i].id = i;
    b.tags[i].board_T_tag.translation() << xy[i][0], xy[i][1], 0.0;
  }
  b.board_T_base.translation() << 0.0, 0.05, 0.02;
  return b;
}

MarkerBoard OneTag() {
  MarkerBoard b;
  b.tag_size = 0.04;
  b.tag_count = 1;
  b.tags[0].id = 5;
  return b;
}

Eigen::Isometry3d Pose(double distance, double tilt_deg, const Eigen::Vector3d& axis,
                       const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(tilt_deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  t.translation() = offset + Eigen::Vector3d(0, 0, distance);
  return t;
}

// Analytic truth: each corner projected through the pinhole, plus N(0, sigma²) per coordinate.
std::vector<TagDetection> Observe(const gw::Intrinsics& k, const MarkerBoard& b, const Eigen::Isometry3d& c_T_b,
                                  double sigma, gw::Pcg32* rng) {
  std::vector<TagDetection> out;
  for (std::size_t i = 0; i < b.tag_count; ++i) {
    TagDetection d;
    d.id = b.tags[i].id;
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d p = c_T_b * (b.tags[i].board_T_tag * gw::calib::TagCorner(b.tag_size, j));
      d.corners[j] = gw::calib::ProjectPinhole(k, p);
      if (rng) d.corners[j] += sigma * Eigen::Vector2d(rng->Normal(), rng->Normal());
    }
    out.push_back(d);
  }
  return out;
}

double AngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle() * 180.0 / kPi;
}

// Depth of the board's plane (unbounded) at every pixel, millimetres; the board faces the camera.
std::vector<std::uint16_t> PlaneDepth(const gw::Intrinsics& k, const Eigen::Isometry3d& c_T_b, double noise_m,
                                      gw::Pcg32* rng) {
  const Eigen::Vector3d n = c_T_b.linear().col(2);
  const double d = n.dot(c_T_b.translation());
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(k.width) * k.height);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double z = d / n.dot(ray);
      if (rng) z += noise_m * rng->Normal();
      depth[static_cast<std::size_t>(v) * k.width + u] = static_cast<std::uint16_t>(std::lround(z * 1000.0));
    }
  }
  return depth;
}

}  // namespace

TEST_CASE("noise-free corners give the pose back exactly, and camera_T_base is C_T_MA · MA_T_FA (Eq. 3)") {
  const gw::Intrinsics k;
  const MarkerBoard b = FourTags();
  const Eigen::Isometry3d truth = Pose(0.7, 35.0, {1, 0.5, 0.2}, {0.05, -0.03, 0});
  const auto tags = Observe(k, b, truth, 0.0, nullptr);
  const auto r = gw::calib::EstimateBoardPose(k, b, tags);
  REQUIRE(r.ok());
  CHECK((r->camera_T_board.matrix() - truth.matrix()).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(r->rms_px < 1e-8);
  CHECK(r->corner_count == 16);
  const Eigen::Isometry3d base = gw::calib::CameraTBase(*r, b);
  CHECK((base.matrix() - (truth * b.board_T_base).matrix()).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("noisy corners (sigma 0.3 px): the four-tag board within stated tolerances at 0.5 / 0.8 / 1.2 m") {
  const gw::Intrinsics k;
  const MarkerBoard b = FourTags();
  // Tolerances: the worst position and rotation error over 50 seeded trials each, tilted 25 deg
  // (a 110 mm board: the distance along the line of sight is the weak direction).
  struct Case { double distance, pos_tol_m, rot_tol_deg; };
  const Case cases[] = {{0.5, 0.003, 1.5}, {0.8, 0.007, 2.5}, {1.2, 0.020, 4.0}};
  gw::Pcg32 rng(19);
  for (const Case& cs : cases) {
    double worst_pos = 0.0, worst_rot = 0.0, mean_rms = 0.0, pos_sq = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Isometry3d truth = Pose(cs.distance, 25.0, {std::cos(trial), std::sin(trial), 0.3}, {0.04, 0.02, 0});
      const auto tags = Observe(k, b, truth, 0.3, &rng);
      const auto r = gw::calib::EstimateBoardPose(k, b, tags);
      REQUIRE(r.ok());
      const double pos = (r->camera_T_board.translation() - truth.translation()).norm();
      worst_pos = std::max(worst_pos, pos);
      pos_sq += pos * pos / 50.0;
      worst_rot = std::max(worst_rot, AngleDeg(r->camera_T_board.linear(), truth.linear()));
      mean_rms += r->rms_px / 50.0;
    }
    MESSAGE("distance ", cs.distance, " m: RMS position error ", std::sqrt(pos_sq) * 1000, " mm, worst ",
            worst_pos * 1000, " mm, worst rotation error ",
            worst_rot, " deg, mean RMS ", mean_rms, " px");
    CHECK(worst_pos < cs.pos_tol_m);
    CHECK(worst_rot < cs.rot_tol_deg);
    // E|e|² per corner = 2σ² (2N − 6) / 2N for N = 16 corners and 6 parameters.
    CHECK(mean_rms == doctest::Approx(0.3 * std::sqrt(2.0 * (32.0 - 6.0) / 32.0)).epsilon(0.1));
  }
}

TEST_CASE("the covariance's sigma matches the empirical spread over repeated noisy trials") {
  const gw::Intrinsics k;
  const MarkerBoard b = FourTags();
  const Eigen::Isometry3d truth = Pose(0.8, 30.0, {1, 1, 0}, {0.03, 0.01, 0});
  gw::Pcg32 rng(7);
  const int trials = 400;
  Eigen::Matrix<double, 6, 1> sum_sq = Eigen::Matrix<double, 6, 1>::Zero(), sum_pred = sum_sq;
  for (int i = 0; i < trials; ++i) {
    const auto r = gw::calib::EstimateBoardPose(k, b, Observe(k, b, truth, 0.5, &rng));
    REQUIRE(r.ok());
    Eigen::Matrix<double, 6, 1> e;
    const Eigen::AngleAxisd w(r->camera_T_board.linear() * truth.linear().transpose());
    e.head<3>() = w.angle() * w.axis();  // R_est = Exp(ω) R_true
    e.tail<3>() = r->camera_T_board.translation() - truth.translation();
    sum_sq += e.cwiseAbs2();
    sum_pred += r->covariance.diagonal().cwiseSqrt();
  }
  for (int a = 0; a < 6; ++a) {
    const double empirical = std::sqrt(sum_sq(a) / trials), predicted = sum_pred(a) / trials;
    MESSAGE("axis ", a, ": empirical sigma ", empirical, ", predicted ", predicted, ", ratio ", predicted / empirical);
    CHECK(predicted / empirical > 0.5);
    CHECK(predicted / empirical < 2.0);
  }
}

TEST_CASE("a single tag seen nearly fronto-parallel has two minima that both reproject within noise") {
  const gw::Intrinsics k;
  const MarkerBoard b = OneTag();
  const Eigen::Isometry3d truth = Pose(1.0, 12.0, {0, 1, 0}, {0.1, 0.05, 0});
  // Noise-free: the truth is one minimum (exactly); the other reprojects within a fraction of a
  // pixel (perspective breaks the tie only slightly for a 21 px tag).
  const auto exact = gw::calib::EstimateBoardPose(k, b, Observe(k, b, truth, 0.0, nullptr));
  REQUIRE(exact.ok());
  CHECK((exact->camera_T_board.matrix() - truth.matrix()).cwiseAbs().maxCoeff() < 1e-6);
  MESSAGE("noise-free: the mirrored minimum reprojects with RMS ", exact->alternative_rms_px, " px, ",
          AngleDeg(exact->alternative.linear(), truth.linear()), " deg from the truth");
  CHECK(exact->alternative_rms_px < 0.2);
  CHECK(AngleDeg(exact->alternative.linear(), truth.linear()) > 10.0);
  // With 0.3 px noise: both minima reproject within the noise.
  gw::Pcg32 rng(3);
  const auto tags = Observe(k, b, truth, 0.3, &rng);
  const auto r = gw::calib::EstimateBoardPose(k, b, tags);
  REQUIRE(r.ok());
  MESSAGE("best RMS ", r->rms_px, " px, alternative RMS ", r->alternative_rms_px, " px, the two ",
          AngleDeg(r->camera_T_board.linear(), r->alternative.linear()), " deg apart");
  CHECK(r->rms_px < 0.6);
  CHECK(r->alternative_rms_px < 0.6);  // both explain the corners within the noise
  // Distinct poses: the tilt mirrored about the line of sight (about 2 x 12 deg apart).
  CHECK(AngleDeg(r->camera_T_board.linear(), r->alternative.linear()) > 10.0);
}

// The wrong one of the two minima was chosen: the rejected pose is nearer the truth. (Not an
// angle threshold: one 40 mm tag at 1 m is only good to ~2-12 deg even in the right minimum,
// and which side of a fixed threshold a trial falls on then depends on the last bits of the
// arithmetic: aarch64's fused multiply-adds moved one trial past 8 deg.)
// Both starts may also end in the same minimum (then there is no other to have chosen).
bool WrongMinimum(const gw::calib::BoardPose& p, const Eigen::Isometry3d& truth) {
  const bool distinct = std::isfinite(p.alternative_rms_px) &&
                        AngleDeg(p.camera_T_board.linear(), p.alternative.linear()) > 1.0;
  return distinct &&
         AngleDeg(p.camera_T_board.linear(), truth.linear()) > AngleDeg(p.alternative.linear(), truth.linear());
}

TEST_CASE("the multi-tag board and the depth plane pick the right minimum") {
  const gw::Intrinsics k;
  gw::Pcg32 rng(11);
  int single_wrong = 0, board_wrong = 0, depth_wrong = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    const Eigen::Isometry3d truth = Pose(1.0, 12.0, {std::cos(t), std::sin(t), 0}, {0.1, 0.05, 0});
    const MarkerBoard one = OneTag();
    const auto tags1 = Observe(k, one, truth, 0.3, &rng);
    const auto image_only = gw::calib::EstimateBoardPose(k, one, tags1);
    REQUIRE(image_only.ok());
    if (WrongMinimum(*image_only, truth)) ++single_wrong;

    const auto depth = PlaneDepth(k, truth, 0.002, &rng);
    const gw::calib::DepthView view{depth, 1000.0f};
    const auto with_depth = gw::calib::EstimateBoardPose(k, one, tags1, {}, &view);
    REQUIRE(with_depth.ok());
    CHECK(with_depth->used_depth_plane);
    if (WrongMinimum(*with_depth, truth)) ++depth_wrong;

    const MarkerBoard four = FourTags();
    const auto board = gw::calib::EstimateBoardPose(k, four, Observe(k, four, truth, 0.3, &rng));
    REQUIRE(board.ok());
    if (WrongMinimum(*board, truth)) ++board_wrong;
    CHECK(board->alternative_rms_px >= board->rms_px);  // the mirror fits the board worse (or is the same minimum)
  }
  MESSAGE("wrong minimum in ", trials, " trials: single tag ", single_wrong, ", single tag + depth plane ",
          depth_wrong, ", four-tag board ", board_wrong);
  CHECK(single_wrong > 0);  // the ambiguity is real: image-only picks the mirror sometimes
  CHECK(depth_wrong == 0);
  CHECK(board_wrong == 0);
}

TEST_CASE("the depth plane tightens the distance of a single small tag") {
  const gw::Intrinsics k;
  const MarkerBoard one = OneTag();
  gw::Pcg32 rng(5);
  double err_image = 0.0, err_depth = 0.0;
  const int trials = 30;
  for (int t = 0; t < trials; ++t) {
    const Eigen::Isometry3d truth = Pose(1.2, 30.0, {1, 0.3 * t, 0}, {0.05, 0, 0});
    const auto tags = Observe(k, one, truth, 0.5, &rng);
    const auto depth = PlaneDepth(k, truth, 0.002, &rng);
    const gw::calib::DepthView view{depth, 1000.0f};
    const auto a = gw::calib::EstimateBoardPose(k, one, tags);
    const auto d = gw::calib::EstimateBoardPose(k, one, tags, {}, &view);
    REQUIRE(a.ok());
    REQUIRE(d.ok());
    err_image += std::pow(a->camera_T_board.translation().z() - truth.translation().z(), 2) / trials;
    err_depth += std::pow(d->camera_T_board.translation().z() - truth.translation().z(), 2) / trials;
  }
  MESSAGE("z RMS error at 1.2 m, one 40 mm tag: image only ", std::sqrt(err_image) * 1000, " mm, with depth plane ",
          std::sqrt(err_depth) * 1000, " mm");
  CHECK(std::sqrt(err_depth) < 0.5 * std::sqrt(err_image));
}

TEST_CASE("degenerate input gives a clear status") {
  const gw::Intrinsics k;
  const MarkerBoard b = FourTags();
  const auto good = Observe(k, b, Pose(0.6, 10, {1, 0, 0}), 0.0, nullptr);
  const auto msg = [&](std::span<const TagDetection> tags, const gw::calib::DepthView* d = nullptr) {
    const auto r = gw::calib::EstimateBoardPose(k, b, tags, {}, d);
    REQUIRE(!r.ok());
    CHECK(r.status().code() == gw::StatusCode::kInvalidArgument);
    return std::string(r.status().message());
  };
  CHECK(msg({}).find("fewer than 4 corners") != std::string::npos);
  auto t = good;
  t[1].id = 42;
  CHECK(msg(t).find("tag 42 is not on the board") != std::string::npos);
  t = good;
  t[2].id = t[0].id;
  CHECK(msg(t).find("twice") != std::string::npos);
  t = good;
  t[3].corners[2].x() = std::nan("");
  CHECK(msg(t).find("non-finite") != std::string::npos);
  // One tag whose corners lie on a line (a tag seen edge-on).
  std::vector<TagDetection> line(1);
  line[0].id = 0;
  for (int i = 0; i < 4; ++i) line[0].corners[i] = {100.0 + 10 * i, 200.0 + 5 * i};
  CHECK(msg(line).find("collinear") != std::string::npos);
  std::vector<std::uint16_t> small(10);
  const gw::calib::DepthView view{small, 1000.0f};
  CHECK(msg(good, &view).find("depth") != std::string::npos);
  gw::Intrinsics bad = k;
  bad.fx = 0.0f;
  CHECK(!gw::calib::EstimateBoardPose(bad, b, good).ok());
}

TEST_CASE("EstimateBoardPose allocates nothing (with and without depth)") {
  const gw::Intrinsics k;
  const MarkerBoard b = FourTags();
  const Eigen::Isometry3d truth = Pose(0.8, 20, {0, 1, 0});
  gw::Pcg32 rng(1);
  const auto tags = Observe(k, b, truth, 0.3, &rng);
  const auto depth = PlaneDepth(k, truth, 0.002, &rng);
  const gw::calib::DepthView view{depth, 1000.0f};
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  const bool ok1 = gw::calib::EstimateBoardPose(k, b, tags).ok();
  const bool ok2 = gw::calib::EstimateBoardPose(k, b, tags, {}, &view).ok();
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok1);
  CHECK(ok2);
  CHECK(allocations == 0);
}
