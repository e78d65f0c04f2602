#include "host/run_summary.h"

#include <sys/resource.h>

#include <cstdio>
#include <utility>

#include "protocol/status_frame.h"

namespace gw::host {

std::string StatusErrorNames(std::uint8_t bits) {
  std::string s;
  const std::pair<std::uint8_t, const char*> names[] = {{can::kErrorSensorStalled, "sensor-stalled"},
                                                        {can::kErrorJointsStale, "joints-stale"},
                                                        {can::kErrorCan, "can"},
                                                        {can::kErrorOverload, "overload"},
                                                        {can::kErrorCalibrationDrift, "calibration-drift"}};
  for (const auto& [bit, name] : names)
    if (bits & bit) s += (s.empty() ? "" : ",") + std::string(name);
  return s.empty() ? "none" : s;
}

void PrintRunSummary(const RunSummaryInputs& in) {
  const RunLoop& loop = *in.loop;
  const RunCounters& c = loop.counters();
  const can::TxQueue& q = loop.tx();
  std::printf(
      "graspwatch run: %llu frames, %llu processed, %llu stale (not processed), %llu refused (joints beyond the "
      "hand's limits), %llu in maintenance, "
      "%llu overloaded; %llu grasps ended; %llu events, %llu measurements, %llu status out; status errors seen: %s\n",
      static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.processed),
      static_cast<unsigned long long>(c.stale_frames), static_cast<unsigned long long>(c.refused_frames),
      static_cast<unsigned long long>(c.maintenance_frames),
      static_cast<unsigned long long>(c.overload_frames), static_cast<unsigned long long>(c.grasps_ended),
      static_cast<unsigned long long>(c.events),
      static_cast<unsigned long long>(c.measurements), static_cast<unsigned long long>(c.status_frames),
      StatusErrorNames(loop.errors_seen()).c_str());
  std::printf(
      "  tx: %llu sent, %llu refused by the bus (retried), queue high water %zu/%zu, dropped: event %llu, "
      "status %llu, measurement %llu, other %llu\n",
      static_cast<unsigned long long>(c.tx_sent), static_cast<unsigned long long>(c.tx_refused), q.high_water(),
      q.capacity(), static_cast<unsigned long long>(q.counters(can::TxClass::kEvent).dropped()),
      static_cast<unsigned long long>(q.counters(can::TxClass::kStatus).dropped()),
      static_cast<unsigned long long>(q.counters(can::TxClass::kMeasurement).dropped()),
      static_cast<unsigned long long>(q.counters(can::TxClass::kOther).dropped()));
  const JointTrackCounters& j = loop.joints().counters();
  std::printf(
      "  joints: %llu samples, %llu decode errors, %llu of the other input; rx %llu frames "
      "(%llu error frames); output decoded: %llu events, %llu status, %llu decode errors\n",
      static_cast<unsigned long long>(j.samples), static_cast<unsigned long long>(j.decode_errors),
      static_cast<unsigned long long>(j.other_input), static_cast<unsigned long long>(c.rx_frames),
      static_cast<unsigned long long>(c.rx_error_frames), static_cast<unsigned long long>(in.sink->events),
      static_cast<unsigned long long>(in.sink->status), static_cast<unsigned long long>(in.sink->decode_errors));
  // The bus's own counts and what the loop cost (the board test bounds its CPU under load).
  const can::BusCounters& b = in.bus->counters();
  rusage ru{};
  (void)getrusage(RUSAGE_SELF, &ru);
  const double cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
  const double wall_s = in.wall_s;
  std::printf(
      "  bus %s: rx %llu, tx %llu, rx dropped %llu, tx dropped %llu, error frames %llu (bus-off %llu, "
      "passive %llu, warning %llu, overflow %llu, restarted %llu), reopened %llu; cpu %.2f s in %.2f s\n",
      in.bus->name(), static_cast<unsigned long long>(b.rx_frames), static_cast<unsigned long long>(b.tx_frames),
      static_cast<unsigned long long>(b.rx_dropped), static_cast<unsigned long long>(b.tx_dropped),
      static_cast<unsigned long long>(b.error_frames), static_cast<unsigned long long>(b.bus_off),
      static_cast<unsigned long long>(b.error_passive), static_cast<unsigned long long>(b.error_warning),
      static_cast<unsigned long long>(b.rx_overflow), static_cast<unsigned long long>(b.restarted),
      static_cast<unsigned long long>(in.bus_reopened), cpu_s, wall_s);
  std::printf("  sensor: %llu stalls (no frame for %.0f ms)", static_cast<unsigned long long>(c.stalls),
              static_cast<double>(loop.stall_us()) * 1e-3);
  if (const FrameWatchdog* wd = loop.watchdog()) {
    const WatchdogCounters& w = wd->counters();
    std::printf(
        "; watchdog: %llu attempts, %llu stream stops (%llu failed), %llu resets (%llu failed), %llu stream "
        "starts (%llu failed), %llu recoveries, last back-off %lld ms, longest attempt %.1f ms",
        static_cast<unsigned long long>(w.recovery_attempts), static_cast<unsigned long long>(w.stream_stops),
        static_cast<unsigned long long>(w.stream_stop_failures), static_cast<unsigned long long>(w.resets),
        static_cast<unsigned long long>(w.reset_failures), static_cast<unsigned long long>(w.stream_starts),
        static_cast<unsigned long long>(w.stream_start_failures), static_cast<unsigned long long>(w.recoveries),
        static_cast<long long>(w.last_backoff_us / 1000), static_cast<double>(loop.longest_recovery_us()) * 1e-3);
    if (in.recovery != nullptr) {
      std::printf("; reset: %s", in.recovery->reset_name().c_str());
      if (!in.recovery->last_error().empty()) std::printf("; last failure: %s", in.recovery->last_error().c_str());
    }
  }
  std::printf("\n");
}

}  // namespace gw::host
