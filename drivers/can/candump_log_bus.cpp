#include "can/candump_log_bus.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "can/bus_frame_check.h"
#include "common/bounded_file.h"
#include "can/error_frame.h"

namespace gw::can {
namespace {

std::int64_t RealtimeUs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

std::string_view BaseName(std::string_view path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string_view::npos ? path : path.substr(slash + 1);
}

bool IsBlankLine(std::string_view s) {
  for (const char c : s) {
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

}  // namespace

CandumpLogBus::~CandumpLogBus() { Close(); }

Status CandumpLogBus::Open(const CandumpLogOptions& options) {
  if (in_ != nullptr || out_ != nullptr) return FailedPrecondition("candump log bus %s is already open", name_.c_str());
  BusFrame probe;
  char buf[kCandumpLineMax];
  const Result<std::size_t> ok = FormatCandumpLine(probe, options.interface, buf);
  if (!ok.ok()) return ok.status();
  options_ = options;
  if (!options_.clock) options_.clock = RealtimeUs;
  name_ = !options.read_path.empty() ? options.read_path : options.write_path;
  if (!options.read_path.empty()) {
    struct stat st = {};
    if (::stat(options.read_path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)) {
      return InvalidArgument("%s is %s, not a candump log", options.read_path.c_str(),
                             files::DescribeFileKind(st.st_mode));
    }
    in_ = std::fopen(options.read_path.c_str(), "rb");
    if (in_ == nullptr) {
      const int e = errno;
      return Unavailable("cannot read %s: %s (errno %d)", options.read_path.c_str(), std::strerror(e), e);
    }
  }
  if (!options.write_path.empty()) {
    out_ = std::fopen(options.write_path.c_str(), options.append ? "ab" : "wb");
    if (out_ == nullptr) {
      const int e = errno;
      Close();
      return Unavailable("cannot write %s: %s (errno %d)", options.write_path.c_str(), std::strerror(e), e);
    }
  }
  at_end_ = false;
  line_ = 0;
  counters_ = BusCounters();
  return Status::Ok();
}

void CandumpLogBus::Close() {
  if (in_ != nullptr) std::fclose(in_);
  if (out_ != nullptr) std::fclose(out_);
  in_ = nullptr;
  out_ = nullptr;
}

Status CandumpLogBus::Flush() {
  if (out_ != nullptr && (std::fflush(out_) != 0 || std::ferror(out_) != 0)) {
    const int e = errno;
    return Unavailable("write error on %s: %s (errno %d)", options_.write_path.c_str(), std::strerror(e), e);
  }
  return Status::Ok();
}

CandumpLogBus::LineRead CandumpLogBus::ReadLine(std::size_t& size) {
  size = 0;
  int c = 0;
  if (skipping_) {
    std::size_t budget = kReadBudget;
    while ((c = std::getc(in_)) != EOF && c != '\n') {
      if (--budget == 0) return LineRead::kSkipping;
    }
    if (c == EOF) return LineRead::kEnd;
    skipping_ = false;  // the overlong line ended; the next one follows
  }
  c = std::getc(in_);
  if (c == EOF) return LineRead::kEnd;
  for (; c != EOF && c != '\n'; c = std::getc(in_)) {
    if (size == sizeof(line_buf_)) {
      skipping_ = true;
      return LineRead::kOverlong;
    }
    line_buf_[size++] = static_cast<char>(c);
  }
  return LineRead::kLine;
}

Status CandumpLogBus::Receive(BusFrame& out, bool& got) {
  got = false;
  if (in_ == nullptr || at_end_) return Status::Ok();
  const std::string_view source = BaseName(options_.read_path);
  std::size_t size = 0;
  std::size_t blank = 0;  // bytes of blank lines skipped in this call
  while (true) {
    const LineRead read = ReadLine(size);
    if (read == LineRead::kSkipping) return Status::Ok();  // progress; the caller may stop
    if (read == LineRead::kEnd) {
      if (std::ferror(in_) != 0) {
        const int e = errno;
        at_end_ = true;
        return Unavailable("read error on %s: %s (errno %d)", options_.read_path.c_str(), std::strerror(e), e);
      }
      at_end_ = true;
      return Status::Ok();
    }
    ++line_;
    if (read == LineRead::kOverlong) {
      ++counters_.rx_dropped;
      return DataLoss("%.*s line %zu: longer than %zu characters", static_cast<int>(source.size() < 40 ? source.size() : 40),
                      source.data(), line_, sizeof(line_buf_));
    }
    const std::string_view text(line_buf_, size);
    if (IsBlankLine(text)) {
      blank += size + 1;
      if (blank >= kReadBudget) return Status::Ok();  // a stream of empty lines: progress too
      continue;
    }
    CandumpLine parsed;
    const Status s = ParseCandumpLine(text, parsed, line_, source);
    if (!s.ok()) {
      ++counters_.rx_dropped;
      return DataLoss("%s", s.message());
    }
    out = parsed.frame;
    last_interface_ = parsed.interface;
    ++counters_.rx_frames;
    CountErrorFrame(out, counters_);
    got = true;
    return Status::Ok();
  }
}

Status CandumpLogBus::Send(const BusFrame& frame) {
  if (out_ == nullptr) return FailedPrecondition("candump log bus %s: not opened for writing", name_.c_str());
  GW_RETURN_IF_ERROR(CheckBusFrame(frame, options_.fd));
  BusFrame stamped = frame;
  stamped.t_us = options_.clock();
  const Result<std::size_t> n = FormatCandumpLine(stamped, options_.interface, out_buf_);
  if (!n.ok()) return n.status();
  if (std::fwrite(out_buf_, 1, *n, out_) != *n) {
    const int e = errno;
    ++counters_.tx_dropped;
    return Unavailable("write error on %s: %s (errno %d)", options_.write_path.c_str(), std::strerror(e), e);
  }
  ++counters_.tx_frames;
  return Status::Ok();
}

}  // namespace gw::can
