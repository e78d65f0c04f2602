#include "protocol/joint_frames.h"

#include <bit>
#include <cmath>

namespace gw::can {

Result<std::size_t> EncodeJointSample(std::span<const float> joints, std::uint8_t counter, std::uint32_t id,
                                      std::span<CanFrame> out) {
  if (joints.empty() || joints.size() > static_cast<std::size_t>(kMaxJoints)) {
    return InvalidArgument("GW_JOINTS: %zu joints, must be 1..%d", joints.size(), kMaxJoints);
  }
  if (id > kMaxStandardId) return InvalidArgument("GW_JOINTS: id 0x%X is not an 11-bit id", id);
  const int n = static_cast<int>(joints.size());
  const int frames = JointFrameCount(n);
  if (out.size() < static_cast<std::size_t>(frames)) {
    return ResourceExhausted("GW_JOINTS: %d joints need %d frames, buffer holds %zu", n, frames, out.size());
  }
  std::int16_t raw[kMaxJoints];
  for (int j = 0; j < n; ++j) {
    const double c = std::round(static_cast<double>(joints[static_cast<std::size_t>(j)]) / kJointUnit);
    if (!std::isfinite(c) || c < -32767.0 || c > 32767.0) {
      return InvalidArgument("GW_JOINTS: joint %d = %g outside +-3.2767", j,
                             static_cast<double>(joints[static_cast<std::size_t>(j)]));
    }
    raw[j] = static_cast<std::int16_t>(c);
  }
  for (int i = 0; i < frames; ++i) {
    std::uint64_t w = 0;
    SetBits(w, 0, 8, counter);
    SetBits(w, 8, 4, static_cast<std::uint32_t>(i));
    SetBits(w, 12, 4, static_cast<std::uint32_t>(frames - 1));
    for (int s = 0; s < kJointsPerFrame; ++s) {
      const int j = i * kJointsPerFrame + s;
      SetSignedBits(w, 16 + 16 * static_cast<unsigned>(s), 16, j < n ? raw[j] : kJointNotPresent);
    }
    CanFrame& f = out[static_cast<std::size_t>(i)];
    f = CanFrame{};
    f.id = id;
    f.len = 8;
    StoreLe64(w, f);
  }
  return static_cast<std::size_t>(frames);
}

Status DecodeJointFrame(const CanFrame& frame, std::uint32_t id, JointFrame& out) {
  if (frame.extended || frame.id != id) {
    return InvalidArgument("GW_JOINTS: id 0x%X%s, expected 0x%03X", frame.id, frame.extended ? " (extended)" : "", id);
  }
  if (frame.len != 8) return InvalidArgument("GW_JOINTS: len %u, expected 8", unsigned{frame.len});
  const std::uint64_t w = LoadLe64(frame);
  JointFrame f;
  f.counter = static_cast<std::uint8_t>(GetBits(w, 0, 8));
  f.frame_index = static_cast<std::uint8_t>(GetBits(w, 8, 4));
  f.last_frame = static_cast<std::uint8_t>(GetBits(w, 12, 4));
  if (f.frame_index > f.last_frame) {
    return InvalidArgument("GW_JOINTS: frame index %u > last frame index %u", unsigned{f.frame_index},
                           unsigned{f.last_frame});
  }
  bool ended = false;
  for (unsigned s = 0; s < kJointsPerFrame; ++s) {
    const std::int32_t r = GetSignedBits(w, 16 + 16 * s, 16);
    if (r == kJointNotPresent) {
      ended = true;
      continue;
    }
    if (ended) return InvalidArgument("GW_JOINTS: frame %u slot %u holds a joint after an empty slot", unsigned{f.frame_index}, s);
    f.joints[s] = static_cast<float>(r * kJointUnit);
    ++f.present;
  }
  if (f.present == 0) return InvalidArgument("GW_JOINTS: frame %u carries no joint", unsigned{f.frame_index});
  if (f.present < kJointsPerFrame && f.frame_index != f.last_frame) {
    return InvalidArgument("GW_JOINTS: frame %u of %u has %u joints; only the last frame may have fewer than 3",
                           unsigned{f.frame_index}, unsigned{f.last_frame} + 1u, unsigned{f.present});
  }
  out = f;
  return Status::Ok();
}

Status JointSampleAssembler::Configure(int joint_count) {
  if (joint_count < 1 || joint_count > kMaxJoints) {
    return InvalidArgument("joint assembler: joint_count must be 1..%d, got %d", kMaxJoints, joint_count);
  }
  joint_count_ = joint_count;
  mask_ = 0;
  have_completed_ = false;
  lost_before_ = 0;
  return Status::Ok();
}

void JointSampleAssembler::Start(const JointFrame& frame) {
  mask_ = 0;
  counter_ = frame.counter;
}

Result<bool> JointSampleAssembler::Push(const JointFrame& frame) {
  if (joint_count_ == 0) return FailedPrecondition("joint assembler: Configure first");
  const int frames = JointFrameCount(joint_count_);
  const int last_present = joint_count_ - (frames - 1) * kJointsPerFrame;
  const int expected_present = frame.frame_index == frames - 1 ? last_present : kJointsPerFrame;
  if (frame.last_frame != frames - 1 || frame.present != expected_present) {
    ++counters_.layout_errors;
    ++counters_.frames_dropped;
    return InvalidArgument("joint sample %u: frame %u/%u with %u joints; configured %d joints in %d frames",
                           unsigned{frame.counter}, unsigned{frame.frame_index}, unsigned{frame.last_frame} + 1u,
                           unsigned{frame.present}, joint_count_, frames);
  }
  Status torn;
  if (mask_ != 0 && frame.counter != counter_) {
    const int had = std::popcount(static_cast<unsigned>(mask_));
    ++counters_.torn_samples;
    counters_.frames_dropped += static_cast<std::uint32_t>(had);
    torn = DataLoss("torn joint sample %u: %d of %d frames, then a frame of sample %u", unsigned{counter_}, had,
                    frames, unsigned{frame.counter});
    mask_ = 0;
  }
  if (mask_ == 0) Start(frame);
  const std::uint16_t bit = static_cast<std::uint16_t>(1u << frame.frame_index);
  if (mask_ & bit) {
    ++counters_.duplicate_frames;
    ++counters_.frames_dropped;
    return DataLoss("joint sample %u: duplicate frame %u", unsigned{frame.counter}, unsigned{frame.frame_index});
  }
  mask_ = static_cast<std::uint16_t>(mask_ | bit);
  for (int s = 0; s < frame.present; ++s) partial_[frame.frame_index * kJointsPerFrame + s] = frame.joints[s];
  if (!torn.ok()) return torn;
  if (mask_ != static_cast<std::uint16_t>((1u << frames) - 1u)) return false;
  mask_ = 0;
  if (have_completed_ && frame.counter == last_completed_) {
    ++counters_.repeated_samples;
    counters_.frames_dropped += static_cast<std::uint32_t>(frames);
    return DataLoss("joint sample %u repeated", unsigned{frame.counter});
  }
  lost_before_ = have_completed_ ? static_cast<std::uint8_t>(frame.counter - last_completed_ - 1u) : 0u;
  counters_.lost_samples += lost_before_;
  last_completed_ = frame.counter;
  have_completed_ = true;
  for (int j = 0; j < joint_count_; ++j) joints_[j] = partial_[j];
  ++counters_.completed;
  return true;
}

}  // namespace gw::can
