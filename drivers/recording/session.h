#pragma once
/// \file
/// A recorded grasp session, whatever its form on disk: the camera, the hand and where it is
/// (rig), then per frame the depth (+ colour) image, the joint angles at that instant and,
/// optionally, the ground truth. Two forms implement it:
///  - the TUM-style folder (tum_session.h): rgb.txt, depth.txt, rgb/*.png, depth/*.png,
///    camera.yaml, hand.urdf, rig.yaml, joints.csv, truth.csv (see the README);
///  - the native recording `.gwrec` (gwrec_session.h): one FlatBuffers file, memory-mapped.
/// `OpenSession` / `CreateSession` pick the form from the path (a `.gwrec` file, else a folder).
///
/// This is the host side (drivers/): it may allocate while opening a session. Reading frame i
/// into a SessionFrame reuses that frame's buffers, so a replay loop allocates nothing once the
/// first frame has been read (the vectors keep their capacity).
/// Errors: kUnavailable (cannot open / read / write a file, naming it), kInvalidArgument or
/// kDataLoss (malformed or truncated content: the message names the file, the line or byte
/// offset and the field), kInvalidArgument for a frame index >= frames().

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/status.h"
#include "geometry/point.h"
#include "protocol/can_frame.h"

namespace gw::rec {

/// One row of truth.csv: 0/1 per frame.
struct FrameTruth {
  bool deformed = false;
  bool contact = false;
  bool in_hand = false;
};

/// A raw CAN frame as candump logs it (classic or FD, up to 64 data bytes).
struct CanRecord {
  double timestamp = 0.0;   ///< s
  std::uint32_t id = 0;     ///< 11- or 29-bit identifier
  bool extended = false;
  bool fd = false;
  std::uint8_t fd_flags = 0;  ///< CAN FD flags as candump's nibble: 1 = BRS, 2 = ESI (0 if classic)
  std::uint8_t len = 0;     ///< data bytes
  std::uint8_t data[64] = {};
  std::string interface;    ///< e.g. "can0"
};

/// The record of a classic frame seen at `timestamp` (s) on `interface`. The one conversion
/// of a frame into a record (sim's can.log, run's --can-log, replay's --candump).
inline CanRecord ToCanRecord(const can::CanFrame& frame, double timestamp, const char* interface = "can0") {
  CanRecord r;
  r.timestamp = timestamp;
  r.id = frame.id;
  r.extended = frame.extended;
  r.len = frame.len;
  for (std::uint8_t i = 0; i < frame.len && i < sizeof(frame.data); ++i) r.data[i] = frame.data[i];
  r.interface = interface;
  return r;
}

/// The classic frame a record holds. false (`out` untouched) for an FD record or one longer
/// than 8 bytes: not a frame of ours. The one conversion of a record into a frame.
inline bool ToCanFrame(const CanRecord& record, can::CanFrame& out) {
  if (record.fd || record.len > sizeof(out.data)) return false;
  out = can::CanFrame{};
  out.id = record.id;
  out.extended = record.extended;
  out.len = record.len;
  for (std::uint8_t i = 0; i < record.len; ++i) out.data[i] = record.data[i];
  return true;
}

struct SessionInfo {
  /// What the session shows, for grouping results ("sponge"); "" if unknown. Optional
  /// session.yaml in a folder; a field of the .gwrec.
  std::string object;
  std::string scenario;                     ///< e.g. "grasp", "slip", "no_contact"; optional
  /// The marker board on the hand (drivers/markerboard/board_yaml.h), verbatim text; "" if the
  /// session has none. Optional board.yaml in a folder; a field of the .gwrec. Not parsed here
  /// (graspwatch calibrate parses it). A simulated session's board sits at its rig's
  /// camera_T_base, so there camera_T_base is the board's truth: camera_T_board =
  /// camera_T_base · MA_T_FA⁻¹.
  std::string board_yaml;
  Intrinsics intrinsics;
  float depth_scale = 5000.0f;              ///< raw depth units per metre (TUM: 5000)
  std::string distortion_model = "plumb_bob";
  std::vector<double> distortion;           ///< as camera_info; the pipeline ignores it
  std::string urdf;                         ///< the hand's URDF text (hand.urdf)
  std::string base_link;                    ///< rig.yaml
  std::vector<std::string> fingertip_links; ///< rig.yaml, in the pipeline's order
  std::string palm_link;                    ///< rig.yaml
  /// camera <- hand base (rig.yaml camera_T_base, row-major 4x4 in the file).
  Eigen::Matrix4d camera_T_base = Eigen::Matrix4d::Identity();
  std::vector<std::string> joint_names;     ///< joints.csv header order (URDF joint names)
  std::size_t frames = 0;                   ///< depth frames that replay (depth.txt lines)
  bool has_rgb = false;
  bool has_truth = false;
  /// CAN frames of the whole session (can.log in candump format, or the .gwrec's), in order.
  std::vector<CanRecord> can;
  /// Things the reader skipped or could not match, each counted and described (never silent),
  /// e.g. "3 depth frames without a joint sample within 50 ms were skipped".
  std::vector<std::string> warnings;
};

struct SessionFrame {
  std::size_t index = 0;         ///< 0-based frame number in the session
  double timestamp = 0.0;        ///< s, the depth image's
  std::vector<std::uint16_t> depth;  ///< width x height, depth_scale units per metre, 0 = none
  std::vector<std::uint8_t> rgb;     ///< width x height x 3, or empty (no colour)
  std::vector<float> joints;         ///< rad (m for prismatic), SessionInfo::joint_names order
  bool has_truth = false;
  FrameTruth truth;
};

/// Frame i without copying: spans into the reader's memory (the .gwrec mapping, or the
/// reader's own decode buffers for a folder), valid until the next View/Read call or the
/// reader's destruction.
struct FrameView {
  std::size_t index = 0;
  double timestamp = 0.0;
  std::span<const std::uint16_t> depth;
  std::span<const std::uint8_t> rgb;   ///< empty if the session has no colour
  std::span<const float> joints;
  bool has_truth = false;
  FrameTruth truth;
};

class SessionReader {
 public:
  virtual ~SessionReader() = default;
  [[nodiscard]] virtual const SessionInfo& info() const = 0;
  /// Reads frame `i` (0 <= i < info().frames) into `out`, reusing its buffers.
  [[nodiscard]] virtual Status Read(std::size_t i, SessionFrame& out) = 0;
  /// Frame `i` as spans (zero-copy for .gwrec). Same errors as Read.
  [[nodiscard]] virtual Status View(std::size_t i, FrameView& out) = 0;
};

class SessionWriter {
 public:
  virtual ~SessionWriter() = default;
  /// Writes the session header (camera, URDF, rig, joint names). Once, before Append.
  [[nodiscard]] virtual Status Begin(const SessionInfo& info) = 0;
  /// Appends one frame (its index must be the number of frames appended so far).
  [[nodiscard]] virtual Status Append(const SessionFrame& frame) = 0;
  /// Flushes and closes; the session is complete only after Finish returned OK.
  [[nodiscard]] virtual Status Finish() = 0;
};

/// A folder (TUM-style) or a `.gwrec` file.
[[nodiscard]] Result<std::unique_ptr<SessionReader>> OpenSession(const std::string& path);
/// `.gwrec` suffix -> native recording (an existing file only replaced with `overwrite`), else a
/// TUM-style folder (must be empty or new; never overwritten). Both appear at their name only
/// complete (tum_session.h, gwrec_session.h).
[[nodiscard]] Result<std::unique_ptr<SessionWriter>> CreateSession(const std::string& path, bool overwrite = false);

}  // namespace gw::rec
