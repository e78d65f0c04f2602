#include "can/candump_line.h"

#include <cstdarg>
#include <cstdio>

#include "can/bus_frame_check.h"
#include "common/text_fields.h"

namespace gw::can {
namespace {

Status Fail(std::size_t line, std::string_view source, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
Status Fail(std::size_t line, std::string_view source, const char* fmt, ...) {
  char what[Status::kMaxMessage];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(what, sizeof(what), fmt, ap);
  va_end(ap);
  const int n = static_cast<int>(source.size() < 40 ? source.size() : 40);
  if (line == 0) return n > 0 ? InvalidArgument("%.*s: %s", n, source.data(), what) : InvalidArgument("%s", what);
  if (n == 0) return InvalidArgument("line %zu: %s", line, what);
  return InvalidArgument("%.*s line %zu: %s", n, source.data(), line, what);
}

// A field for a message: quoted, clipped to 24 chars, control characters shown as '?'.
struct Shown {
  char text[32];
};
Shown Show(std::string_view s) {
  Shown o{};
  std::size_t k = 0;
  o.text[k++] = '\'';
  for (std::size_t i = 0; i < s.size() && i < 24; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    o.text[k++] = (c < 0x20 || c >= 0x7F) ? '?' : static_cast<char>(c);
  }
  if (s.size() > 24) {
    o.text[k++] = '.';
    o.text[k++] = '.';
    o.text[k++] = '.';
  }
  o.text[k++] = '\'';
  o.text[k] = '\0';
  return o;
}

using text::IsBlank;
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool HasControl(std::string_view s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7F) return true;
  }
  return false;
}


// "(seconds.fraction)" -> microseconds (digits past the 6th decimal dropped).
bool ParseTimestamp(std::string_view ts, std::int64_t& us) {
  if (ts.size() < 5 || ts.front() != '(' || ts.back() != ')') return false;
  ts = ts.substr(1, ts.size() - 2);
  const std::size_t dot = ts.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot > 12 || dot + 1 == ts.size()) return false;
  std::int64_t s = 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (!IsDigit(ts[i])) return false;
    s = s * 10 + (ts[i] - '0');
  }
  std::int64_t frac = 0;
  for (std::size_t i = dot + 1; i < ts.size(); ++i) {
    if (!IsDigit(ts[i])) return false;
    if (i - dot <= 6) frac = frac * 10 + (ts[i] - '0');
  }
  for (std::size_t i = ts.size() - dot - 1; i < 6; ++i) frac *= 10;
  us = s * 1000000 + frac;
  return true;
}

bool ParseHexId(std::string_view s, std::uint32_t& out) {
  std::uint32_t v = 0;
  for (const char c : s) {
    const int d = HexDigit(c);
    if (d < 0) return false;
    v = v << 4 | static_cast<std::uint32_t>(d);
  }
  out = v;
  return !s.empty();
}

// Hex byte pairs, optionally '.'-separated. False on a bad digit, an odd digit count or more
// than `max` bytes.
bool ParseData(std::string_view s, std::size_t max, std::uint8_t* data, std::size_t& len) {
  len = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= s.size()) return false;
    const int hi = HexDigit(s[i]), lo = HexDigit(s[i + 1]);
    if (hi < 0 || lo < 0 || len >= max) return false;
    data[len++] = static_cast<std::uint8_t>(hi << 4 | lo);
    i += 2;
  }
  return true;
}

constexpr char kHex[] = "0123456789ABCDEF";

}  // namespace

