#pragma once
/// \file
/// What leaves the module during `graspwatch run`: every output frame decoded (event lines on
/// stdout, counts), optionally written as a candump -l log and printed.

#include <cstdint>
#include <fstream>
#include <string>

#include "protocol/can_frame.h"
#include "protocol/can_id_plan.h"
#include "protocol/frame_receiver.h"
#include "runtime/run_loop.h"

namespace gw::host {

struct OutputSinkOptions {
  std::string tx_log;        ///< candump -l log of every frame ("" none)
  bool print_frames = false; ///< every frame as a candump line on stdout
  bool quiet = false;        ///< no event lines
  /// Added to the loop time of every logged or printed frame: epoch times (host/log_epoch.h).
  std::int64_t log_epoch_offset_us = 0;
};

class OutputSink {
 public:
  /// Errors: the receiver's kInvalidArgument (plan), kUnavailable (the log cannot be written).
  [[nodiscard]] Status Open(const OutputSinkOptions& o, const can::CanIdPlan& plan);
  /// One frame the module sent at `t_us` (loop time; logged and printed at t_us +
  /// log_epoch_offset_us). Undecodable frames are counted.
  void Frame(const can::CanFrame& f, std::int64_t t_us);
  /// Flushes the log; false on a write error.
  [[nodiscard]] bool Close();

  std::uint64_t frames = 0, events = 0, status = 0, measurements = 0, decode_errors = 0;
  std::uint64_t drift_events = 0;  ///< of events, calibration-drift (the drift check's)
  std::uint8_t errors = 0;  ///< the status frames' error bits, ORed

 private:
  can::FrameReceiver rx_;
  std::ofstream log_;
  bool quiet_ = false;
  bool print_ = false;
  std::int64_t epoch_us_ = 0;
};

/// On a live bus (or a log input) the frames the loop sent are the output.
class SentObserver final : public RunObserver {
 public:
  explicit SentObserver(OutputSink& sink) : sink_(sink) {}
  void OnFrame(const RunFrame&) override {}
  void OnSent(const can::CanFrame& f, std::int64_t now_us) override { sink_.Frame(f, now_us); }

 private:
  OutputSink& sink_;
};

}  // namespace gw::host
