#pragma once
/// \file
/// The TUM-style session folder: the TUM RGB-D benchmark's layout plus the hand's files.
///
///   rgb.txt, depth.txt      TUM image lists (`timestamp filename`), timestamps "%.6f"
///   rgb/<t>.png             8-bit RGB (optional)        depth/<t>.png   16-bit depth
///   camera.yaml             ROS camera_info + depth_scale     hand.urdf   the hand
///   rig.yaml                links and camera_T_base           joints.csv  joint angles
///   truth.csv               per-frame 0/1 flags (optional)    can.log     candump -l (optional)
/// (formats: session_text.h, png_io.h).
///
/// Reading: frames are the depth.txt lines, associated as TUM's associate.py does by timestamp
/// (every tolerance includes 1 us, the files' resolution):
///  - rgb: the nearest rgb.txt entry within kRgbMaxDt, else the frame has no colour;
///  - joints: linear interpolation between the two joints.csv samples bracketing the frame (the
///    nearest one within kJointMaxGap before the first / after the last sample); a frame further
///    outside the samples is skipped and does not replay;
///  - truth: the nearest truth.csv row within kTruthMaxDt, else has_truth = false.
/// Every unmatched or skipped frame, unknown key, extra column or unrepresentable CAN frame is
/// counted in SessionInfo::warnings. Images are decoded at Read/View time; the depth (and rgb)
/// PNG must have camera.yaml's size.
///
/// Writing: Begin writes camera.yaml, hand.urdf, rig.yaml, the joints.csv header and can.log
/// (if info.can is non-empty); Append writes the frame's PNGs (named by its timestamp, so
/// timestamps must increase by >= 1 us) and one line each to depth.txt, rgb.txt (if the frame
/// has colour), joints.csv and truth.csv (if it has truth); Finish flushes and closes. Everything
/// goes into a hidden sibling folder ".NAME.partial-PID" that Finish renames onto NAME, so a
/// session appears at its name only complete; a writer destroyed before Finish (a failed
/// convert) removes it, and one killed leaves it under that name. The writer
/// validates everything by decoding what it would write, so it never writes a session the
/// reader rejects; an invalid frame is refused before anything is written. Note: with truth on
/// only some frames, a frame without truth may be given a neighbour's row if frames are < 20 ms
/// apart.
///
/// Errors: kUnavailable for a missing folder or required file (naming it and what it holds) or a
/// failed read/write (with the OS reason); kInvalidArgument for malformed content (file, line,
/// field), a frame index >= frames(), or a SessionInfo/frame that cannot be written;
/// kFailedPrecondition for a non-empty target folder or calls out of order; kDataLoss for a
/// corrupt PNG.
/// Memory: opening reads the text files and keeps the frame table (paths, interpolated joints).
/// Read/View reuse a file buffer and the output vectors (View: the reader's own), so a replay
/// of same-sized frames allocates nothing after the first frame.

#include <memory>
#include <string>

#include "core/status.h"
#include "recording/session.h"

namespace gw::rec {

inline constexpr double kRgbMaxDt = 0.02;     ///< s, rgb <-> depth association
inline constexpr double kJointMaxGap = 0.05;  ///< s, depth frame beyond the joint samples
inline constexpr double kTruthMaxDt = 0.02;   ///< s, truth row <-> depth association

/// Opens the session folder `dir` for replay. Complexity: O(size of the text files +
/// frames * (log samples + joints)), plus one file-existence check per image.
[[nodiscard]] Result<std::unique_ptr<SessionReader>> OpenTumSession(const std::string& dir);

/// Creates the writer of the session folder `dir` (it must not exist, or be an empty folder; its
/// parent folders are created), staged as the file comment says.
[[nodiscard]] Result<std::unique_ptr<SessionWriter>> CreateTumSession(const std::string& dir);

}  // namespace gw::rec
