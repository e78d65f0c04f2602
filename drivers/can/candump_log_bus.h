#pragma once
/// \file
/// CandumpLogBus: a CanBus over candump log files (can/candump_line.h), compatible with
/// can-utils' candump -l / canplayer and python-can's CanutilsLogReader.
///  - Reading: Receive yields the log's frames in file order with the log's timestamps (t_us);
///    blank lines are skipped. A malformed line returns kDataLoss naming the file and line
///    ("run.log line 7: id: ..."), is counted in rx_dropped, and the next Receive continues after
///    it. A line longer than the buffer returns kDataLoss once; its rest is skipped by the next
///    calls, at most kReadBudget bytes per call (got = false, not AtEnd, while skipping), so a
///    stream without newlines (/dev/zero through a FIFO) never holds a caller that checks for a
///    stop signal between calls. Error frames are delivered (error = true) and counted
///    (can/error_frame.h). At the end of the file Receive gives got = false and AtEnd() is true.
///    The log must be a regular file or a FIFO: a device, folder or socket is refused by Open.
///  - Writing: Send appends one line per frame, stamped with the injected clock (microseconds;
///    default CLOCK_REALTIME, as candump) and the configured interface name.
/// Either or both may be open. Memory: one fixed line buffer; Receive/Send do not allocate
/// (the C library's FILE buffer is allocated once, on first use). O(line length) per call.
/// Single-threaded.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "protocol/can_bus.h"
#include "can/candump_line.h"

namespace gw::can {

struct CandumpLogOptions {
  std::string read_path;             ///< log to replay; "" = nothing to receive (AtEnd at once)
  std::string write_path;            ///< log to write (truncated); "" = Send is refused
  bool append = false;               ///< append to write_path instead of truncating it
  std::string interface = "can0";    ///< interface name written on each line
  bool fd = true;                    ///< Send accepts CAN FD frames
  std::function<std::int64_t()> clock;  ///< Send's timestamps, microseconds; default realtime
};

class CandumpLogBus final : public CanBus {
 public:
  CandumpLogBus() = default;
  ~CandumpLogBus() override;
  CandumpLogBus(const CandumpLogBus&) = delete;
  CandumpLogBus& operator=(const CandumpLogBus&) = delete;

  /// Bytes Receive reads at most per call while skipping the rest of an overlong line.
  static constexpr std::size_t kReadBudget = 64 * 1024;

  /// Opens the files. kUnavailable naming the path and the OS error; kInvalidArgument for an
  /// interface name Format would refuse or a read path that is neither a regular file nor a
  /// FIFO ("… is a character device"); kFailedPrecondition if already open.
  [[nodiscard]] Status Open(const CandumpLogOptions& options);
  /// Flushes and closes both files (also done by the destructor).
  void Close();
  /// Pushes written lines to the OS. kUnavailable on a write error.
  [[nodiscard]] Status Flush();

  [[nodiscard]] Status Receive(BusFrame& out, bool& got) override;
  /// kFailedPrecondition (no write log), kInvalidArgument (CheckBusFrame), kUnavailable on a
  /// write error (tx_dropped).
  [[nodiscard]] Status Send(const BusFrame& frame) override;
  [[nodiscard]] bool AtEnd() const override { return in_ == nullptr || at_end_; }
  [[nodiscard]] const BusCounters& counters() const override { return counters_; }
  [[nodiscard]] const char* name() const override { return name_.c_str(); }

  /// The interface named on the last line received (valid until the next Receive).
  [[nodiscard]] std::string_view last_interface() const { return last_interface_; }
  /// Number of the last line read (1-based), for messages.
  [[nodiscard]] std::size_t line_number() const { return line_; }

 private:
  enum class LineRead : std::uint8_t {
    kLine,      // a line in line_buf_ (without '\n'), `size` bytes
    kEnd,       // end of file (or a read error: ferror)
    kOverlong,  // a line longer than line_buf_: its rest is skipped by the next calls
    kSkipping,  // kReadBudget bytes of an overlong line skipped, no newline yet
  };
  LineRead ReadLine(std::size_t& size);

  CandumpLogOptions options_;
  std::string name_;
  std::FILE* in_ = nullptr;
  std::FILE* out_ = nullptr;
  bool at_end_ = false;
  bool skipping_ = false;  // in the rest of an overlong line
  std::size_t line_ = 0;
  BusCounters counters_;
  std::string_view last_interface_;
  char line_buf_[kCandumpLineMax * 2] = {};
  char out_buf_[kCandumpLineMax] = {};
};

}  // namespace gw::can
