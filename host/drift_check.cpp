#include "host/drift_check.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gw::host {

void PoseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double& mm, double& deg) {
  mm = (a.translation() - b.translation()).norm() * 1000.0;
  deg = Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * (180.0 / 3.14159265358979323846);
}

Result<std::unique_ptr<BoardDriftCheck>> BoardDriftCheck::Create(const DriftCheckOptions& o) {
  RunSettings rs;
  rs.calibration = o.settings;
  GW_RETURN_IF_ERROR(ValidateRunSettings(rs));
  if (o.camera.k.width <= 0 || o.camera.k.height <= 0) {
    return InvalidArgument("drift check: the camera has no frame size");
  }
  if (!(o.time_scale >= 1.0)) return InvalidArgument("drift check: time_scale must be >= 1");
  auto det = board::AprilTagDetector::Create(o.board.family);
  GW_RETURN_IF_ERROR(det.status());
  std::unique_ptr<BoardDriftCheck> c(new BoardDriftCheck(o));
  c->detector_ = std::move(det).value();
  const auto pixels = static_cast<std::size_t>(o.camera.k.width) * static_cast<std::size_t>(o.camera.k.height);
  c->rgb_.assign(pixels * 3, 0);
  c->depth_.assign(pixels, 0);
  c->thread_ = std::thread([p = c.get()] { p->Run(); });
  return c;
}

BoardDriftCheck::BoardDriftCheck(const DriftCheckOptions& o) : o_(o) {
  max_mm_.store(o.settings.max_drift_mm);
  max_deg_.store(o.settings.max_drift_deg);
  SetPeriod(o.settings.check_hz);
}

BoardDriftCheck::~BoardDriftCheck() {
  if (thread_.joinable()) {
    // After the check in hand: the checker sees kStop at its next wait.
    int s = state_.load(std::memory_order_acquire);
    while (true) {
      if (s == kFilled) {
        state_.wait(kFilled, std::memory_order_acquire);
        s = state_.load(std::memory_order_acquire);
        continue;
      }
      if (state_.compare_exchange_weak(s, kStop, std::memory_order_acq_rel)) break;
    }
    state_.notify_all();
    thread_.join();
  }
}

void BoardDriftCheck::SetPeriod(float check_hz) {
  period_us_ = check_hz > 0.0f
                   ? static_cast<std::int64_t>(std::llround(1e6 / static_cast<double>(check_hz) * o_.time_scale))
                   : 0;
  due_set_ = false;  // the first frame after (re)enabling is checked
}

void BoardDriftCheck::Apply(const RunSettings& settings) {
  max_mm_.store(settings.calibration.max_drift_mm, std::memory_order_relaxed);
  max_deg_.store(settings.calibration.max_drift_deg, std::memory_order_relaxed);
  const std::int64_t before = period_us_;
  SetPeriod(settings.calibration.check_hz);
  if (period_us_ == before) due_set_ = true;  // unchanged: keep the phase
}

void BoardDriftCheck::Offer(const SensorFrame& f, std::int64_t now_us) {
  if (period_us_ <= 0) return;
  if (due_set_ && now_us < next_due_us_) return;
  if (state_.load(std::memory_order_acquire) != kIdle) {
    busy_.fetch_add(1, std::memory_order_relaxed);
    // Try again at the next frame: the check is due, the checker (or Poll) is not done yet.
    return;
  }
  if (f.rgb.size() != rgb_.size()) {
    wrong_size_.fetch_add(1, std::memory_order_relaxed);
    next_due_us_ = now_us + period_us_;
    due_set_ = true;
    return;
  }
  std::memcpy(rgb_.data(), f.rgb.data(), rgb_.size());
  has_depth_ = f.depth.size() == depth_.size();
  if (has_depth_) std::memcpy(depth_.data(), f.depth.data(), depth_.size() * sizeof(std::uint16_t));
  frame_index_ = f.index;
  next_due_us_ = (due_set_ ? std::max(next_due_us_ + period_us_, now_us) : now_us + period_us_);
  if (next_due_us_ <= now_us) next_due_us_ = now_us + period_us_;
  due_set_ = true;
  taken_.fetch_add(1, std::memory_order_relaxed);
  state_.store(kFilled, std::memory_order_release);
  state_.notify_all();
}

bool BoardDriftCheck::Poll(DriftReading& out) {
  if (state_.load(std::memory_order_acquire) != kDone) return false;
  out = reading_;
  state_.store(kIdle, std::memory_order_release);
  state_.notify_all();  // WaitIdle
  return true;
}

bool BoardDriftCheck::WaitIdle(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (state_.load(std::memory_order_acquire) == kFilled) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

DriftCheckStats BoardDriftCheck::stats() const {
  DriftCheckStats s;
  s.taken = taken_.load();
  s.busy = busy_.load();
  s.wrong_size = wrong_size_.load();
  s.checks = checks_.load();
  s.unseen = unseen_.load();
  s.errors = errors_.load();
  s.detect_ns_total = ns_total_.load();
  s.detect_ns_max = ns_max_.load();
  return s;
}

void BoardDriftCheck::Run() {
  // Low priority: the frame path's thread keeps the core when both want it (per-thread nice,
  // Linux). Failing to lower it is harmless.
  if (o_.low_priority) (void)setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 19);
  while (true) {
    const int s = state_.load(std::memory_order_acquire);
    if (s == kStop) return;
    if (s != kFilled) {
      state_.wait(s, std::memory_order_acquire);
      continue;
    }
    Check();
    state_.store(kDone, std::memory_order_release);
    state_.notify_all();
  }
}

void BoardDriftCheck::Check() {
  const auto t0 = std::chrono::steady_clock::now();
  BoardFrame bf;
  bf.index = static_cast<int>(frame_index_);
  const std::span<const std::uint16_t> depth =
      has_depth_ ? std::span<const std::uint16_t>(depth_) : std::span<const std::uint16_t>();
  const Status st = MeasureBoardFrame(*detector_, o_.board, o_.camera, rgb_, depth, bf);
  DriftReading r;
  r.frame = frame_index_;
  r.board_seen = st.ok() && bf.reject == BoardReject::kNone;
  if (!st.ok()) errors_.fetch_add(1, std::memory_order_relaxed);
  if (r.board_seen) {
    double mm = 0.0, deg = 0.0;
    PoseDistance(bf.camera_T_base, o_.rig, mm, deg);
    r.drift_mm = static_cast<float>(mm);
    r.drift_deg = static_cast<float>(deg);
    r.drifted = mm > static_cast<double>(max_mm_.load(std::memory_order_relaxed)) ||
                deg > static_cast<double>(max_deg_.load(std::memory_order_relaxed));
  } else {
    unseen_.fetch_add(1, std::memory_order_relaxed);
  }
  reading_ = r;
  const auto ns = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
  ns_total_.fetch_add(ns, std::memory_order_relaxed);
  std::uint64_t m = ns_max_.load(std::memory_order_relaxed);
  while (ns > m && !ns_max_.compare_exchange_weak(m, ns, std::memory_order_relaxed)) {
  }
  checks_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace gw::host
