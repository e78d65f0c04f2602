#include "host/monitor_job.h"

#include <poll.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "can/candump_log_bus.h"
#include "can/error_frame.h"
#include "can/socketcan_bus.h"
#include "host/run_summary.h"
#include "protocol/frame_receiver.h"

namespace gw::host {
namespace {


std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

constexpr const char* kFingerNames[] = {"INDEX", "MIDDLE", "RING", "THUMB"};

std::string Hex(const std::uint8_t* data, int len) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string o;
  for (int i = 0; i < len; ++i) {
    o += kHex[data[i] >> 4];
    o += kHex[data[i] & 0xF];
  }
  return o.empty() ? "-" : o;
}

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  return buf;
}

struct IdStats {
  std::string name;
  std::uint64_t frames = 0;
  std::uint64_t errors = 0;
};

// All counters that can reveal a loss, summed, so one frame's losses are the difference.
struct LossSnapshot {
  std::uint64_t e2e_lost = 0, samples_lost = 0, poses_lost = 0;
  static LossSnapshot Of(const can::FrameReceiver& rx) {
    LossSnapshot s;
    s.e2e_lost = rx.event_e2e().lost_frames + rx.status_e2e().lost_frames + rx.measurement_e2e().lost_frames;
    s.samples_lost = rx.joint_counters().lost_samples;
    s.poses_lost = rx.arm_pose_counters().lost_poses;
    return s;
  }
  std::uint64_t total() const { return e2e_lost + samples_lost + poses_lost; }
};

class Monitor {
 public:
  Monitor(const can::CanIdPlan& plan, bool quiet) : plan_(plan), quiet_(quiet) {}
  Status Configure(int joints) { return rx_.Configure(plan_, joints); }

  void Malformed(const Status& s) {
    ++malformed_;
    Line(Printf("ERROR malformed: %s", s.message()));
  }

  void Frame(const can::BusFrame& f) {
    ++frames_;
    const std::string t = Printf("t=%lld.%06lld", static_cast<long long>(f.t_us / 1000000),
                                 static_cast<long long>(f.t_us % 1000000));
    if (f.error) {
      ++bus_errors_;
      char what[96];
      can::DescribeErrorFrame(f, what);
      Line(Printf("%s ERROR bus: %s (error frame class=0x%X data=%s)", t.c_str(), what, static_cast<unsigned>(f.id),
                  Hex(f.data, f.len).c_str()));
      return;
    }
    const std::string id = f.extended ? Printf("0x%08X", static_cast<unsigned>(f.id)) : Printf("0x%03X", static_cast<unsigned>(f.id));
    if (!f.IsClassicData()) {
      IdStats& st = Stats(f, "other");
      ++st.frames;
      ++other_;
      Line(Printf("%s %s %s len=%u%s", t.c_str(), id.c_str(), f.rtr ? "remote" : "other (CAN FD)", f.len,
                  f.rtr ? "" : (" data=" + Hex(f.data, f.len)).c_str()));
      return;
    }
    const can::CanFrame c = f.ToClassic();
    const LossSnapshot before = LossSnapshot::Of(rx_);
    can::Received r;
    const std::uint32_t crc_before = rx_.counters().crc_errors;
    const Status s = rx_.Receive(c, r);
    const char* name = KindName(r, c);
    IdStats& st = Stats(f, name);
    ++st.frames;
    if (!s.ok()) {
      ++st.errors;
      ++decode_errors_;
      Line(Printf("%s %s %s ERROR %s: %s data=%s", t.c_str(), id.c_str(), name,
                  rx_.counters().crc_errors > crc_before    ? "crc"
                  : s.code() == StatusCode::kDataLoss ? "data loss"
                                                      : "invalid",
                  s.message(), Hex(c.data, c.len).c_str()));
      return;
    }
    if (r.kind == can::FrameKind::kOther) ++other_;
    Line(Printf("%s %s %s%s", t.c_str(), id.c_str(), name, Describe(r, c).c_str()));
    const LossSnapshot after = LossSnapshot::Of(rx_);
    if (after.total() > before.total()) {
      ++st.errors;
      ++losses_;
      const char* unit = after.e2e_lost > before.e2e_lost ? "frame" : after.samples_lost > before.samples_lost ? "sample" : "pose";
      const std::uint64_t n = after.total() - before.total();
      Line(Printf("%s %s %s LOSS %llu %s%s before this one (counter jump)", t.c_str(), id.c_str(), name,
                  static_cast<unsigned long long>(n), unit, n == 1 ? "" : "s"));
    }
  }

