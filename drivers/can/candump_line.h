#pragma once
/// \file
/// The candump log line codec (can-utils' `candump -l` / `canplayer` format, also read by
/// python-can's CanutilsLogReader), one frame per line:
///
///   (1700000000.123456) can0 123#DEADBEEF        classic: 3 hex digits (<= 0x7FF), 0..8 bytes
///   (1700000000.123456) can0 12345678#0011       extended: 8 hex digits (<= 0x1FFFFFFF)
///   (1700000000.123456) can0 123#R  / 123#R4     remote frame, optional length digit 0..8
///   (1700000000.123456) can0 123##3DEADBEEF      CAN FD: flags nibble (BRS = 1, ESI = 2; the
///                                                kernel's FDF bit 4 and bit 8 are ignored), then
///                                                a valid FD length (0..8,12,16,20,24,32,48,64)
///   (1700000000.123456) can0 20000080#0000000000000000
///                                                error frame: 8 digits with CAN_ERR_FLAG
///                                                (0x20000000) set, the rest is the error class
///
/// Data bytes are hex pairs, optionally separated by '.'. An optional 4th field R or T (the
/// direction python-can writes) is accepted and ignored. The timestamp is seconds (1..12 digits)
/// '.' fraction (1 or more digits, read to the microsecond: digits past the 6th are dropped).
/// The raw-DLC suffix `_<dlc>` is rejected.
///
/// Parse and Format are inverses for every line Format writes; both are O(line length) and
/// allocation-free (the parsed interface name is a view into the line).

#include <cstddef>
#include <span>
#include <string_view>

#include "protocol/can_bus.h"
#include "core/status.h"

namespace gw::can {

/// CAN_ERR_FLAG of <linux/can.h>, as candump prints it in error frames' ids.
inline constexpr std::uint32_t kCandumpErrorFlag = 0x20000000;
/// Longest interface name Parse and Format accept (Linux's IFNAMSIZ is 16).
inline constexpr std::size_t kCandumpMaxInterface = 64;
/// A buffer of this size holds any line Format writes (with its '\n').
inline constexpr std::size_t kCandumpLineMax = 256;

struct CandumpLine {
  BusFrame frame;              ///< t_us = the log's timestamp in microseconds
  std::string_view interface;  ///< e.g. "can0"; points into the parsed text
};

/// Parses one line (without its '\n'; a trailing '\r' and surrounding blanks are allowed).
/// kInvalidArgument naming the field and what is wrong, prefixed with "<source> line <n>: "
/// (or "line <n>: " with no source, nothing with line_number 0), e.g.
/// "can.log line 7: id: standard id 0x800 > 0x7FF". A blank line is an error too (callers skip
/// them). `out` is written only on success.
[[nodiscard]] Status ParseCandumpLine(std::string_view line, CandumpLine& out, std::size_t line_number = 0,
                                      std::string_view source = {});

/// Writes `frame` as candump -l does, "(%010u.%06u) <interface> <frame>\n", into `out` (no NUL)
/// and returns the number of chars written. kInvalidArgument: the frame fails CheckBusFrame (FD
/// allowed), t_us negative or >= 10^18, interface empty, longer than kCandumpMaxInterface or
/// with blanks / control characters. kResourceExhausted: `out` too small (kCandumpLineMax always
/// suffices). `out` may be partly written on error.
[[nodiscard]] Result<std::size_t> FormatCandumpLine(const BusFrame& frame, std::string_view interface,
                                                    std::span<char> out);

}  // namespace gw::can
