#pragma once
/// \file
/// The run loop's frame sources and the joint publishers that go with them:
///  - SimFrameSource: the simulator (sim/) renders frame i, due at t0 + i / fps;
///  - SessionFrameSource: a recorded session's depth frames at their own timestamps (shifted
///    so that the first is due at t0);
///  - ScaledFrameSource: another source played `scale` times slower than recorded;
///  - ScheduledFrames: CAN frames with due times, sent onto a bus when due (the simulated hand
///    publishing GW_JOINTS / FINGER_POSE, or a session's can.log played back).
/// Host side (host/): rendering and reading frames may allocate (the simulator's own
/// buffers); the loop they feed does not.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "runtime/joint_track.h"
#include "runtime/run_loop.h"
#include "recording/session.h"
#include "sim/sequence.h"

namespace gw::host {

class SimFrameSource final : public FrameSource {
 public:
  /// `gen` must outlive the source. Frame i is due at t0_us + i * 1e6 / fps; `limit` frames
  /// at most (<= 0: all of the sequence).
  SimFrameSource(sim::SequenceGenerator& gen, std::int64_t t0_us, int limit = 0);
  [[nodiscard]] Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override;
  [[nodiscard]] bool AtEnd() const override { return next_ >= frames_; }
  [[nodiscard]] std::int64_t NextDueUs() const override { return AtEnd() ? kNeverUs : DueUs(next_); }
  [[nodiscard]] std::uint64_t skipped() const override { return skipped_; }
  [[nodiscard]] std::int64_t DueUs(int i) const;
  [[nodiscard]] int frames() const { return frames_; }
  /// Ground truth of the frame last delivered.
  [[nodiscard]] const sim::SequenceFrame& last() const { return frame_; }

 private:
  sim::SequenceGenerator& gen_;
  std::int64_t t0_us_;
  int frames_;
  int next_ = 0;
  std::uint64_t skipped_ = 0;
  sim::SequenceFrame frame_;
};

class SessionFrameSource final : public FrameSource {
 public:
  /// `reader` must outlive the source; session time ts (s) is due at t0_us + (ts - ts_0) s,
  /// ts_0 the first frame's timestamp. `limit` frames at most (<= 0: all). Every frame is
  /// delivered (a session is not skipped through); a read error comes out of Next.
  SessionFrameSource(rec::SessionReader& reader, std::int64_t t0_us, int limit = 0);
  [[nodiscard]] Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override;
  [[nodiscard]] bool AtEnd() const override { return next_ >= frames_; }
  /// Reads the next frame (if not read yet) to learn its time.
  [[nodiscard]] std::int64_t NextDueUs() const override;
  /// The loop-clock time of session time `ts`.
  [[nodiscard]] std::int64_t ToLoopUs(double ts) const;
  /// Called once per frame when it is read (before it is due): e.g. to publish the frame's
  /// joints (FrameView::joints) at its due time.
  void set_on_load(std::function<void(const rec::FrameView&, std::int64_t due_us)> f) { on_load_ = std::move(f); }

 private:
  Status Load() const;

  rec::SessionReader& reader_;
  std::int64_t t0_us_;
  double ts0_ = 0.0;
  std::size_t frames_;
  std::size_t next_ = 0;
  // Frame next_ is read ahead (by NextDueUs or Next) and kept until delivered.
  mutable bool loaded_ = false;
  mutable Status load_status_;
  mutable rec::FrameView view_;
  std::function<void(const rec::FrameView&, std::int64_t)> on_load_;
};

/// CAN frames with due times, in time order, sent onto a bus as their time comes.
class ScheduledFrames {
 public:
  struct Item {
    std::int64_t t_us = 0;
    can::CanFrame frame;
  };
  void Add(std::int64_t t_us, const can::CanFrame& f) { items_.push_back({t_us, f}); }
  /// Sorts by time (stable: frames of one instant keep their order).
  void Finish();
  /// Sends every frame due at or before now_us. A frame the bus refuses (kUnavailable) is
  /// counted in refused() and dropped (a real sender would not wait either).
  void Publish(std::int64_t now_us, can::CanBus& bus);
  [[nodiscard]] std::int64_t NextDueUs() const { return next_ < items_.size() ? items_[next_].t_us : kNeverUs; }
  [[nodiscard]] bool AtEnd() const { return next_ >= items_.size(); }
  [[nodiscard]] std::size_t size() const { return items_.size(); }
  [[nodiscard]] std::uint64_t refused() const { return refused_; }
  /// Stops publishing at t_us (frames due later are forgotten): a hand that goes silent.
  void StopAt(std::int64_t t_us);

 private:
  std::vector<Item> items_;
  std::size_t next_ = 0;
  std::uint64_t refused_ = 0;
};

/// A source played `scale` (>= 1) times slower than it was recorded, for a board slower than the
/// session's camera (e.g. the emulated one): frame k is due at t0 + scale * (its time - t0) on
/// the loop clock. The inner source keeps its own time line; only the clock it is shown is
/// scaled. Errors: the inner source's.
class ScaledFrameSource final : public FrameSource {
 public:
  ScaledFrameSource(std::unique_ptr<FrameSource> inner, std::int64_t t0_us, double scale)
      : inner_(std::move(inner)), t0_us_(t0_us), scale_(scale) {}
  [[nodiscard]] Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override;
  [[nodiscard]] bool AtEnd() const override { return inner_->AtEnd(); }
  [[nodiscard]] std::int64_t NextDueUs() const override;
  [[nodiscard]] std::uint64_t skipped() const override { return inner_->skipped(); }

 private:
  std::int64_t ToInner(std::int64_t t) const;
  std::int64_t ToLoop(std::int64_t t) const;
  std::unique_ptr<FrameSource> inner_;
  std::int64_t t0_us_;
  double scale_;
};

/// The simulated hand on CAN: frame i's joints (the model's actuated order) as one sample due
/// at `due(i)`: GW_JOINTS (counter i mod 256) or the Allegro FINGER_POSE frames of the plan's
/// hand id (fingers 0..3; the model must have joint_0.0 .. joint_15.0). kInvalidArgument from
/// the encoders (a joint out of the wire range).
Status ScheduleJointSample(std::span<const float> joints, std::uint8_t counter, std::int64_t t_us,
                           JointInput input, const can::CanIdPlan& plan, const HandModel& model,
                           ScheduledFrames& out);

/// The CAN frames of a session's can.log (classic data frames; others skipped and counted in
/// *skipped) on the loop clock of `source`.
void ScheduleSessionCan(const rec::SessionInfo& info, const SessionFrameSource& source, ScheduledFrames& out,
                        std::size_t* skipped);

}  // namespace gw::host
