#pragma once
/// \file
/// The text files of a TUM-style session folder (tum_session.h), decoded from memory and encoded
/// back: the TUM image lists (rgb.txt, depth.txt), camera.yaml, rig.yaml, joints.csv, truth.csv
/// and can.log (candump -l). Pure: no file access; the caller reads the bytes.
///
/// Every decoder takes the file's text and the name to use in messages (default: the file's name
/// in the folder) and returns the decoded struct, or kInvalidArgument whose message names the
/// file, the line (1-based, or the YAML node's line) and the field, e.g.
/// "joints.csv line 12: expected 9 columns (as the header), got 8". Lines may end in "\n" or
/// "\r\n". Numbers must be finite. Every encoder writes what its decoder reads back exactly
/// (floats and doubles in their shortest round-trip form; timestamps "%.6f", microseconds, as
/// TUM), so a writer can validate what it writes by decoding it.
/// Memory: the decoded struct (and, for YAML, yaml-cpp's temporary node tree).

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "geometry/point.h"
#include "recording/session.h"

namespace gw::rec {

/// Seconds as TUM writes them: "%.6f" (e.g. "1305031102.175304").
std::string FormatTimestamp(double seconds);

// ---------------------------------------------------------------------------------------------
// rgb.txt / depth.txt

struct TumEntry {
  double timestamp = 0.0;  ///< s
  std::string file;        ///< relative to the session folder, e.g. "depth/1305031102.160407.png"
  std::size_t line = 0;    ///< 1-based line in the list (decoder output; ignored by the encoder)
};

/// Decodes a TUM image list: one `timestamp filename` per line (space or tab separated), lines
/// whose first non-blank character is '#' are comments, blank lines are skipped. Timestamps must
/// be finite and non-decreasing; filenames relative (no leading '/', no ".." component, no
/// control characters). Errors name the line. Complexity: O(text size).
[[nodiscard]] Result<std::vector<TumEntry>> ParseTumList(std::string_view text,
                                                         std::string_view name = "depth.txt");

/// TUM's three comment lines for `what` ("depth maps" / "color images").
std::string FormatTumListHeader(std::string_view what);
/// One line "timestamp file\n". Complexity: O(file length).
std::string FormatTumLine(const TumEntry& entry);

// ---------------------------------------------------------------------------------------------
// camera.yaml

struct CameraYaml {
  Intrinsics intrinsics;          ///< fx = K[0], fy = K[4], cx = K[2], cy = K[5]; image size
  std::string camera_name;        ///< optional
  std::string distortion_model = "plumb_bob";
  std::vector<double> distortion; ///< distortion_coefficients.data
  float depth_scale = 5000.0f;    ///< raw depth units per metre (default 5000 if absent)
  /// Things read but not used, counted: unknown keys, a non-zero skew K[1].
  std::vector<std::string> warnings;
};

/// Decodes a ROS camera_info YAML plus `depth_scale`:
///   image_width / image_height (integers 1..8192), camera_name (optional),
///   camera_matrix {rows: 3, cols: 3, data: [9 numbers]} (fx, fy > 0, last row 0 0 1),
///   distortion_model (optional, default plumb_bob), distortion_coefficients {rows, cols, data}
///   (optional; rows*cols == data size), rectification_matrix / projection_matrix (ignored),
///   depth_scale (optional, > 0).
/// Errors: kInvalidArgument naming the line and key (YAML syntax errors too).
/// Complexity: O(text size).
[[nodiscard]] Result<CameraYaml> ParseCameraYaml(std::string_view text,
                                                 std::string_view name = "camera.yaml");

/// Writes exactly the YAML above (with an identity rectification matrix and the matching
/// projection matrix, so ROS tools read it too).
std::string FormatCameraYaml(const CameraYaml& camera);

// ---------------------------------------------------------------------------------------------
// rig.yaml

struct RigYaml {
  std::string base_link;
  std::vector<std::string> fingertip_links;  ///< 1..8, distinct
  std::string palm_link;
  Eigen::Matrix4d camera_T_base = Eigen::Matrix4d::Identity();
  std::vector<std::string> warnings;  ///< unknown keys ignored, counted
};

/// Decodes `base_link: str`, `fingertip_links: [str...]` (1..8 distinct names), `palm_link: str`,
/// `camera_T_base: [16 numbers]` (row-major 4x4; last row exactly 0 0 0 1; 3x3 block a rotation:
/// max |R^T R - I| <= 1e-3 and det > 0 — the message says which check failed). Names are
/// non-empty without control characters. Unknown keys are ignored and listed in warnings.
/// Complexity: O(text size).
[[nodiscard]] Result<RigYaml> ParseRigYaml(std::string_view text,
                                           std::string_view name = "rig.yaml");

/// Writes the YAML above.
std::string FormatRigYaml(const RigYaml& rig);

// ---------------------------------------------------------------------------------------------
// session.yaml (optional): labels for grouping results

struct SessionYaml {
  std::string object;    ///< e.g. "sponge"; "" if absent
  std::string scenario;  ///< e.g. "grasp", "slip", "no_contact"; "" if absent
  std::vector<std::string> warnings;  ///< unknown keys ignored, counted
};

/// Decodes `object: name` and `scenario: name` (both optional; present -> non-empty names
/// without control characters). Unknown keys are ignored and listed in warnings.
/// Complexity: O(text size).
[[nodiscard]] Result<SessionYaml> ParseSessionYaml(std::string_view text,
                                                   std::string_view name = "session.yaml");

/// Writes the YAML above (only the non-empty keys).
std::string FormatSessionYaml(const SessionYaml& s);

// ---------------------------------------------------------------------------------------------
// joints.csv

struct JointRow {
  double timestamp = 0.0;     ///< s
  std::vector<float> values;  ///< rad (m for prismatic), header order
};

struct JointsCsv {
  std::vector<std::string> names;  ///< the header after "timestamp"
  std::vector<JointRow> rows;
};

/// Decodes a header `timestamp,<joint names...>` (distinct, non-empty names) then rows of
/// numbers; fields are comma-separated and trimmed of spaces/tabs; blank lines are skipped.
/// Every row has the header's column count; timestamps are non-decreasing; values are finite
/// floats. Errors name the line (and column). Complexity: O(text size).
[[nodiscard]] Result<JointsCsv> ParseJointsCsv(std::string_view text,
                                               std::string_view name = "joints.csv");

/// "timestamp,<names>\n".
std::string FormatJointsHeader(std::span<const std::string> names);
/// "<timestamp>,<values>\n", values in their shortest round-trip form.
std::string FormatJointsRow(double timestamp, std::span<const float> values);

// ---------------------------------------------------------------------------------------------
// truth.csv

struct TruthRow {
  double timestamp = 0.0;
  FrameTruth truth;
};

struct TruthCsv {
  std::vector<TruthRow> rows;
  std::vector<std::string> ignored_columns;  ///< extra header columns, in order (values unread)
};

/// Decodes a header naming `timestamp`, `deformed`, `contact`, `in_hand` in any order (extra
/// columns are ignored and listed in ignored_columns; duplicates are errors), then rows with the
/// header's column count, flags 0 or 1, timestamps non-decreasing. Errors name the line and
/// column. Complexity: O(text size).
[[nodiscard]] Result<TruthCsv> ParseTruthCsv(std::string_view text,
                                             std::string_view name = "truth.csv");

/// "timestamp,deformed,contact,in_hand\n".
std::string FormatTruthHeader();
std::string FormatTruthRow(double timestamp, const FrameTruth& truth);

// ---------------------------------------------------------------------------------------------
// can.log (candump -l)

struct CanLog {
  std::vector<CanRecord> records;
  /// Lines read but not representable in CanRecord, counted (the caller reports them): remote
  /// (RTR) frames and error frames (id bit 29).
  std::size_t remote_frames = 0;
  std::size_t error_frames = 0;
};

/// Decodes candump's log format, one frame per line, with the codec of drivers/can
/// (can/candump_line.h: classic, extended, remote, CAN FD with its BRS/ESI flags, error frames):
///   `(1700000000.123456) can0 123#DEADBEEF`   classic: 3 hex digits id (<= 0x7FF), 0..8 bytes
///   `(...) can0 12345678#00`                   extended: 8 hex digits (<= 0x1FFFFFFF)
///   `(...) can0 123#R` or `123#R4`             remote frame (counted, not stored)
///   `(...) can0 123##1DEADBEEF`                CAN FD: flags nibble (BRS 1, ESI 2; read, not
///                                              stored: CanRecord has no field), then a valid FD
///                                              length
///   `(...) can0 20000080#...`                  error frame (CAN_ERR_FLAG; counted, not stored)
/// Data bytes are hex pairs, optionally separated by '.'. Blank lines are skipped. Timestamps
/// are read to the microsecond. Errors name the line and the field. Complexity: O(text size).
[[nodiscard]] Result<CanLog> ParseCandump(std::string_view text,
                                          std::string_view name = "can.log");

/// One candump -l line with '\n' (timestamp "%010u.%06u" as candump, FD flags written as 0).
/// A record the format cannot hold (negative or non-finite time, id or len out of range, an
/// empty interface or one with blanks) gives a line that ParseCandump rejects with the reason:
/// decode the line to validate it.
std::string FormatCandumpLine(const CanRecord& record);

}  // namespace gw::rec
