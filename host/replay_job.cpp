#include "host/replay_job.h"

#include "host/log_epoch.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "host/output_file.h"
#include "host/replay_csv.h"
#include "host/session_replay.h"
#include "protocol/can_id_plan.h"
#include "runtime/bus_output.h"
#include "recording/session_text.h"

namespace gw::host {
namespace {


// The frames this replay would have put on the bus, as a candump -l log: a GW_MEASUREMENT per
// frame and a GW_EVENT per event (protocol/graspwatch.dbc), E2E-protected, on "can0".
class BusLog {
 public:
  Status Open(const std::string& path) { return out_.Open(path); }
  bool is_open() const { return out_.is_open(); }
  Status Frame(const host::ReplayFrame& f) {
    const BusOutputResult r = encoder_.Encode(
        f.out->measurements, f.out->events, [&](const can::CanFrame& frame, BusFrameKind) { Write(f.timestamp, frame); });
    GW_RETURN_IF_ERROR(r.first_error);
    return out_.stream() ? Status::Ok() : Unavailable("write error on %s", out_.path().c_str());
  }
  OutputFile& file() { return out_; }

 private:
  // Epoch times (host/log_epoch.h): the session's own, or its time line moved to start now.
  void Write(double t, const can::CanFrame& frame) {
    if (!epoch_set_) {
      epoch_us_ = SessionEpochOffsetUs(t, WallClockUs());
      epoch_set_ = true;
    }
    const double epoch_t = static_cast<double>(std::llround(t * 1e6) + epoch_us_) * 1e-6;
    out_.stream() << rec::FormatCandumpLine(rec::ToCanRecord(frame, epoch_t));
  }
  OutputFile out_;
  std::int64_t epoch_us_ = 0;
  bool epoch_set_ = false;
  BusOutput encoder_{can::CanIdPlan{}};
};

}  // namespace

int ReplayJob(const ReplayJobOptions& o) {
  Result<std::unique_ptr<host::SessionReplay>> replay = host::SessionReplay::Open(o.session, o.config);
  if (!replay.ok()) {
    std::fprintf(stderr, "graspwatch replay: %s\n", replay.status().message());
    return 2;
  }
  host::SessionReplay& r = **replay;
  for (const std::string& w : r.info().warnings) std::fprintf(stderr, "graspwatch replay: warning: %s\n", w.c_str());
  if (o.joints == "can") {
    Result<JointInput> input = ParseJointInput(o.joint_frames);
    Status u = input.ok() ? r.UseCanJoints(*input, static_cast<std::int64_t>(o.stale_ms * 1000.0)) : input.status();
    if (!u.ok()) {
      std::fprintf(stderr, "graspwatch replay: --joints can: %s\n", u.message());
      return 2;
    }
  }
  // The outputs: none of them an input or another output; each appears whole or not at all.
  const std::string inputs[] = {o.session, o.config};
  const std::pair<const char*, const std::string*> outputs[] = {{"--csv", &o.csv}, {"--events", &o.events}, {"--candump", &o.candump}};
  for (std::size_t i = 0; i < std::size(outputs); ++i) {
    Status c = CheckNotAnInput(*outputs[i].second, inputs, outputs[i].first);
    for (std::size_t j = 0; j < i && c.ok(); ++j) {
      const std::string earlier[] = {*outputs[j].second};
      if (!outputs[i].second->empty() && !CheckNotAnInput(*outputs[i].second, earlier, outputs[i].first).ok())
        c = InvalidArgument("%s and %s name the same file", outputs[j].first, outputs[i].first);
    }
    if (!c.ok()) {
      std::fprintf(stderr, "graspwatch replay: %s\n", c.message());
      return 2;
    }
  }
  OutputFile csv, events;
  if (!o.csv.empty()) {
    if (const Status c = csv.Open(o.csv); !c.ok()) {
      std::fprintf(stderr, "graspwatch replay: %s\n", c.message());
      return 2;
    }
    csv.stream() << ReplayCsvHeader();
  }
  if (!o.events.empty()) {
    if (const Status c = events.Open(o.events); !c.ok()) {
      std::fprintf(stderr, "graspwatch replay: %s\n", c.message());
      return 2;
    }
  }
  BusLog bus;
  if (!o.candump.empty()) {
    Status b = bus.Open(o.candump);
    if (!b.ok()) {
      std::fprintf(stderr, "graspwatch replay: %s\n", b.message());
      return 2;
    }
  }
  Status bus_status;
  Status s = r.Run([&](const host::ReplayFrame& f) {
    if (csv.is_open()) csv.stream() << ReplayCsvRow(f);
    if (bus.is_open() && bus_status.ok()) bus_status = bus.Frame(f);
    for (const GraspEvent& e : f.out->events) {
      const std::string line = host::EventLine(f.timestamp, e);
      if (!o.quiet) std::printf("%s\n", line.c_str());
      if (events.is_open()) events.stream() << line << '\n';
    }
  });
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch replay: %s: %s\n", o.session.c_str(), s.message());
    return 1;
  }
  if (s.ok()) s = bus_status;
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch replay: %s: %s\n", o.session.c_str(), s.message());
    return 1;
  }
  // Each output flushed, closed and renamed onto its name; a failure names the file (a full
  // disk, /dev/full).
  for (OutputFile* f : {&csv, &events, &bus.file()}) {
    if (!f->is_open()) continue;
    if (const Status c = f->Commit(); !c.ok()) {
      std::fprintf(stderr, "graspwatch replay: %s\n", c.message());
      return 1;
    }
  }
  if (o.joints == "can") {
    const JointTrackCounters& j = r.can_joint_counters();
    if (r.stale_frames() > 0)
      std::fprintf(stderr, "graspwatch replay: warning: %zu frames not processed: joints from can.log older than %.0f ms "
                   "(or none yet)\n", r.stale_frames(), o.stale_ms);
    if (!o.quiet)
      std::printf("joints from can.log: %llu samples, %llu decode errors, %llu of the other joint input\n",
                  static_cast<unsigned long long>(j.samples), static_cast<unsigned long long>(j.decode_errors),
                  static_cast<unsigned long long>(j.other_input));
  }
  if (!o.quiet)
    std::printf("replayed %zu frames of %s, pipeline %.2f ms/frame mean\n", r.scored().size(), o.session.c_str(),
                r.mean_ms());
  if (r.refused_frames() > 0) {
    // Not silent, not clean: the session holds joint samples no hand can have.
    std::fprintf(stderr, "graspwatch replay: %s: %zu frames not processed, their joints beyond the hand's limits (first: %s)\n",
                 o.session.c_str(), r.refused_frames(), r.first_refusal().c_str());
    return 1;
  }
  return 0;
}

}  // namespace gw::host
