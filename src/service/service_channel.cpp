#include "service/service_channel.h"

#include <iterator>

namespace gw {
namespace {

// No file to persist to: the write is applied in memory (the reply's message says so).
Status InMemoryOnly(const PipelineConfig&, const RunSettings&, void*) { return Status::Ok(); }

// The counters GetDiagnostics reports, in this order (names <= 23 characters).
constexpr const char* kCounterNames[] = {
    "frames",         "processed",   "skipped_maintenance", "skipped_stale",
    "skipped_source", "overload",    "events",              "measurements",
    "tx_sent",        "tx_dropped",  "tx_errors",           "bus_errors",
    "rx_error_frames", "service_errors", "rebuilds",        "rebuild_failures",
    // The sensor: stalls (the loop's), then the frame watchdog's steps (runtime/frame_watchdog.h).
    "sensor_stalls",  "sensor_stream_stops", "sensor_resets", "sensor_stream_starts",
    "sensor_stream_failures", "sensor_reset_failures", "sensor_recoveries", "sensor_backoff_ms",
};

}  // namespace

Status ServiceChannel::Init(PipelineConfig& live_config, const ServiceChannelOptions& options) {
  static_assert(std::size(kCounterNames) == kCounters);
  static_assert(kCounters <= service::kMaxCounters, "every counter must fit the response");
  const bool persisted = options.persist != nullptr;
  settings_ = options.settings;
  GW_RETURN_IF_ERROR(handler_.Init(live_config, settings_, persisted ? options.persist : &InMemoryOnly,
                                       persisted ? options.persist_ctx : nullptr));
  if (!persisted) handler_.set_write_note(kNotPersisted);
  model_ = options.model;
  arena_bytes_ = options.arena_bytes;
  width_ = live_config.intrinsics.width;
  height_ = live_config.intrinsics.height;
  handler_.set_check(&ServiceChannel::Check, this);
  for (std::size_t i = 0; i < kCounters; ++i) counters_[i].name = kCounterNames[i];
  diagnostics_.counters = counters_;
  handler_.set_diagnostics(&diagnostics_);
  Arena arena(std::span<std::byte>(memory_, kMemoryBytes));
  return endpoint_.Init(arena, handler_, options.endpoint);
}

Status ServiceChannel::Check(const PipelineConfig& c, void* ctx) {
  auto* ch = static_cast<ServiceChannel*>(ctx);
  if (c.intrinsics.width != ch->width_ || c.intrinsics.height != ch->height_) {
    return InvalidArgument("camera.width/camera.height are the sensor's (%ux%u): not writable while running",
                           unsigned{ch->width_}, unsigned{ch->height_});
  }
  if (ch->model_ == nullptr || ch->arena_bytes_ == 0) return Status::Ok();
  // The same sizing pass as at start-up (PipelineHost), on a probe: the live pipeline's
  // memory is fixed, so a candidate that needs more is refused now, not at the rebuild.
  Arena sizing;
  GW_RETURN_IF_ERROR(ch->probe_.Init(c, *ch->model_, sizing));
  const std::size_t need = sizing.used() + Arena::kSlack;
  if (need > ch->arena_bytes_) {
    return ResourceExhausted("capacity: needs %zu B of pipeline memory, %zu B reserved at start-up (restart to grow)",
                             need, ch->arena_bytes_);
  }
  return Status::Ok();
}

void ServiceChannel::Observe(const LoopDiagnostics& d) {
  for (std::size_t i = 0; i < kStageCount && i < d.stage_ns.size(); ++i) diagnostics_.stage_ns[i] = d.stage_ns[i];
  diagnostics_.signature = d.signature;
  if (d.counters == nullptr) return;
  const RunCounters& c = *d.counters;
  const WatchdogCounters w = d.watchdog != nullptr ? *d.watchdog : WatchdogCounters{};
  const std::uint64_t values[kCounters] = {
      c.frames,        c.processed,  c.maintenance_frames, c.stale_frames,
      d.source_skipped, c.overload_frames, c.events,        c.measurements,
      c.tx_sent,       d.tx_dropped, c.tx_errors,          d.bus_errors,
      c.rx_error_frames, c.service_errors, c.rebuilds,     c.rebuild_failures,
      c.stalls,        w.stream_stops, w.resets,           w.stream_starts,
      w.stream_stop_failures + w.stream_start_failures, w.reset_failures, w.recoveries,
      static_cast<std::uint64_t>(w.last_backoff_us / 1000),
  };
  for (std::size_t i = 0; i < kCounters; ++i) counters_[i].value = values[i];
}

}  // namespace gw
