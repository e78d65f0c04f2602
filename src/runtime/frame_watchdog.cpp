#include "runtime/frame_watchdog.h"

namespace gw {

namespace {

Status Check(const WatchdogConfig& config) {
  if (config.stall_us <= 0 || config.backoff_initial_us <= 0 || config.backoff_max_us < config.backoff_initial_us) {
    return InvalidArgument("watchdog: stall %lld us, back-off %lld..%lld us", static_cast<long long>(config.stall_us),
                           static_cast<long long>(config.backoff_initial_us), static_cast<long long>(config.backoff_max_us));
  }
  return Status::Ok();
}

}  // namespace

Status FrameWatchdog::Reconfigure(const WatchdogConfig& config) {
  GW_RETURN_IF_ERROR(Check(config));
  config_ = config;
  backoff_us_ = config.backoff_initial_us;
  return Status::Ok();
}

Status FrameWatchdog::Init(const WatchdogConfig& config, SensorActions& actions, std::int64_t now_us) {
  GW_RETURN_IF_ERROR(Check(config));
  *this = FrameWatchdog();
  config_ = config;
  actions_ = &actions;
  last_frame_us_ = now_us;  // the first frame is due within stall_us of start-up too
  backoff_us_ = config.backoff_initial_us;
  return Status::Ok();
}

void FrameWatchdog::OnFrame(std::int64_t now_us) {
  ++counters_.frames;
  last_frame_us_ = now_us;
  if (stalled_) {
    stalled_ = false;
    ++counters_.recoveries;
    backoff_us_ = config_.backoff_initial_us;
  }
}

void FrameWatchdog::Tick(std::int64_t now_us) {
  if (actions_ == nullptr) return;
  if (!stalled_) {
    if (now_us - last_frame_us_ < config_.stall_us) return;
    stalled_ = true;
    ++counters_.stalls;
    Attempt(now_us);
    return;
  }
  if (now_us >= next_attempt_us_) Attempt(now_us);
}

void FrameWatchdog::Attempt(std::int64_t now_us) {
  ++counters_.recovery_attempts;
  // Stop, reset, reopen; a failed step does not skip the later ones (a reset can fail on a
  // device that has already re-enumerated, and reopening is still the right thing to try).
  ++counters_.stream_stops;
  if (!actions_->StopStreams().ok()) ++counters_.stream_stop_failures;
  ++counters_.resets;
  if (!actions_->ResetDevice().ok()) ++counters_.reset_failures;
  ++counters_.stream_starts;
  if (!actions_->StartStreams().ok()) ++counters_.stream_start_failures;
  // The first attempt waits backoff_initial_us for a frame; each further one twice as long.
  counters_.last_backoff_us = backoff_us_;
  next_attempt_us_ = now_us + backoff_us_;
  backoff_us_ = backoff_us_ > config_.backoff_max_us / 2 ? config_.backoff_max_us : backoff_us_ * 2;
}

}  // namespace gw
