#pragma once
/// \file
/// The one encoder from the pipeline's output to the bus: per processed frame a GW_MEASUREMENT
/// and then one GW_EVENT per event, in the pipeline's order, each E2E-protected with its own
/// counter sequence (protocol/measurement_frame.h, protocol/event_frame.h). `graspwatch run`'s
/// loop and `graspwatch replay --candump` both encode through it, so the log a replay writes
/// is the bus traffic the board would have sent.
///
/// Also the mapping of the pipeline's vocabulary (EventKind, FsmState, FrameMeasurements) onto
/// the wire's (WireEventKind, WireFsmState, MeasurementMessage): protocol/ knows nothing above
/// core/.
///
/// O(events) per frame, allocation-free: frames go to a caller's sink as they are encoded.

#include <cstdint>
#include <span>

#include "core/status.h"
#include "grasp/deformation_fsm.h"
#include "grasp/grasp_evaluation.h"
#include "protocol/can_frame.h"
#include "protocol/can_id_plan.h"
#include "protocol/e2e.h"
#include "protocol/event_frame.h"
#include "protocol/measurement_frame.h"

namespace gw {

/// The wire values are the pipeline's (static_asserts in bus_output.cpp).
can::WireFsmState ToWire(FsmState state);
can::WireEventKind ToWire(EventKind kind);
can::WireEvent ToWire(const GraspEvent& event);
/// A decoded event in the pipeline's terms (frame: the 24-bit wire index).
GraspEvent FromWire(const can::WireEvent& event);
/// The wire subset of the measurements: O and I as 0 when the object was not found, d(t)
/// clamped to [0, 1] (a NaN stays NaN, which the encoder refuses).
can::MeasurementMessage ToWire(const FrameMeasurements& m);

enum class BusFrameKind : std::uint8_t { kMeasurement, kEvent };

struct BusOutputResult {
  std::uint32_t frames = 0;  ///< handed to the sink
  std::uint32_t errors = 0;  ///< refused by an encoder (not handed on; its counter is spent)
  Status first_error;        ///< the first refusal's reason, OK when errors == 0
};

class BusOutput {
 public:
  explicit BusOutput(const can::CanIdPlan& plan) : measurement_id_(plan.measurement), event_id_(plan.event) {}

  /// Encodes one processed frame: the measurement, then each event. Calls
  /// `sink(const can::CanFrame&, BusFrameKind)` for every frame that encoded; a frame that did
  /// not is counted in the result and the rest are still encoded. Never allocates.
  template <typename Sink>
  BusOutputResult Encode(const FrameMeasurements& m, std::span<const GraspEvent> events, Sink&& sink) {
    BusOutputResult r;
    can::CanFrame frame;
    Take(r, can::EncodeMeasurement(ToWire(m), measurement_seq_.Next(), measurement_id_, frame), frame,
         BusFrameKind::kMeasurement, sink);
    for (const GraspEvent& e : events) {
      Take(r, can::EncodeEvent(ToWire(e), event_seq_.Next(), event_id_, frame), frame, BusFrameKind::kEvent, sink);
    }
    return r;
  }

  /// One calibration-drift GW_EVENT (the drift check's, runtime/run_loop.h's DriftMonitor):
  /// levels 0, `frame` the checked frame's index; on the events' counter sequence.
  template <typename Sink>
  BusOutputResult EncodeDrift(std::uint32_t frame, Sink&& sink) {
    BusOutputResult r;
    can::WireEvent e;
    e.kind = can::WireEventKind::kCalibrationDrift;
    e.frame = frame;
    can::CanFrame out;
    Take(r, can::EncodeEvent(e, event_seq_.Next(), event_id_, out), out, BusFrameKind::kEvent, sink);
    return r;
  }

 private:
  template <typename Sink>
  static void Take(BusOutputResult& r, const Status& s, const can::CanFrame& frame, BusFrameKind kind, Sink& sink) {
    if (s.ok()) {
      ++r.frames;
      sink(frame, kind);
      return;
    }
    if (r.errors++ == 0) r.first_error = s;
  }

  std::uint32_t measurement_id_;
  std::uint32_t event_id_;
  can::E2eSender measurement_seq_;
  can::E2eSender event_seq_;
};

}  // namespace gw
