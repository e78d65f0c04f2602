#pragma once
/// \file
/// The native recording `.gwrec`: one FlatBuffers file (schema protocol/gwrec.fbs, identifier
/// "GWRC") holding a whole session, read through a read-only memory mapping. Implements
/// session.h; `OpenSession` / `CreateSession` call these for paths ending in `.gwrec`.
///
/// Reading: the file is mapped (PROT_READ, MAP_PRIVATE) and verified once, in full, before any
/// use: the checksum trailer and the CRC-32 of every 1 MiB section (gwrec_checksum.h; a
/// corrupt byte is reported with its section's byte range), the file identifier, the FlatBuffers Verifier (every offset, vector and string inside
/// the file; at most 8 levels of nesting, at most one table per 8 bytes), the format version,
/// then what the Verifier cannot know: camera sizes 1..8192 with finite positive focal lengths
/// and depth scale, camera_T_base finite with last row 0 0 0 1, at least one frame, for every
/// frame depth == width*height values, rgb empty or width*height*3 bytes, as many joints as
/// joint names, timestamps finite and non-decreasing (frames, and CAN records), and each CAN
/// record's id within 11/29 bits, len <= 64 (<= 8 classic) and <= its data. After that, View and
/// Read cannot fail on content. SessionInfo::has_rgb / has_truth are true if any frame has
/// colour / truth; SessionInfo::warnings is empty but for a format-1 file (no checksums).
///
/// Writing: the session is built in memory with a FlatBufferBuilder as frames are appended (the
/// input is checked against the same rules, so the writer never produces a file the reader
/// refuses) and written at Finish, with its checksum trailer, to PATH.partial-PID, fsync'ed,
/// then linked (or, overwriting, renamed) onto PATH, so a crash never leaves a partial file
/// under the real name. A FlatBuffers buffer is limited to
/// 2 GiB: an Append that would exceed it is refused before anything is added.
///
/// Size: 2 bytes per depth pixel + 3 per rgb pixel + 4 per joint + ~50 bytes per frame, plus the
/// header (URDF text, names) and ~40 bytes + payload per CAN record. 640x480 depth + rgb with 16
/// joints is 1,536,114 bytes a frame (100 frames: 153.6 MB), so at most ~1397 such frames
/// (46 s at 30 Hz) fit in one file.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/status.h"
#include "recording/session.h"

namespace gw::rec {

/// The layout version this build writes (Recording.format_version): the buffer is followed by
/// the checksum trailer of gwrec_checksum.h, which the reader then requires.
inline constexpr std::uint32_t kGwrecFormatVersion = 2;
/// The version written before checksums: the same buffer, no trailer. Still read, with a
/// warning (SessionInfo::warnings), since nothing can tell a flipped byte in it.
inline constexpr std::uint32_t kGwrecFormatVersionUnchecked = 1;
/// Largest .gwrec in bytes: FlatBuffers' limit (2^31 - 1) minus one, as its Verifier wants a
/// buffer strictly smaller than the limit.
inline constexpr std::size_t kGwrecMaxBytes = (std::size_t{1} << 31) - 2;

/// Opens and fully verifies `path` (see the file comment). Memory: the mapping (file size, paged
/// in on demand) plus a SessionInfo copy of the header and CAN records. Verifying is
/// O(file size): the CRC-32 reads every byte once (zlib), the rest is O(frames + CAN records).
/// Errors: kUnavailable (cannot open, stat or map the file, naming it); kDataLoss (not a
/// .gwrec, truncated, a section whose CRC-32 fails (its byte range), corrupt, wrong version or
/// a failed check: the message names the file, the
/// frame or record index and the field); kInvalidArgument (larger than kGwrecMaxBytes).
/// Frames: View(i) returns spans into the mapping (zero-copy, no allocation, O(1)), valid for
/// the reader's lifetime; Read(i) copies into `out`, reusing its vectors' capacity (no
/// allocation once they are large enough), O(frame size). Both: kInvalidArgument if
/// i >= frames(). The file must not be truncated by someone else while it is open (SIGBUS).
[[nodiscard]] Result<std::unique_ptr<SessionReader>> OpenGwrecSession(const std::string& path);

/// As OpenGwrecSession on a caller-owned buffer (no copy; the reader's spans point into it, so
/// it must outlive the reader). `bytes` must start on an 8-byte boundary (kInvalidArgument
/// otherwise), as the doubles and the depth are read in place. Errors: as OpenGwrecSession,
/// naming "buffer" instead of a file.
[[nodiscard]] Result<std::unique_ptr<SessionReader>> OpenGwrecBuffer(
    std::span<const std::uint8_t> bytes);

/// A writer of a .gwrec at `path` (nothing is created until Finish). Memory: the whole file
/// in a buffer that grows by 1.5x (briefly ~2.5x the data while it is copied), released at
/// Finish. Append is O(frame size); Finish writes the file once, O(file size).
/// Begin: kInvalidArgument if the camera, camera_T_base or a CAN record breaks the reader's
/// rules; kResourceExhausted if the header alone exceeds the limit. Append: kInvalidArgument
/// (wrong index, depth/rgb/joints sizes, timestamp not finite or before the previous frame's);
/// kResourceExhausted when the frame would take the file past kGwrecMaxBytes (the message
/// says how many frames of this size fit); the frame is then not added and the writer stays
/// usable. Finish: kFailedPrecondition without Begin or frames, or when called twice;
/// kUnavailable if writing or renaming fails (the partial file is removed). Calls out of order:
/// kFailedPrecondition. Destroying the writer without Finish writes nothing.
/// The file is written as PATH.partial-PID and takes its name only complete; an existing PATH
/// is kFailedPrecondition unless `overwrite` (then it is replaced at Finish), and a file that
/// appears at PATH while writing is never replaced without `overwrite` (Finish fails and keeps
/// the recording under its partial name). PATH.partial-PID files of processes that are gone
/// (a killed write) are removed when the same PATH is created again.
[[nodiscard]] Result<std::unique_ptr<SessionWriter>> CreateGwrecSession(const std::string& path);

/// As CreateGwrecSession with a size limit (1 KiB .. kGwrecMaxBytes; kInvalidArgument
/// otherwise: smaller for tests of the limit and for callers that want smaller files) and
/// `overwrite`.
[[nodiscard]] Result<std::unique_ptr<SessionWriter>> CreateGwrecSession(const std::string& path,
                                                                        std::size_t max_bytes,
                                                                        bool overwrite = false);

}  // namespace gw::rec
