#include "host/replay_job.h"

#include <cstdio>
#include <fstream>
#include <string>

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
  Status Open(const std::string& path) {
    out_.open(path);
    if (!out_) return Unavailable("cannot write %s", path.c_str());
    return Status::Ok();
  }
  bool is_open() const { return out_.is_open(); }
  Status Frame(const host::ReplayFrame& f) {
    const BusOutputResult r = encoder_.Encode(
        f.out->measurements, f.out->events, [&](const can::CanFrame& frame, BusFrameKind) { Write(f.timestamp, frame); });
    GW_RETURN_IF_ERROR(r.first_error);
    return out_ ? Status::Ok() : Unavailable("write error on the candump log");
  }
  bool Flush() { return static_cast<bool>(out_.flush()); }

 private:
  void Write(double t, const can::CanFrame& frame) { out_ << rec::FormatCandumpLine(rec::ToCanRecord(frame, t)); }
  std::ofstream out_;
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
  std::ofstream csv, events;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) {
      std::fprintf(stderr, "graspwatch replay: cannot write %s\n", o.csv.c_str());
      return 2;
    }
    csv << ReplayCsvHeader();
  }
  if (!o.events.empty()) {
    events.open(o.events);
    if (!events) {
      std::fprintf(stderr, "graspwatch replay: cannot write %s\n", o.events.c_str());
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
    if (csv.is_open()) csv << ReplayCsvRow(f);
    if (bus.is_open() && bus_status.ok()) bus_status = bus.Frame(f);
    for (const GraspEvent& e : f.out->events) {
      const std::string line = host::EventLine(f.timestamp, e);
      if (!o.quiet) std::printf("%s\n", line.c_str());
      if (events.is_open()) events << line << '\n';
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
  // Each output flushed and closed, and a failure names the file (a full disk, /dev/full).
  const char* failed = nullptr;
  if (csv.is_open() && (!csv.flush() || (csv.close(), csv.fail()))) failed = o.csv.c_str();
  if (events.is_open() && (!events.flush() || (events.close(), events.fail())) && failed == nullptr) failed = o.events.c_str();
  if (bus.is_open() && !bus.Flush() && failed == nullptr) failed = o.candump.c_str();
  if (failed != nullptr) {
    std::fprintf(stderr, "graspwatch replay: write error on %s\n", failed);
    return 1;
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