  // Prints the summary; returns true when nothing wrong was seen.
  bool Summary(const can::BusCounters& bus, const char* source) {
    const can::ReceiveCounters& c = rx_.counters();
    const LossSnapshot loss = LossSnapshot::Of(rx_);
    const can::JointAssemblyCounters& j = rx_.joint_counters();
    const std::uint64_t dropped = bus.rx_dropped - std::min<std::uint64_t>(bus.rx_dropped, malformed_);
    std::printf("summary: %s: frames=%llu malformed=%llu crc_errors=%u invalid=%u wrong_length=%u sequence_errors=%u "
                "losses=%llu lost=%llu bus_errors=%llu rx_dropped=%llu other=%llu\n",
                source, static_cast<unsigned long long>(frames_), static_cast<unsigned long long>(malformed_),
                c.crc_errors, c.invalid, c.wrong_length, c.sequence_errors, static_cast<unsigned long long>(losses_),
                static_cast<unsigned long long>(loss.total()), static_cast<unsigned long long>(bus_errors_),
                static_cast<unsigned long long>(dropped), static_cast<unsigned long long>(other_));
    for (const auto& [key, st] : ids_) {
      const bool ext = (key >> 32) != 0;
      const unsigned id = static_cast<unsigned>(key & 0xFFFFFFFFu);
      std::printf("  %s %-32s frames=%llu errors=%llu\n", ext ? Printf("0x%08X", id).c_str() : Printf("0x%03X", id).c_str(),
                  st.name.c_str(), static_cast<unsigned long long>(st.frames), static_cast<unsigned long long>(st.errors));
    }
    if (bus.error_frames > 0) {
      std::printf("  bus: error_frames=%llu bus_off=%llu error_passive=%llu error_warning=%llu restarted=%llu "
                  "rx_overflow=%llu\n",
                  static_cast<unsigned long long>(bus.error_frames), static_cast<unsigned long long>(bus.bus_off),
                  static_cast<unsigned long long>(bus.error_passive), static_cast<unsigned long long>(bus.error_warning),
                  static_cast<unsigned long long>(bus.restarted), static_cast<unsigned long long>(bus.rx_overflow));
    }
    if (j.completed + j.torn_samples > 0 || rx_.allegro().completed() > 0 || rx_.arm_pose_counters().completed > 0) {
      std::printf("  samples: joints=%u torn=%u allegro=%u allegro_overwritten=%u arm_poses=%u arm_torn=%u\n", j.completed,
                  j.torn_samples, rx_.allegro().completed(), rx_.allegro().overwritten(),
                  rx_.arm_pose_counters().completed, rx_.arm_pose_counters().torn);
    }
    const bool errors = malformed_ != 0 || decode_errors_ != 0 || losses_ != 0 || bus_errors_ != 0 || dropped != 0 ||
                        bus.tx_dropped != 0;
    // Nothing to check is not a clean bus: an empty log, or a stream of which no frame is ours
    // (another hand id, another joint input, another bus).
    const bool nothing = frames_ == 0;
    const bool none_ours = !nothing && other_ == frames_;
    if (none_ours) {
      std::printf("  none of the %llu frames is a graspwatch frame or a joint frame of this input (--hand-id %u, "
                  "--joints): another hand or bus?\n",
                  static_cast<unsigned long long>(frames_), static_cast<unsigned>(plan_.allegro_hand_id));
    }
    const bool clean = !errors && !nothing && !none_ours;
    std::printf("result: %s\n", errors ? "errors found" : nothing ? "no frames" : none_ours ? "no frame decoded" : "clean");
    return clean;
  }

 private:
  void Line(const std::string& s) {
    if (!quiet_) std::printf("%s\n", s.c_str());
  }