Status ParseCandumpLine(std::string_view line, CandumpLine& out, std::size_t ln, std::string_view src) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::string_view f[4];
  const std::size_t n = text::SplitBlanks(line, f, 4);
  const bool direction = n == 4 && f[3].size() == 1 &&
                         (f[3][0] == 'R' || f[3][0] == 'T' || f[3][0] == 'r' || f[3][0] == 't');
  if (n != 3 && !direction) {
    return Fail(ln, src, "expected '(timestamp) interface id#data', got %zu field%s", n, n == 1 ? "" : "s");
  }
  CandumpLine r;
  if (!ParseTimestamp(f[0], r.frame.t_us)) {
    return Fail(ln, src, "timestamp: expected (seconds.micros), got %s", Show(f[0]).text);
  }
  if (HasControl(f[1])) return Fail(ln, src, "interface: %s has a control character", Show(f[1]).text);
  if (f[1].size() > kCandumpMaxInterface) {
    return Fail(ln, src, "interface: %s is longer than %zu characters", Show(f[1]).text, kCandumpMaxInterface);
  }
  r.interface = f[1];

  const std::string_view frame = f[2];
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) return Fail(ln, src, "frame: expected id#data, got %s", Show(frame).text);
  const std::string_view id = frame.substr(0, hash);
  const std::string_view body = frame.substr(hash + 1);
  std::uint32_t v = 0;
  if ((id.size() != 3 && id.size() != 8) || !ParseHexId(id, v)) {
    return Fail(ln, src, "id: expected 3 (standard) or 8 (extended) hex digits, got %s", Show(id).text);
  }
  BusFrame& b = r.frame;
  b.extended = id.size() == 8;
  if (!b.extended && v > kMaxStandardId) return Fail(ln, src, "id: standard id 0x%X > 0x7FF", v);
  if (b.extended && v > (kMaxExtendedId | kCandumpErrorFlag)) {
    return Fail(ln, src, "id: extended id 0x%X > 0x1FFFFFFF", v);
  }
  if (b.extended && (v & kCandumpErrorFlag) != 0) {
    b.error = true;
    b.extended = false;
    v &= kMaxExtendedId;
  }
  b.id = v;

  std::size_t len = 0;
  if (!body.empty() && body[0] == '#') {
    if (body.size() < 2 || HexDigit(body[1]) < 0) return Fail(ln, src, "CAN FD: expected a flags hex digit after '##'");
    if (b.error) return Fail(ln, src, "error frame: expected classic data, got CAN FD");
    const int flags = HexDigit(body[1]);
    if (!ParseData(body.substr(2), kMaxFdLen, b.data, len)) {
      return Fail(ln, src, "CAN FD data: expected up to 64 hex byte pairs, got %s", Show(body.substr(2)).text);
    }
    if (!IsFdLength(static_cast<unsigned>(len))) {
      return Fail(ln, src, "CAN FD data: %zu bytes is not a valid FD length", len);
    }
    b.fd = true;
    b.brs = (flags & 1) != 0;
    b.esi = (flags & 2) != 0;
  } else if (!body.empty() && (body[0] == 'R' || body[0] == 'r')) {
    if (body.size() > 2 || (body.size() == 2 && (body[1] < '0' || body[1] > '8'))) {
      return Fail(ln, src, "remote frame: expected R or R<0..8>, got %s", Show(body).text);
    }
    if (b.error) return Fail(ln, src, "error frame: expected classic data, got a remote frame");
    b.rtr = true;
    len = body.size() == 2 ? static_cast<std::size_t>(body[1] - '0') : 0;
  } else {
    if (body.find('_') != std::string_view::npos) return Fail(ln, src, "data: raw DLC suffix '_' is not supported");
    if (!ParseData(body, kMaxClassicLen, b.data, len)) {
      return Fail(ln, src, "data: expected up to 8 hex byte pairs, got %s", Show(body).text);
    }
  }
  b.len = static_cast<std::uint8_t>(len);
  out = r;
  return Status::Ok();
}

Result<std::size_t> FormatCandumpLine(const BusFrame& f, std::string_view interface, std::span<char> out) {
  GW_RETURN_IF_ERROR(CheckBusFrame(f, /*fd_allowed=*/true));
  constexpr std::int64_t kMaxUs = 1000000000000000000;  // 10^18: 12 second digits
  if (f.t_us < 0 || f.t_us >= kMaxUs) {
    return InvalidArgument("candump: timestamp %lld us outside 0 .. 10^18", static_cast<long long>(f.t_us));
  }
  if (interface.empty() || interface.size() > kCandumpMaxInterface || HasControl(interface) ||
      interface.find_first_of(" \t") != std::string_view::npos) {
    return InvalidArgument("candump: interface %s must be 1..%zu characters, no blanks", Show(interface).text,
                           kCandumpMaxInterface);
  }
  char head[48];
  const std::uint32_t id = f.error ? (f.id | kCandumpErrorFlag) : f.id;
  const int h = std::snprintf(head, sizeof(head), "(%010lld.%06lld) ", static_cast<long long>(f.t_us / 1000000),
                              static_cast<long long>(f.t_us % 1000000));
  const std::size_t need = static_cast<std::size_t>(h) + interface.size() + 1 + 8 + 3 + 2u * f.len + 1;
  if (need > out.size()) {
    return ResourceExhausted("candump: line needs %zu chars, buffer has %zu", need, out.size());
  }
  std::size_t k = 0;
  for (int i = 0; i < h; ++i) out[k++] = head[i];
  for (const char c : interface) out[k++] = c;
  out[k++] = ' ';
  const int digits = (f.extended || f.error) ? 8 : 3;
  for (int i = digits - 1; i >= 0; --i) out[k++] = kHex[(id >> (4 * i)) & 0xF];
  out[k++] = '#';
  if (f.rtr) {
    out[k++] = 'R';
    if (f.len > 0) out[k++] = static_cast<char>('0' + f.len);
  } else {
    if (f.fd) {
      out[k++] = '#';
      out[k++] = kHex[(f.brs ? 1 : 0) | (f.esi ? 2 : 0)];
    }
    for (int i = 0; i < f.len; ++i) {
      out[k++] = kHex[f.data[i] >> 4];
      out[k++] = kHex[f.data[i] & 0xF];
    }
  }
  out[k++] = '\n';
  return k;
}

}  // namespace gw::can
