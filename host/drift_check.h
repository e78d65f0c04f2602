#pragma once
/// \file
/// The marker board's drift check in `graspwatch run` (issue #19): the sensor knocked out of
/// place is the fault it catches. A DriftMonitor (runtime/run_loop.h) whose detection runs on a
/// thread of its own, at low priority (nice 19), off the frame path:
///
///   loop thread: Offer(frame) -- a check due (calibration.check_hz on the loop clock) and the
///                checker idle? copy RGB (+ depth) into the preallocated buffer, hand it over
///                (one atomic store + a futex wake); otherwise return at once
///   checker:     libapriltag + EstimateBoardPose (host/board_frame.h: calibrate's own per-frame
///                rules) -> camera_T_base_i, compared with the configured rig:
///                drift = |t_i - t_rig| (mm), angle(R_i · R_rigᵀ) (deg)
///   loop thread: Poll() -- the finished reading, the buffer free again
///
/// The handoff is a three-state atomic (idle -> filled by the loop -> done by the checker ->
/// idle by the loop's Poll): nothing is locked, the frame path never waits for the checker, and
/// a check not finished when the next one is due is skipped (counted in busy). Offer and Poll
/// allocate nothing; the checker's own memory is the two frame buffers (3·w·h + 2·w·h bytes,
/// allocated by Create) plus what libapriltag and the detections allocate per check (bounded by
/// the image size and the family's tables, freed after each check).
/// A reading is drifted when the translation exceeds calibration.max_drift_mm or the rotation
/// calibration.max_drift_deg; the run loop turns the first drifted reading of an episode into
/// the status bit and one calibration-drift event. A frame where the board is not measured
/// (hidden by the hand, too few tags) is a reading with board_seen = false.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "calibration/marker_board.h"
#include "core/status.h"
#include "host/board_frame.h"
#include "protocol/run_settings.h"
#include "runtime/run_loop.h"

namespace gw::host {

struct DriftCheckOptions {
  calib::MarkerBoard board;
  BoardCamera camera;  ///< intrinsics (frame size) and depth unit
  /// The configured rig: camera_T_base the pipeline runs with (graspwatch.yaml / rig.yaml).
  Eigen::Isometry3d rig = Eigen::Isometry3d::Identity();
  CalibrationSettings settings;
  /// Loop-clock microseconds per real microsecond of check period (run --time-scale).
  double time_scale = 1.0;
  bool low_priority = true;  ///< nice 19 for the checker thread
};

/// Counts and the detection's cost (each read atomically; together only roughly consistent).
struct DriftCheckStats {
  std::uint64_t taken = 0;      ///< frames copied for a check
  std::uint64_t busy = 0;       ///< checks due while the checker was still busy (skipped)
  std::uint64_t wrong_size = 0; ///< frames without colour or of another size (not taken)
  std::uint64_t checks = 0;     ///< checks finished
  std::uint64_t unseen = 0;     ///< of them, the board not measured
  std::uint64_t errors = 0;     ///< the detector refused the image
  std::uint64_t detect_ns_total = 0;  ///< wall time of the checks (detection + solve)
  std::uint64_t detect_ns_max = 0;
};

class BoardDriftCheck final : public DriftMonitor {
 public:
  /// Validates the settings (ValidateRunSettings's rules), creates the detector, allocates the
  /// buffers and starts the checker. Errors: kInvalidArgument (settings, a camera without a
  /// frame size), the detector's.
  [[nodiscard]] static Result<std::unique_ptr<BoardDriftCheck>> Create(const DriftCheckOptions& o);
  /// Stops the checker (after the check in hand) and joins it.
  ~BoardDriftCheck() override;
  BoardDriftCheck(const BoardDriftCheck&) = delete;
  BoardDriftCheck& operator=(const BoardDriftCheck&) = delete;

  /// O(1), or O(pixels) (two memcpy) when it takes the frame. No allocation, no lock.
  void Offer(const SensorFrame& frame, std::int64_t now_us) override;
  /// O(1), no allocation, no lock.
  bool Poll(DriftReading& out) override;
  /// calibration.* as written through the service channel (check_hz from the next Offer on, the
  /// limits from the next check on).
  void Apply(const RunSettings& settings) override;

  /// For tests and measurements: waits until no check is in hand (the last one finished, or
  /// none was taken); false on timeout. Blocks the caller: never on the frame path.
  bool WaitIdle(std::chrono::milliseconds timeout);
  [[nodiscard]] DriftCheckStats stats() const;
  /// The check period on the loop clock, µs (0: off).
  [[nodiscard]] std::int64_t period_us() const { return period_us_; }

 private:
  enum State : int { kIdle = 0, kFilled = 1, kDone = 2, kStop = 3 };
  explicit BoardDriftCheck(const DriftCheckOptions& o);
  void SetPeriod(float check_hz);
  void Run();
  void Check();

  DriftCheckOptions o_;
  std::unique_ptr<board::AprilTagDetector> detector_;
  std::vector<std::uint8_t> rgb_;
  std::vector<std::uint16_t> depth_;
  bool has_depth_ = false;           // written by the loop before kFilled
  std::uint32_t frame_index_ = 0;    // written by the loop before kFilled
  DriftReading reading_;             // written by the checker before kDone
  std::atomic<int> state_{kIdle};
  std::atomic<float> max_mm_{5.0f}, max_deg_{1.0f};
  // Loop thread only.
  std::int64_t period_us_ = 0;
  std::int64_t next_due_us_ = 0;
  bool due_set_ = false;
  std::atomic<std::uint64_t> taken_{0}, busy_{0}, wrong_size_{0}, checks_{0}, unseen_{0}, errors_{0};
  std::atomic<std::uint64_t> ns_total_{0}, ns_max_{0};
  std::thread thread_;
};

/// The angle of R_a · R_bᵀ, degrees, and |t_a - t_b|, mm: how far `a` is from `b`.
void PoseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double& mm, double& deg);

}  // namespace gw::host
