#pragma once
// Test helper: a hand pose of bare fingertips, each with a tip sphere of `sphere_radius` (none
// for 0), for the fingertip contact and indentation suites.
#include <initializer_list>

#include <Eigen/Core>

#include "kinematics/forward_kinematics.h"

namespace gw::testing {

inline HandPose Tips(std::initializer_list<Eigen::Vector3f> tips, float sphere_radius) {
  HandPose pose;
  for (const Eigen::Vector3f& t : tips) {
    pose.fingertips.push_back(t);
    if (sphere_radius > 0.0f) {
      PosedShape s;
      s.type = ShapeType::kSphere;
      s.a = s.b = t;
      s.radius = sphere_radius;
      pose.shapes.push_back(s);
    }
  }
  return pose;
}

}  // namespace gw::testing
