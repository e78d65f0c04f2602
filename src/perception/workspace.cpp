#include "perception/workspace.h"

#include <algorithm>
#include <cmath>

namespace gw {

Result<Workspace> ComputeWorkspace(const HandPose& pose, const WorkspaceConfig& cfg) {
  if (pose.fingertips.empty()) return Unavailable("workspace: hand pose has no fingertips");
  if (!pose.palm.allFinite()) return InvalidArgument("workspace: palm position is not finite");
  Eigen::Vector3f sum = pose.palm;
  float min_d = INFINITY;
  for (const Eigen::Vector3f& tip : pose.fingertips) {
    if (!tip.allFinite()) return InvalidArgument("workspace: fingertip position is not finite");
    sum += tip;
    min_d = std::min(min_d, (tip - pose.palm).norm());
  }
  if (!(min_d > 0.0f)) return InvalidArgument("workspace: a fingertip coincides with the palm");
  Workspace w;
  w.centre = sum / static_cast<float>(pose.fingertips.size() + 1);
  w.min_tip_palm = min_d;
  w.radius = cfg.radius_factor * min_d;
  w.leaf = std::max(cfg.min_leaf, cfg.leaf_fraction * min_d);
  return w;
}

}  // namespace gw
