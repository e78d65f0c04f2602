#pragma once
/// \file
/// DeformationFsm: the paper's three-state machine (Fig. 10) over the per-frame deformation
/// pulse, undeformed -> on-hold -> deformed, so that an isolated pulse is not a deformation.
///
/// Transitions (one Update per frame, n = consecutive pulses including the current one):
///   kUndeformed + pulse    -> kOnHold (n = 1), or kDeformed at once if hold_frames == 1
///   kUndeformed + no pulse -> kUndeformed
///   kOnHold     + pulse    -> kDeformed when n reaches hold_frames, else kOnHold
///   kOnHold     + no pulse -> kUndeformed (n = 0)
///   kDeformed   + any      -> kDeformed while release_frames == 0 (latched until Reset, as in
///                             the paper); otherwise back to kUndeformed after release_frames
///                             consecutive frames without pulse.
/// Onset: pulses from frame k on give kOnHold at k and kDeformed exactly at frame
/// k + hold_frames − 1 (the frame of the hold_frames-th consecutive pulse).
/// Memory: a few bytes. Complexity O(1). Allocation-free.

#include <cstdint>

#include "core/status.h"

namespace gw {

enum class FsmState : std::uint8_t { kUndeformed, kOnHold, kDeformed };

/// "undeformed", "on-hold", "deformed". Never null.
const char* FsmStateName(FsmState s);

struct FsmConfig {
  int hold_frames = 3;     ///< consecutive pulses (counting the first) to declare deformed, >= 1
  int release_frames = 0;  ///< 0 = deformed latches until Reset; else pulse-free frames to go back
};

/// kInvalidArgument naming the bad field.
[[nodiscard]] Status ValidateFsmConfig(const FsmConfig& config);

class DeformationFsm {
 public:
  DeformationFsm() = default;
  /// Validates and stores the config, then Resets. On error the previous config is kept.
  [[nodiscard]] Status Configure(const FsmConfig& config);
  /// Back to kUndeformed with all counters cleared.
  void Reset();
  /// Advances one frame; returns the new state.
  FsmState Update(bool pulse);
  [[nodiscard]] FsmState state() const { return state_; }
  /// True only on the frame whose Update moved the machine into kDeformed.
  [[nodiscard]] bool entered_deformed() const { return entered_deformed_; }
  /// Consecutive pulses so far (saturates).
  [[nodiscard]] int consecutive_pulses() const { return pulses_; }
  [[nodiscard]] const FsmConfig& config() const { return config_; }

 private:
  FsmConfig config_;
  FsmState state_ = FsmState::kUndeformed;
  int pulses_ = 0;
  int quiet_ = 0;
  bool entered_deformed_ = false;
};

}  // namespace gw