  IdStats& Stats(const can::BusFrame& f, const char* name) {
    const std::uint64_t key = (f.extended ? (1ull << 32) : 0ull) | f.id;
    IdStats& st = ids_[key];
    if (st.name.empty() || st.name == "other") st.name = name;
    return st;
  }

  const char* KindName(const can::Received& r, const can::CanFrame& c) const {
    switch (r.kind) {
      case can::FrameKind::kEvent: return "GW_EVENT";
      case can::FrameKind::kStatus: return "GW_STATUS";
      case can::FrameKind::kMeasurement: return "GW_MEASUREMENT";
      case can::FrameKind::kJoints: return "GW_JOINTS";
      case can::FrameKind::kArmPosePosition: return "GW_ARM_POSE_POSITION";
      case can::FrameKind::kArmPoseOrientation: return "GW_ARM_POSE_ORIENTATION";
      case can::FrameKind::kAllegroFingerPose: {
        static constexpr const char* kNames[] = {"ALLEGRO_FINGER_POSE_INDEX", "ALLEGRO_FINGER_POSE_MIDDLE",
                                                 "ALLEGRO_FINGER_POSE_RING", "ALLEGRO_FINGER_POSE_THUMB"};
        const std::uint32_t base = can::AllegroFingerPoseId(0, plan_.allegro_hand_id);
        return kNames[((c.id - base) >> 2) & 3u];
      }
      case can::FrameKind::kOther: break;
    }
    return can::IsAllegroId(c.id) ? "allegro (not decoded)" : "other";
  }

  std::string Describe(const can::Received& r, const can::CanFrame& c) const {
    auto ctr = [](const can::E2eInfo& e) { return Printf(" ctr=%u crc ok", e.counter); };
    switch (r.kind) {
      case can::FrameKind::kEvent: {
        const can::WireEvent& e = r.event.event;
        return Printf(" kind=%s level=%.4f I/O=%.4f frame=%u", can::WireEventKindName(e.kind), static_cast<double>(e.deformation_level),
                      static_cast<double>(e.intersection_level), e.frame) +
               ctr(r.event.e2e);
      }
      case can::FrameKind::kStatus: {
        const can::StatusMessage& m = r.status;
        return Printf(" state=%s fps=%.2f errors=%s uptime=%us", can::ModuleStateName(m.state), static_cast<double>(m.fps),
                      StatusErrorNames(m.errors).c_str(), m.uptime_s) +
               ctr(m.e2e);
      }
      case can::FrameKind::kMeasurement: {
        const can::MeasurementMessage& m = r.measurement;
        const std::string o = m.object_found ? Printf("%.2f", m.object_volume * 1e6) : std::string("n/a");
        const std::string i = m.object_found ? Printf("%.2f", m.intersection_volume * 1e6) : std::string("n/a");
        return Printf(" fsm=%s d=%.3f H=%.2f O=%s I=%s cm3", can::WireFsmStateName(m.fsm), static_cast<double>(m.deformation_level),
                      m.hand_volume * 1e6, o.c_str(), i.c_str()) +
               ctr(m.e2e);
      }
      case can::FrameKind::kJoints: {
        can::JointFrame jf;
        if (!can::DecodeJointFrame(c, plan_.joints, jf).ok()) return "";
        std::string o = Printf(" sample=%u frame=%u/%u joints=", jf.counter, jf.frame_index, jf.last_frame);
        for (int k = 0; k < jf.present; ++k) o += Printf(k ? ",%.4f" : "%.4f", static_cast<double>(jf.joints[k]));
        return o + (r.complete ? Printf(" (sample of %zu joints complete)", rx_.joints().size()) : std::string());
      }
      case can::FrameKind::kArmPosePosition: {
        can::ArmPose half;
        if (!can::DecodeArmPosePosition(c, plan_.arm_pose_position, half).ok()) return "";
        return Printf(" ctr=%u x=%.4f y=%.4f z=%.4f m", half.counter, half.position[0], half.position[1], half.position[2]) +
               (r.complete ? " (pose complete)" : "");
      }
      case can::FrameKind::kArmPoseOrientation: {
        can::ArmPose half;
        if (!can::DecodeArmPoseOrientation(c, plan_.arm_pose_orientation, half).ok()) return "";
        const double* q = half.orientation;
        return Printf(" ctr=%u q=(%.4f, %.4f, %.4f, %.4f)", half.counter, q[0], q[1], q[2], q[3]) +
               (r.complete ? " (pose complete)" : "");
      }
      case can::FrameKind::kAllegroFingerPose: {
        const can::AllegroFingerPose& p = r.finger;
        std::string o = Printf(" hand=%u joints %d-%d deg=", plan_.allegro_hand_id, p.first_joint(), p.first_joint() + 3);
        for (int k = 0; k < 4; ++k) {
          o += Printf(k ? ",%.2f" : "%.2f", static_cast<double>(p.joints[k]) * 180.0 / 3.14159265358979323846);
        }
        return o + (r.complete ? " (hand complete)" : "");
      }
      case can::FrameKind::kOther: break;
    }
    return Printf(" len=%u data=%s", c.len, Hex(c.data, c.len).c_str());
  }

