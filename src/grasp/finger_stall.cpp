#include "grasp/finger_stall.h"

#include <algorithm>
#include <cmath>

namespace gw {

Status ValidateReleaseDistance(float release_distance) {
  if (release_distance == 0.0f) return Status::Ok();
  if (!(release_distance >= kStallDistance && release_distance <= 0.02f)) {
    return InvalidArgument("evaluation.release_distance must be 0 (off) or in [%g, 0.02] m, got %g",
                           static_cast<double>(kStallDistance), static_cast<double>(release_distance));
  }
  return Status::Ok();
}

Status FingerStall::Configure(float release_distance) {
  GW_RETURN_IF_ERROR(ValidateReleaseDistance(release_distance));
  release_distance_ = release_distance;
  Reset();
  return Status::Ok();
}

void FingerStall::Reset() {
  for (Tip& t : tips_) t.stopped_frames = 0;
  n_tips_ = 0;
  frames_ = 0;
  head_ = 0;
  stopped_ = 0;
  armed_ = false;
  released_ = false;
}

void FingerStall::Update(const HandPose& pose, int palm_link, bool touched) {
  released_ = false;
  const std::size_t n = pose.fingertips.size();
  const bool have_palm = palm_link >= 0 && static_cast<std::size_t>(palm_link) < pose.link_poses.size();
  if (!have_palm || n == 0 || n > kMaxTips) {
    Reset();  // no usable pose: nothing is known of the fingers (no release either)
    return;
  }
  if (n != n_tips_) {  // another hand: its history starts now
    Reset();
    n_tips_ = n;
  }
  if (release_distance_ == 0.0f) return;
  const Eigen::Isometry3f palm_t_camera = pose.link_poses[static_cast<std::size_t>(palm_link)].inverse();
  head_ = (head_ + 1) % kHistory;
  if (frames_ < kHistory) ++frames_;
  const auto at = [&](const Tip& t, int back) -> const Eigen::Vector3f& {
    return t.p[static_cast<std::size_t>((head_ - back + kHistory) % kHistory)];
  };
  int count = 0, gripping = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Tip& t = tips_[i];
    t.p[static_cast<std::size_t>(head_)] = palm_t_camera * pose.fingertips[i];
    const Eigen::Vector3f& now = at(t, 0);
    bool stopped = t.stopped_frames > 0;
    if (stopped) {
      if (frames_ > kStallFrames && (now - at(t, kStallFrames)).norm() > release_distance_) stopped = false;
    } else if (touched && frames_ == kHistory) {
      bool still = true;
      for (int j = 1; j <= kStallFrames && still; ++j) still = (now - at(t, j)).norm() < kStallDistance;
      stopped = still && (at(t, kStallFrames) - at(t, 2 * kStallFrames)).norm() > kApproachDistance;
    }
    t.stopped_frames = stopped ? std::min(t.stopped_frames + 1, kGripFrames) : 0;
    count += stopped ? 1 : 0;
    gripping += t.stopped_frames >= kGripFrames ? 1 : 0;
  }
  if (gripping >= kHeldTips) {
    armed_ = true;
  } else if (armed_ && count < kHeldTips) {
    armed_ = false;
    released_ = true;
  }
  stopped_ = count;
}

}  // namespace gw
