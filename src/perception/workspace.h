#pragma once
/// \file
/// The hand workspace (paper Sec. 3.2): a sphere centred at the centroid of the fingertips and
/// the palm, radius = radius_factor × the minimum fingertip–palm distance, and the voxel leaf =
/// leaf_fraction × that distance (paper: 2 and 2 %).

#include <Eigen/Core>

#include "core/status.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

struct WorkspaceConfig {
  float radius_factor = 2.0f;   ///< crop radius / min fingertip–palm distance
  float leaf_fraction = 0.02f;  ///< voxel leaf / min fingertip–palm distance
  float min_leaf = 0.0005f;     ///< floor on the leaf (m), so a collapsed hand cannot ask for 0
};

struct Workspace {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  ///< camera frame, m
  float radius = 0.0f;                               ///< m
  float min_tip_palm = 0.0f;                         ///< m
  float leaf = 0.0f;                                 ///< m
};

/// Errors: kUnavailable if the pose has no fingertips; kInvalidArgument for a non-finite pose or a
/// zero fingertip–palm distance (every tip on the palm). O(tips). No allocation.
[[nodiscard]] Result<Workspace> ComputeWorkspace(const HandPose& pose, const WorkspaceConfig& cfg);

}  // namespace gw
