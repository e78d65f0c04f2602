#pragma once
/// \file
/// AprilTag 3 (libapriltag) behind the form calibration/board_pose.h takes: tag id plus its
/// four corners, AprilTag's corner order, in the project's pixel convention (integer u, v are
/// pixel centres; AprilTag's own puts centres at +0.5, which Detect subtracts).
///
/// The library allocates on every call (quads, detections, its worker pool): this is start-up /
/// calibration code, never the frame path. Not thread-safe per object; one detector per thread.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "calibration/board_pose.h"
#include "calibration/marker_board.h"
#include "calibration/tag_pattern.h"
#include "core/status.h"

struct apriltag_detector;
struct apriltag_family;

namespace gw::board {

struct AprilTagOptions {
  /// Bit errors corrected (apriltag_detector_add_family_bits); more costs memory (36h11, 2: ~30 MB).
  int max_hamming = 1;
  /// Detections with a smaller decision margin (grey levels) are dropped.
  float min_decision_margin = 20.0f;
  /// 1 = full resolution (best corners); 2 = quads found at half resolution, 3-4x faster.
  float quad_decimate = 1.0f;
  int threads = 1;
};

class AprilTagDetector {
 public:
  /// Errors: kInvalidArgument for options out of range (max_hamming 0..3, decimate 1..4,
  /// threads 1..8); kResourceExhausted if the library cannot allocate its tables.
  [[nodiscard]] static Result<std::unique_ptr<AprilTagDetector>> Create(calib::TagFamily family,
                                                                        const AprilTagOptions& options = {});
  ~AprilTagDetector();
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;

  /// Tags in a grey image (width·height bytes, row-major), appended to `out` sorted by id; a
  /// tag id seen twice keeps the detection with the larger decision margin.
  /// Errors: kInvalidArgument for a wrong size (or width/height outside 1..8192).
  /// Complexity: the library's, O(pixels) plus O(quads); allocates.
  [[nodiscard]] Status Detect(std::span<const std::uint8_t> grey, int width, int height,
                              std::vector<calib::TagDetection>& out);
  /// The same on an RGB image (3·width·height bytes), converted to grey (channel mean).
  [[nodiscard]] Status DetectRgb(std::span<const std::uint8_t> rgb, int width, int height,
                                 std::vector<calib::TagDetection>& out);

 private:
  AprilTagDetector() = default;
  calib::TagFamily family_kind_ = calib::TagFamily::kTag36h11;
  apriltag_family* family_ = nullptr;
  apriltag_detector* td_ = nullptr;
  AprilTagOptions options_;
};

/// The printed pattern of tag `id` of `family` from libapriltag's tables (its codes, bit
/// positions, border): what the simulator draws (sim/marker_render.h).
/// Errors: kInvalidArgument for an id outside the family.
[[nodiscard]] Result<calib::TagPattern> AprilTagPattern(calib::TagFamily family, int id);

}  // namespace gw::board
