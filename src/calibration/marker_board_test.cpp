#include "calibration/marker_board.h"

#include <cstring>

#include <doctest/doctest.h>

namespace {

gw::calib::MarkerBoard TwoTags() {
  gw::calib::MarkerBoard b;
  b.tag_size = 0.04;
  b.tag_count = 2;
  b.tags[0].id = 3;
  b.tags[1].id = 7;
  b.tags[1].board_T_tag.translation() << 0.06, 0.0, 0.0;
  return b;
}

}  // namespace

TEST_CASE("TagCorner follows AprilTag 3's order: counter-clockwise in the image, from the bottom left") {
  // A tag facing the camera with the identity rotation (tag frame = camera frame): image y down.
  const double s = 0.1;
  const Eigen::Vector3d c0 = gw::calib::TagCorner(s, 0), c1 = gw::calib::TagCorner(s, 1);
  const Eigen::Vector3d c2 = gw::calib::TagCorner(s, 2), c3 = gw::calib::TagCorner(s, 3);
  CHECK(c0.x() == doctest::Approx(-0.05));
  CHECK(c0.y() == doctest::Approx(0.05));  // bottom left in the image (y down)
  CHECK(c1.x() == doctest::Approx(0.05));
  CHECK(c1.y() == doctest::Approx(0.05));
  CHECK(c2.y() == doctest::Approx(-0.05));
  CHECK(c3.x() == doctest::Approx(-0.05));
  // Signed area in image coordinates (x right, y down): negative = counter-clockwise on screen.
  double area = 0.0;
  const Eigen::Vector3d c[4] = {c0, c1, c2, c3};
  for (int i = 0; i < 4; ++i) area += c[i].x() * c[(i + 1) % 4].y() - c[(i + 1) % 4].x() * c[i].y();
  CHECK(area < 0.0);
  CHECK((c0 - c2).norm() == doctest::Approx(s * std::sqrt(2.0)));
}

TEST_CASE("ValidateBoard accepts a good board and names each problem") {
  using gw::calib::ValidateBoard;
  gw::calib::MarkerBoard b = TwoTags();
  CHECK(ValidateBoard(b).ok());
  CHECK(gw::calib::FindBoardTag(b, 7) == 1);
  CHECK(gw::calib::FindBoardTag(b, 4) == -1);

  auto bad = b;
  bad.tag_size = 0.0;
  CHECK(std::strstr(ValidateBoard(bad).message(), "tag_size") != nullptr);
  bad = b;
  bad.tags[1].id = 3;
  CHECK(std::strstr(ValidateBoard(bad).message(), "twice") != nullptr);
  bad = b;
  bad.tags[0].id = 587;  // tag36h11 has ids 0..586
  CHECK(std::strstr(ValidateBoard(bad).message(), "outside") != nullptr);
  bad.family = gw::calib::TagFamily::kTagStandard41h12;
  CHECK(ValidateBoard(bad).ok());
  bad = b;
  bad.tags[1].board_T_tag.linear()(0, 0) = 1.01;
  CHECK(std::strstr(ValidateBoard(bad).message(), "orthonormal") != nullptr);
  bad = b;
  bad.tags[1].board_T_tag.linear() = -Eigen::Matrix3d::Identity();
  CHECK(std::strstr(ValidateBoard(bad).message(), "reflection") != nullptr);
  bad = b;
  bad.tag_count = 0;
  CHECK(ValidateBoard(bad).code() == gw::StatusCode::kInvalidArgument);
  bad = b;
  bad.board_T_base.translation().x() = std::nan("");
  CHECK(std::strstr(ValidateBoard(bad).message(), "finite") != nullptr);
}
