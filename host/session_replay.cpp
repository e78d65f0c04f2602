#include "host/session_replay.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace gw::host {

Result<std::unique_ptr<SessionReplay>> SessionReplay::Open(const std::string& session_path,
                                                           const std::string& config_path) {
  Result<DeploymentConfig> base = LoadDeployment(config_path);
  if (!base.ok()) return base.status();
  return Open(session_path, *base);
}

Result<std::unique_ptr<SessionReplay>> SessionReplay::Open(const std::string& session_path,
                                                           const DeploymentConfig& base) {
  auto r = std::unique_ptr<SessionReplay>(new SessionReplay());
  r->path_ = session_path;
  Result<std::unique_ptr<rec::SessionReader>> reader = rec::OpenSession(session_path);
  if (!reader.ok()) return reader.status();
  r->reader_ = std::move(*reader);
  const rec::SessionInfo& info = r->reader_->info();

  DeploymentConfig cfg = base;
  cfg.pipeline.intrinsics = info.intrinsics;
  cfg.pipeline.depth_scale = info.depth_scale;
  Eigen::Matrix4f m = info.camera_T_base.cast<float>();
  cfg.pipeline.camera_T_base.matrix() = m;
  cfg.urdf_path = session_path + "/hand.urdf";
  cfg.fingertip_links = info.fingertip_links;
  cfg.palm_link = info.palm_link;
  Result<std::unique_ptr<PipelineHost>> host = PipelineHost::Create(cfg, info.urdf);
  if (!host.ok()) return host.status();
  r->host_ = std::move(*host);

  const HandModel& model = r->host_->model();
  // camera_T_base places the URDF's root link: a rig naming another base is another rig.
  const std::string_view root = model.links()[static_cast<std::size_t>(model.root_link())].name.view();
  if (!info.base_link.empty() && info.base_link != root) {
    return InvalidArgument("%s: rig.yaml base_link '%s' is not the hand URDF's root link '%.*s'", session_path.c_str(),
                           info.base_link.c_str(), static_cast<int>(root.size()), root.data());
  }
  // Every joints column is an actuated joint of the URDF: another hand's recording, or a
  // column in the wrong session, is refused rather than ignored.
  for (const std::string& column : info.joint_names) {
    if (model.FindActuated(column) < 0) {
      return InvalidArgument("%s: the joints have '%s', not an actuated joint of the hand URDF", session_path.c_str(),
                             column.c_str());
    }
  }
  r->column_.assign(model.num_actuated(), -1);
  for (std::size_t a = 0; a < model.num_actuated(); ++a) {
    const std::string_view name = model.actuated_name(a);
    for (std::size_t c = 0; c < info.joint_names.size(); ++c)
      if (info.joint_names[c] == name) r->column_[a] = static_cast<int>(c);
    if (r->column_[a] < 0)
      return InvalidArgument("%s: the joints lack '%.*s', an actuated joint of the hand URDF",
                             session_path.c_str(), static_cast<int>(name.size()), name.data());
  }
  return r;
}

std::string SessionReplay::label() const {
  if (!info().object.empty()) return info().object;
  std::filesystem::path p(path_);
  if (p.filename().empty()) p = p.parent_path();
  return p.stem().string();
}

Status SessionReplay::UseCanJoints(JointInput input, std::int64_t stale_us) {
  if (info().can.empty()) return FailedPrecondition("%s: no can.log to take the joints from", path_.c_str());
  if (stale_us <= 0) return InvalidArgument("stale timeout must be positive");
  JointTrack probe;
  GW_RETURN_IF_ERROR(probe.Configure(can::CanIdPlan{}, input, host_->model()));
  can_joints_ = true;
  can_input_ = input;
  stale_us_ = stale_us;
  return Status::Ok();
}

