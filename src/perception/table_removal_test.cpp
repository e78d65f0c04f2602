#include "perception/table_removal.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <random>

namespace gw {
namespace {

// A tilted table plane seen from a camera at the origin, with a box-shaped object on it.
void MakeScene(Vector<Point>& pts, int* object_count) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.15f, 0.15f);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  const Eigen::Vector3f n = Eigen::Vector3f(0, -1, -0.8f).normalized();  // faces the camera
  const Eigen::Vector3f o(0, 0.1f, 0.9f);
  const Eigen::Vector3f e1 = Eigen::Vector3f::UnitX();
  const Eigen::Vector3f e2 = n.cross(e1).normalized();
  for (int i = 0; i < 3000; ++i) {
    Point p;
    p.p = o + u(rng) * e1 + u(rng) * e2 + noise(rng) * n;
    p.valid = 1;
    pts.push_back(p);
  }
  *object_count = 0;
  for (int i = 0; i < 600; ++i) {  // a 4 cm block standing 1–4 cm above the table
    Point p;
    p.p = o + 0.13f * u(rng) * e1 + 0.13f * u(rng) * e2 + (0.01f + 0.1f * (u(rng) + 0.15f)) * n;
    p.valid = 1;
    pts.push_back(p);
    ++*object_count;
  }
}

TEST_CASE("the table goes, the object stays, and the plane faces the camera") {
  FixedVector<Point, 4000> pts;
  int object = 0;
  MakeScene(pts, &object);
  TableConfig cfg;
  cfg.ransac.threshold = 0.004f;
  cfg.keep_above = 0.002f;
  Result<TableResult> r = RemoveTable(cfg, pts);
  REQUIRE(r.ok());
  CHECK(r->found);
  CHECK(r->plane.d > 0.0f);
  CHECK(r->plane.normal.dot(Eigen::Vector3f(0, -1, -0.8f).normalized()) > 0.999f);
  CHECK(pts.size() == doctest::Approx(object).epsilon(0.02));
  for (const Point& p : pts) CHECK(r->plane.normal.dot(p.p) + r->plane.d > 0.006f);
}

TEST_CASE("no dominant plane: nothing removed, not an error") {
  FixedVector<Point, 500> pts;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  for (int i = 0; i < 500; ++i) {
    Point p;
    p.p = Eigen::Vector3f(u(rng), u(rng), 1.0f + u(rng));
    p.valid = 1;
    pts.push_back(p);
  }
  TableConfig cfg;
  cfg.ransac.threshold = 0.002f;
  cfg.min_fraction = 0.3f;
  Result<TableResult> r = RemoveTable(cfg, pts);
  REQUIRE(r.ok());
  CHECK_FALSE(r->found);
  CHECK(pts.size() == 500);
  cfg.ransac.iterations = 0;
  CHECK(RemoveTable(cfg, pts).status().code() == StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gw
