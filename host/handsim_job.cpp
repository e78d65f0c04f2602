#include "host/handsim_job.h"

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "can/socketcan_bus.h"
#include "protocol/allegro_frames.h"
#include "protocol/can_id_plan.h"
#include "recording/session.h"

namespace gw::host {
namespace {


std::int64_t HsMonotonicUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

void HsSleepUntilUs(std::int64_t t_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1'000'000);
  ts.tv_nsec = static_cast<long>((t_us % 1'000'000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

struct HsPose {
  std::int64_t offset_us = 0;  // session time of the frame, scaled, from frame 0
  can::CanFrame fingers[can::kAllegroFingers];
};

struct HsCounters {
  std::uint64_t ticks = 0, frames_sent = 0, retries = 0, dropped = 0, late_ticks = 0;
  std::int64_t max_late_us = 0;
  std::int64_t sync_wait_us = -1;
  std::size_t last_frame = 0;
};

int HsFail(const std::string& what, const Status& s) {
  std::fprintf(stderr, "graspwatch handsim: %s%s%s\n", what.c_str(), what.empty() ? "" : ": ", s.message());
  return 2;
}

Result<std::vector<HsPose>> HsLoadPoses(const HandsimJobOptions& o, const can::CanIdPlan& plan) {
  Result<std::unique_ptr<rec::SessionReader>> r = rec::OpenSession(o.session);
  if (!r.ok()) return r.status();
  rec::SessionReader& reader = **r;
  const rec::SessionInfo& info = reader.info();
  int column[can::kAllegroJoints];
  for (int j = 0; j < can::kAllegroJoints; ++j) {
    char name[32];
    std::snprintf(name, sizeof name, "joint_%d.0", j);
    auto it = std::find(info.joint_names.begin(), info.joint_names.end(), name);
    if (it == info.joint_names.end()) {
      return InvalidArgument("the session's hand is not an Allegro hand: no joint '%s' in joints.csv", name);
    }
    column[j] = static_cast<int>(it - info.joint_names.begin());
  }
  if (info.frames == 0) return InvalidArgument("the session has no frames");
  std::vector<HsPose> poses(info.frames);
  double ts0 = 0.0;
  rec::FrameView v;
  for (std::size_t i = 0; i < info.frames; ++i) {
    GW_RETURN_IF_ERROR(reader.View(i, v));
    if (i == 0) ts0 = v.timestamp;
    HsPose& p = poses[i];
    p.offset_us = static_cast<std::int64_t>(std::llround((v.timestamp - ts0) * o.time_scale * 1e6));
    for (int f = 0; f < can::kAllegroFingers; ++f) {
      can::AllegroFingerPose pose;
      pose.finger = static_cast<std::uint8_t>(f);
      for (int k = 0; k < 4; ++k) pose.joints[k] = v.joints[static_cast<std::size_t>(column[pose.first_joint() + k])];
      Status e = can::EncodeAllegroFingerPose(pose, plan.allegro_hand_id, p.fingers[f]);
      if (!e.ok()) return Status(e.code(), "frame %zu, finger %d: %s", i, f, e.message());
    }
  }
  return poses;
}

// Sends the four fingers of `pose`, retrying refused frames until `deadline_us`.
void HsSendPose(can::SocketCanBus& bus, const HsPose& pose, std::int64_t deadline_us, HsCounters& c) {
  for (const can::CanFrame& f : pose.fingers) {
    while (true) {
      const Status s = bus.Send(can::BusFrame::FromClassic(f));
      if (s.ok()) {
        ++c.frames_sent;
        break;
      }
      if (s.code() != StatusCode::kUnavailable || HsMonotonicUs() + 100 >= deadline_us) {
        ++c.dropped;
        break;
      }
      ++c.retries;
      HsSleepUntilUs(HsMonotonicUs() + 100);
    }
  }
}

}  // namespace

int HandsimJob(const HandsimJobOptions& o) {
  if (!(o.period_ms > 0.0) || !(o.time_scale > 0.0) || o.lead_ms < 0.0) {
    return HsFail("", InvalidArgument("--period-ms and --time-scale must be positive, --lead-ms not negative"));
  }
  can::CanIdPlan plan;
  plan.allegro_hand_id = static_cast<std::uint8_t>(o.hand_id);
  Result<std::vector<HsPose>> loaded = HsLoadPoses(o, plan);
  if (!loaded.ok()) return HsFail(o.session, loaded.status());
  const std::vector<HsPose>& poses = *loaded;

  if (o.realtime_priority) {
    sched_param sp{};
    sp.sched_priority = 50;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) std::perror("graspwatch handsim: SCHED_FIFO");
  }
  can::SocketCanBus tx;
  can::SocketCanOptions so;
  so.interface = o.can;
  so.error_frames = false;
  so.receive = false;  // a sender: nothing is queued for this socket
  Status st = tx.Open(so);
  if (!st.ok()) return HsFail(o.can, st);
  can::SocketCanBus rx;  // the heartbeat, for --sync
  if (!o.no_sync) {
    can::SocketCanOptions ro;
    ro.interface = o.can;
    ro.error_frames = false;
    ro.filter_id = static_cast<int>(plan.status);
    st = rx.Open(ro);
    if (!st.ok()) return HsFail(o.can, st);
  }

  const auto period_us = static_cast<std::int64_t>(std::llround(o.period_ms * 1000.0));
  const auto lead_us = static_cast<std::int64_t>(std::llround(o.lead_ms * 1000.0));
  const auto tail_us = static_cast<std::int64_t>(std::llround(std::max(0.0, o.tail_s) * 1e6));
  const std::int64_t started = HsMonotonicUs();
  const std::int64_t sync_deadline = started + static_cast<std::int64_t>(o.sync_timeout_s * 1e6);
  std::int64_t t0 = o.no_sync ? started : -1;  // the session's time origin on CLOCK_MONOTONIC
  const std::int64_t stop_after_us =
      o.stop_after_s >= 0.0 ? static_cast<std::int64_t>(std::llround(o.stop_after_s * 1e6)) : -1;
  if (!o.quiet)
    std::fprintf(stderr, "graspwatch handsim: %zu poses (%.2f s of session x %.2f) on %s every %.3f ms, lead %.1f ms, %s\n",
                 poses.size(), static_cast<double>(poses.back().offset_us) * 1e-6 / o.time_scale, o.time_scale,
                 o.can.c_str(), o.period_ms, o.lead_ms, o.no_sync ? "starting now" : "waiting for the first heartbeat");

  HsCounters c;
  std::size_t k = 0;
  std::int64_t tick = started;
  while (true) {
    const std::int64_t now = HsMonotonicUs();
    if (now - tick > period_us) {
      // Periods missed (the CPU was taken): the hand's next period starts now.
      ++c.late_ticks;
      c.max_late_us = std::max(c.max_late_us, now - tick);
      tick = now;
    }
    if (t0 < 0) {
      can::BusFrame f;
      bool got = false;
      while (rx.Receive(f, got).ok() && got) {
        if (!f.error && !f.extended && f.id == plan.status) {
          t0 = now;
          c.sync_wait_us = now - started;
          break;
        }
      }
      if (t0 >= 0) {
        rx.Close();
      } else if (now > sync_deadline) {
        std::fprintf(stderr, "graspwatch handsim: no heartbeat (0x%03X) on %s within %.0f s\n",
                     static_cast<unsigned>(plan.status), o.can.c_str(), o.sync_timeout_s);
        return 1;
      }
    }
    if (t0 >= 0) {
      const std::int64_t rel = now - t0;
      if (stop_after_us >= 0 && rel >= stop_after_us) break;
      if (rel > poses.back().offset_us - lead_us + tail_us) break;
      while (k + 1 < poses.size() && poses[k + 1].offset_us - lead_us <= rel) ++k;
    }
    ++c.ticks;
    c.last_frame = k;
    HsSendPose(tx, poses[k], tick + period_us, c);
    tick += period_us;
    HsSleepUntilUs(tick);
  }
  const double secs = static_cast<double>(HsMonotonicUs() - started) * 1e-6;
  std::printf("handsim: ticks=%llu frames_sent=%llu dropped=%llu retries=%llu late_ticks=%llu max_late_us=%lld "
              "sync_wait_ms=%.1f last_frame=%zu seconds=%.3f\n",
              static_cast<unsigned long long>(c.ticks), static_cast<unsigned long long>(c.frames_sent),
              static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.retries),
              static_cast<unsigned long long>(c.late_ticks), static_cast<long long>(c.max_late_us),
              static_cast<double>(c.sync_wait_us) * 1e-3, c.last_frame, secs);
  std::fflush(stdout);
  return 0;
}

}  // namespace gw::host