Status SessionReplay::Run(const std::function<void(const ReplayFrame&)>& on_frame) {
  const rec::SessionInfo& info = reader_->info();
  Pipeline& pipeline = host_->pipeline();
  GW_RETURN_IF_ERROR(pipeline.Reset());
  scored_.clear();
  scored_.reserve(info.frames);
  std::vector<float> q(column_.size());
  std::vector<float> all_q;  // every frame's joints, for MotionOnset after the loop
  all_q.reserve(info.frames * q.size());
  motion_onset_ = kNoFrame;
  frames_ = 0;
  total_ms_ = 0.0;
  rec::FrameView view;
  FrameOutput out;
  // --joints can: the can.log records are fed in time order up to each frame's timestamp.
  auto track = std::make_unique<JointTrack>();
  std::size_t next_record = 0;
  stale_frames_ = 0;
  refused_frames_ = 0;
  first_refusal_.clear();
  if (can_joints_) GW_RETURN_IF_ERROR(track->Configure(can::CanIdPlan{}, can_input_, host_->model()));
  const auto to_us = [](double t) { return static_cast<std::int64_t>(std::llround(t * 1e6)); };
  for (std::size_t i = 0; i < info.frames; ++i) {
    Status s = reader_->View(i, view);
    if (!s.ok()) return s;
    if (can_joints_) {
      const std::int64_t frame_us = to_us(view.timestamp);
      for (; next_record < info.can.size() && to_us(info.can[next_record].timestamp) <= frame_us; ++next_record) {
        const rec::CanRecord& r = info.can[next_record];
        can::CanFrame f;
        if (!rec::ToCanFrame(r, f)) continue;  // not a classic frame: not ours
        can::Received rx;
        (void)track->Receive(f, to_us(r.timestamp), rx);  // rejections are counted by the track
      }
      if (track->Stale(frame_us, stale_us_)) {
        ++stale_frames_;
        continue;
      }
      const std::span<const float> tq = track->joints();
      std::copy(tq.begin(), tq.end(), q.begin());
    } else {
      for (std::size_t a = 0; a < column_.size(); ++a) q[a] = view.joints[static_cast<std::size_t>(column_[a])];
    }
    if (const Status j = pipeline.CheckJoints(q); !j.ok()) {
      if (refused_frames_++ == 0) first_refusal_ = "frame " + std::to_string(i) + ": " + j.message();
      continue;
    }
    all_q.insert(all_q.end(), q.begin(), q.end());
    s = pipeline.Process(FrameInput{static_cast<std::uint32_t>(i), view.depth, view.rgb, q}, out);
    if (!s.ok()) return Status(s.code(), "frame %zu: %s", i, s.message());
    ++frames_;
    total_ms_ += static_cast<double>(out.total_ns) * 1e-6;
    ScoredFrame sf;
    sf.predicted_deformed = out.measurements.fsm == FsmState::kDeformed;
    sf.intersection = out.measurements.intersection_volume;
    for (const GraspEvent& e : out.events) {
      sf.event_deformed |= e.kind == EventKind::kDeformed;
      sf.event_contact_lost |= e.kind == EventKind::kContactLost || e.kind == EventKind::kObjectFell;
    }
    sf.has_truth = view.has_truth;
    sf.truth_deformed = view.truth.deformed;
    sf.truth_contact = view.truth.contact;
    sf.truth_in_hand = view.truth.in_hand;
    scored_.push_back(sf);
    on_frame(ReplayFrame{i, view.timestamp, &out, view.has_truth, view.truth});
  }
  can_counters_ = track->counters();
  if (!q.empty() && !all_q.empty()) {
    Result<int> onset = MotionOnset(all_q, q.size());
    GW_RETURN_IF_ERROR(onset.status());
    motion_onset_ = *onset;
  }
  return Status::Ok();
}

std::string EventLine(double timestamp, const GraspEvent& e) {
  char line[160];
  std::snprintf(line, sizeof line, "t=%.6f frame=%u event=%s deformation_level=%.3f intersection_level=%.3f",
                timestamp, e.frame, EventKindName(e.kind), e.deformation_level, e.intersection_level);
  return line;
}

}  // namespace gw::host
