#pragma once
/// \file
/// Replaying a recorded session (drivers/recording) through a pipeline built for it: the
/// session's camera, hand URDF, rig and joint order override the deployment configuration.
/// Used by replay, evaluate, report and demo. Each frame is viewed (zero-copy for .gwrec),
/// its joints reordered into the model's actuated order, processed, and handed to a callback.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/session_score.h"
#include "runtime/joint_track.h"
#include "host/pipeline_host.h"
#include "recording/session.h"

namespace gw::host {

/// What replay learnt about one frame: a row of the CSV.
struct ReplayFrame {
  std::size_t frame = 0;
  double timestamp = 0.0;
  const FrameOutput* out = nullptr;  ///< the pipeline's output (valid during the callback)
  bool has_truth = false;
  rec::FrameTruth truth;
};

class SessionReplay {
 public:
  /// Opens the session and builds the pipeline (config: built-in default or `config_path`,
  /// then the session's camera/hand/rig). Errors: the session's, the config's, a hand joint
  /// missing from the session's joint names (named).
  static Result<std::unique_ptr<SessionReplay>> Open(const std::string& session_path,
                                                     const std::string& config_path);
  /// The same with the configuration already loaded (`base`: LoadDeployment's result).
  static Result<std::unique_ptr<SessionReplay>> Open(const std::string& session_path,
                                                     const DeploymentConfig& base);
  const rec::SessionInfo& info() const { return reader_->info(); }
  Pipeline& pipeline() { return host_->pipeline(); }
  /// The deployment the replay runs (the base config with the session's camera, rig and hand).
  const DeploymentConfig& config() const { return host_->config(); }
  const std::string& path() const { return path_; }
  /// "sponge" etc.: the session's object label, else the folder/file name.
  std::string label() const;

  /// Takes the joints from the session's can.log (SessionInfo::can) instead of joints.csv:
  /// GW_JOINTS or Allegro FINGER_POSE frames (`input`) through a JointTrack, the latest sample
  /// completed at or before each depth frame's timestamp (to the microsecond). A frame whose
  /// sample is older than `stale_us` (or that has none) is not processed, as on the board: no
  /// callback, no ScoredFrame, counted in stale_frames(). Errors: kInvalidArgument (the model
  /// vs the input, JointTrack::Configure), kFailedPrecondition (the session has no can.log).
  [[nodiscard]] Status UseCanJoints(JointInput input, std::int64_t stale_us);

  /// Runs every frame; stops at the first error (frame read or pipeline), naming the frame.
  Status Run(const std::function<void(const ReplayFrame&)>& on_frame);
  /// After Run with UseCanJoints: frames skipped for stale (or no) joints, and the track's counts.
  std::size_t stale_frames() const { return stale_frames_; }
  /// After Run: frames not processed because a joint value was not finite or beyond the hand's
  /// limits (Pipeline::CheckJoints; no callback, no ScoredFrame), and the first such refusal
  /// ("frame 12: pipeline: joint 3 (…) = 1e+06, beyond its limits …"; "" if none).
  std::size_t refused_frames() const { return refused_frames_; }
  const std::string& first_refusal() const { return first_refusal_; }
  const JointTrackCounters& can_joint_counters() const { return can_counters_; }

  /// For the run loop: the reader, the hand model and the session column of each actuated joint.
  rec::SessionReader& reader() { return *reader_; }
  const HandModel& model() const { return host_->model(); }
  const std::vector<int>& joint_columns() const { return column_; }

  /// After Run: one ScoredFrame per frame and the first frame of hand motion (kNoFrame if the
  /// joints never move), for ScoreSession.
  const std::vector<ScoredFrame>& scored() const { return scored_; }
  int motion_onset() const { return motion_onset_; }
  double mean_ms() const { return frames_ ? total_ms_ / static_cast<double>(frames_) : 0.0; }

 private:
  std::string path_;
  std::unique_ptr<rec::SessionReader> reader_;
  std::unique_ptr<PipelineHost> host_;
  std::vector<int> column_;  // model actuated index -> session joint column
  std::vector<ScoredFrame> scored_;
  int motion_onset_ = kNoFrame;
  bool can_joints_ = false;
  JointInput can_input_ = JointInput::kGeneric;
  std::int64_t stale_us_ = 50'000;
  std::size_t stale_frames_ = 0;
  std::size_t refused_frames_ = 0;
  std::string first_refusal_;
  JointTrackCounters can_counters_;
  std::size_t frames_ = 0;
  double total_ms_ = 0.0;
};

/// The event as a line of text (until the CAN protocol carries it):
/// `t=4.033333 frame=121 event=deformed deformation_level=0.451 intersection_level=0.618`.
std::string EventLine(double timestamp, const GraspEvent& e);

}  // namespace gw::host
