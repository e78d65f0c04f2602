#include "perception/workspace.h"

#include <doctest/doctest.h>

namespace gw {
namespace {

TEST_CASE("workspace: centroid of tips+palm, radius 2x and leaf 2% of the min tip-palm distance") {
  HandPose pose;
  pose.palm = Eigen::Vector3f(0, 0, 1);
  pose.fingertips.push_back(Eigen::Vector3f(0.10f, 0, 1));   // 0.10 from palm
  pose.fingertips.push_back(Eigen::Vector3f(0, 0.08f, 1));   // 0.08 (the minimum)
  pose.fingertips.push_back(Eigen::Vector3f(0, 0, 1.12f));   // 0.12
  Result<Workspace> w = ComputeWorkspace(pose, WorkspaceConfig{});
  REQUIRE(w.ok());
  CHECK(w->min_tip_palm == doctest::Approx(0.08f).scale(0).epsilon(1e-5));
  CHECK(w->radius == doctest::Approx(0.16f).scale(0).epsilon(1e-5));
  CHECK(w->leaf == doctest::Approx(0.0016f).scale(0).epsilon(1e-5));
  CHECK(w->centre.x() == doctest::Approx(0.10f / 4));
  CHECK(w->centre.y() == doctest::Approx(0.08f / 4));
  CHECK(w->centre.z() == doctest::Approx((3 * 1.0f + 1.12f) / 4));
}

TEST_CASE("workspace: degenerate poses are errors with messages") {
  HandPose pose;
  pose.palm = Eigen::Vector3f(0, 0, 1);
  CHECK(ComputeWorkspace(pose, {}).status().code() == StatusCode::kUnavailable);
  pose.fingertips.push_back(pose.palm);
  CHECK(ComputeWorkspace(pose, {}).status().code() == StatusCode::kInvalidArgument);
  pose.fingertips[0] = Eigen::Vector3f(NAN, 0, 0);
  CHECK(ComputeWorkspace(pose, {}).status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("workspace: the leaf has a floor") {
  HandPose pose;
  pose.palm = Eigen::Vector3f(0, 0, 1);
  pose.fingertips.push_back(Eigen::Vector3f(0.001f, 0, 1));
  Result<Workspace> w = ComputeWorkspace(pose, WorkspaceConfig{});
  REQUIRE(w.ok());
  CHECK(w->leaf == doctest::Approx(0.0005f).scale(0).epsilon(1e-5));
}

}  // namespace
}  // namespace gw