  can::CanIdPlan plan_;
  bool quiet_;
  can::FrameReceiver rx_;
  std::map<std::uint64_t, IdStats> ids_;
  std::uint64_t frames_ = 0, malformed_ = 0, decode_errors_ = 0, losses_ = 0, bus_errors_ = 0, other_ = 0;
};

}  // namespace

int MonitorJob(const MonitorJobOptions& o) {
  if (o.log.empty() == o.iface.empty()) {
    std::fprintf(stderr, "graspwatch monitor: give either --can IFACE or a candump LOG\n");
    return 2;
  }
  if (o.hand_id < 0 || o.hand_id > 3) {
    std::fprintf(stderr, "graspwatch monitor: --hand-id must be 0..3, got %d\n", o.hand_id);
    return 2;
  }
  can::CanIdPlan plan;
  plan.allegro_hand_id = static_cast<std::uint8_t>(o.hand_id);
  Monitor monitor(plan, o.quiet);
  if (const Status s = monitor.Configure(o.joints); !s.ok()) {
    std::fprintf(stderr, "graspwatch monitor: %s\n", s.message());
    return 2;
  }
  std::unique_ptr<can::CanBus> bus;
  if (!o.iface.empty()) {
    auto live = std::make_unique<can::SocketCanBus>();
    can::SocketCanOptions so;
    so.interface = o.iface;
    so.fd = o.fd;
    if (const Status s = live->Open(so); !s.ok()) {
      std::fprintf(stderr, "graspwatch monitor: %s\n", s.message());
      return 2;
    }
    bus = std::move(live);
  } else {
    auto file = std::make_unique<can::CandumpLogBus>();
    can::CandumpLogOptions lo;
    lo.read_path = o.log;
    if (const Status s = file->Open(lo); !s.ok()) {
      std::fprintf(stderr, "graspwatch monitor: %s\n", s.message());
      return 2;
    }
    bus = std::move(file);
  }
  // A live bus or a FIFO is watched as it happens: a line per frame out at once, also into a
  // pipe or a file (stdout is line-buffered then); a log file is read at full speed.
  std::error_code ec;
  if (!o.iface.empty() || !std::filesystem::is_regular_file(o.log, ec)) std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // A signal ends the watch with the summary, on a bus or in a log (a FIFO may never end).
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  bool io_error = false;
  while (!g_stop) {
    can::BusFrame f;
    bool got = false;
    const Status s = bus->Receive(f, got);
    if (!s.ok()) {
      if (s.code() == StatusCode::kDataLoss) {
        monitor.Malformed(s);
        continue;
      }
      std::fprintf(stderr, "graspwatch monitor: %s\n", s.message());
      io_error = true;
      break;
    }
    if (got) {
      monitor.Frame(f);
      continue;
    }
    if (bus->AtEnd()) break;
    pollfd p{bus->PollFd(), POLLIN, 0};
    if (p.fd >= 0) ::poll(&p, 1, 200);
  }
  std::fflush(stdout);
  const bool clean = monitor.Summary(bus->counters(), bus->name());
  std::fflush(stdout);
  if (io_error) return 2;
  return clean ? 0 : 1;
}

}  // namespace gw::host
