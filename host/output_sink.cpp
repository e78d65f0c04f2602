#include "host/output_sink.h"

#include <cstdio>

#include "host/session_replay.h"
#include "recording/session.h"
#include "recording/session_text.h"
#include "runtime/bus_output.h"

namespace gw::host {

Status OutputSink::Open(const OutputSinkOptions& o, const can::CanIdPlan& plan) {
  quiet_ = o.quiet;
  print_ = o.print_frames;
  epoch_us_ = o.log_epoch_offset_us;
  GW_RETURN_IF_ERROR(rx_.Configure(plan, 0));
  if (!o.tx_log.empty()) {
    log_.open(o.tx_log);
    if (!log_) return Unavailable("cannot write %s", o.tx_log.c_str());
  }
  return Status::Ok();
}

void OutputSink::Frame(const can::CanFrame& f, std::int64_t t_us) {
  ++frames;
  if (log_.is_open() || print_) {
    const std::string line = rec::FormatCandumpLine(rec::ToCanRecord(f, static_cast<double>(t_us + epoch_us_) * 1e-6));
    if (log_.is_open()) log_ << line;
    if (print_) std::fputs(line.c_str(), stdout);
  }
  can::Received r;
  if (!rx_.Receive(f, r).ok()) {
    ++decode_errors;
    return;
  }
  if (r.kind == can::FrameKind::kEvent) {
    ++events;
    if (r.event.event.kind == can::WireEventKind::kCalibrationDrift) {
      ++drift_events;
      // Not a grasp event (no levels): the wire's name and the checked frame.
      if (!quiet_) {
        std::printf("t=%.6f frame=%u event=%s\n", static_cast<double>(t_us) * 1e-6, r.event.event.frame,
                    can::WireEventKindName(r.event.event.kind));
      }
    } else if (!quiet_) {
      std::printf("%s\n", EventLine(static_cast<double>(t_us) * 1e-6, FromWire(r.event.event)).c_str());
    }
  } else if (r.kind == can::FrameKind::kStatus) {
    ++status;
    errors = static_cast<std::uint8_t>(errors | r.status.errors);
  } else if (r.kind == can::FrameKind::kMeasurement) {
    ++measurements;
  }
}

bool OutputSink::Close() { return !log_.is_open() || static_cast<bool>(log_.flush()); }

}  // namespace gw::host
