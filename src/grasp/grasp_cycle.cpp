#include "grasp/grasp_cycle.h"

namespace gw {

Status ValidateRearmFrames(int rearm_frames) {
  if (rearm_frames < 0 || rearm_frames > kMaxRearmFrames) {
    return InvalidArgument("evaluation.rearm_frames must be in [0, %d], got %d", kMaxRearmFrames, rearm_frames);
  }
  return Status::Ok();
}

Status GraspCycle::Configure(int rearm_frames) {
  GW_RETURN_IF_ERROR(ValidateRearmFrames(rearm_frames));
  rearm_frames_ = rearm_frames;
  Reset();
  return Status::Ok();
}

bool GraspCycle::Update(bool started, bool touching, float aperture) {
  if (started && start_aperture_ < 0.0f) start_aperture_ = aperture;
  if (rearm_frames_ == 0 || !started || touching || !(aperture > start_aperture_ + kRearmOpening)) {
    idle_ = 0;
    return false;
  }
  return ++idle_ >= rearm_frames_;
}

float HandAperture(std::span<const Eigen::Vector3f> fingertips, const Eigen::Vector3f& palm) {
  if (fingertips.empty()) return 0.0f;
  float sum = 0.0f;
  for (const Eigen::Vector3f& t : fingertips) sum += (t - palm).norm();
  return sum / static_cast<float>(fingertips.size());
}

}  // namespace gw
