#include "host/frame_sources.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "protocol/allegro_frames.h"
#include "protocol/joint_frames.h"

namespace gw::host {

SimFrameSource::SimFrameSource(sim::SequenceGenerator& gen, std::int64_t t0_us, int limit)
    : gen_(gen), t0_us_(t0_us), frames_(limit > 0 ? std::min(limit, gen.frames()) : gen.frames()) {}

std::int64_t SimFrameSource::DueUs(int i) const {
  return t0_us_ + static_cast<std::int64_t>(std::llround(i * 1e6 / static_cast<double>(gen_.spec().fps)));
}

Status SimFrameSource::Next(std::int64_t now_us, SensorFrame& out, bool& got) {
  got = false;
  if (AtEnd() || DueUs(next_) > now_us) return Status::Ok();
  int i = next_;
  while (i + 1 < frames_ && DueUs(i + 1) <= now_us) ++i;
  skipped_ += static_cast<std::uint64_t>(i - next_);
  GW_RETURN_IF_ERROR(gen_.Render(i, frame_));
  next_ = i + 1;
  out.index = static_cast<std::uint32_t>(i);
  out.t_us = DueUs(i);
  out.depth = frame_.image.depth;
  out.rgb = frame_.image.rgb;
  got = true;
  return Status::Ok();
}

SessionFrameSource::SessionFrameSource(rec::SessionReader& reader, std::int64_t t0_us, int limit)
    : reader_(reader), t0_us_(t0_us) {
  const std::size_t n = reader.info().frames;
  frames_ = limit > 0 ? std::min(n, static_cast<std::size_t>(limit)) : n;
  // Frame 0 is read now for its timestamp (the time origin); on_load_ sees it on the first Load.
  if (frames_ > 0) {
    rec::FrameView v;
    load_status_ = reader_.View(0, v);
    if (load_status_.ok()) ts0_ = v.timestamp;
  }
}

std::int64_t SessionFrameSource::ToLoopUs(double ts) const {
  return t0_us_ + static_cast<std::int64_t>(std::llround((ts - ts0_) * 1e6));
}

Status SessionFrameSource::Load() const {
  if (loaded_) return Status::Ok();
  if (load_status_.ok()) load_status_ = reader_.View(next_, view_);
  if (!load_status_.ok()) return Status(load_status_.code(), "session frame %zu: %s", next_, load_status_.message());
  loaded_ = true;
  if (on_load_) on_load_(view_, ToLoopUs(view_.timestamp));
  return Status::Ok();
}

std::int64_t SessionFrameSource::NextDueUs() const {
  if (AtEnd()) return kNeverUs;
  // A read error is due now: Next reports it.
  return Load().ok() ? ToLoopUs(view_.timestamp) : 0;
}

Status SessionFrameSource::Next(std::int64_t now_us, SensorFrame& out, bool& got) {
  got = false;
  if (AtEnd()) return Status::Ok();
  GW_RETURN_IF_ERROR(Load());
  const std::int64_t due = ToLoopUs(view_.timestamp);
  if (due > now_us) return Status::Ok();
  out.index = static_cast<std::uint32_t>(next_);
  out.t_us = due;
  out.depth = view_.depth;
  out.rgb = view_.rgb;
  got = true;
  ++next_;
  loaded_ = false;  // the spans stay valid until the next View, i.e. the next Load
  return Status::Ok();
}

void ScheduledFrames::Finish() {
  std::stable_sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) { return a.t_us < b.t_us; });
  next_ = 0;
}

void ScheduledFrames::Publish(std::int64_t now_us, can::CanBus& bus) {
  while (next_ < items_.size() && items_[next_].t_us <= now_us) {
    const Item& it = items_[next_++];
    if (!bus.Send(can::BusFrame::FromClassic(it.frame, it.t_us)).ok()) ++refused_;
  }
}

void ScheduledFrames::StopAt(std::int64_t t_us) {
  auto end = std::find_if(items_.begin() + static_cast<std::ptrdiff_t>(next_), items_.end(),
                          [t_us](const Item& it) { return it.t_us >= t_us; });
  items_.erase(end, items_.end());
}

Status ScheduleJointSample(std::span<const float> joints, std::uint8_t counter, std::int64_t t_us,
                           JointInput input, const can::CanIdPlan& plan, const HandModel& model,
                           ScheduledFrames& out) {
  if (input == JointInput::kGeneric) {
    can::CanFrame frames[can::kMaxJointFrames];
    Result<std::size_t> n = can::EncodeJointSample(joints, counter, plan.joints, frames);
    GW_RETURN_IF_ERROR(n.status());
    for (std::size_t i = 0; i < *n; ++i) out.Add(t_us, frames[i]);
    return Status::Ok();
  }
  for (unsigned finger = 0; finger < static_cast<unsigned>(can::kAllegroFingers); ++finger) {
    can::AllegroFingerPose pose;
    pose.finger = static_cast<std::uint8_t>(finger);
    for (int k = 0; k < 4; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "joint_%d.0", pose.first_joint() + k);
      const int a = model.FindActuated(name);
      if (a < 0 || static_cast<std::size_t>(a) >= joints.size()) {
        return InvalidArgument("Allegro joint output: the hand model has no actuated joint '%s'", name);
      }
      pose.joints[k] = joints[static_cast<std::size_t>(a)];
    }
    can::CanFrame f;
    GW_RETURN_IF_ERROR(can::EncodeAllegroFingerPose(pose, plan.allegro_hand_id, f));
    out.Add(t_us, f);
  }
  return Status::Ok();
}

void ScheduleSessionCan(const rec::SessionInfo& info, const SessionFrameSource& source, ScheduledFrames& out,
                        std::size_t* skipped) {
  std::size_t n = 0;
  for (const rec::CanRecord& r : info.can) {
    can::CanFrame f;
    if (!rec::ToCanFrame(r, f)) {
      ++n;
      continue;
    }
    out.Add(source.ToLoopUs(r.timestamp), f);
  }
  out.Finish();
  if (skipped != nullptr) *skipped = n;
}

Status ScaledFrameSource::Next(std::int64_t now_us, SensorFrame& out, bool& got) {
  GW_RETURN_IF_ERROR(inner_->Next(ToInner(now_us), out, got));
  if (got) out.t_us = ToLoop(out.t_us);
  return Status::Ok();
}

std::int64_t ScaledFrameSource::NextDueUs() const {
  const std::int64_t due = inner_->NextDueUs();
  return due == kNeverUs ? kNeverUs : ToLoop(due);
}

std::int64_t ScaledFrameSource::ToInner(std::int64_t t) const {
  return t0_us_ + static_cast<std::int64_t>(std::floor(static_cast<double>(t - t0_us_) / scale_));
}

std::int64_t ScaledFrameSource::ToLoop(std::int64_t t) const {
  return t0_us_ + static_cast<std::int64_t>(std::ceil(static_cast<double>(t - t0_us_) * scale_));
}

}  // namespace gw::host
