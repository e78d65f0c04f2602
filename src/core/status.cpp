#include "core/status.h"

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace gw {

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "OK";
    case StatusCode::kInvalidArgument: return "INVALID_ARGUMENT";
    case StatusCode::kResourceExhausted: return "RESOURCE_EXHAUSTED";
    case StatusCode::kUnavailable: return "UNAVAILABLE";
    case StatusCode::kDeadlineExceeded: return "DEADLINE_EXCEEDED";
    case StatusCode::kDataLoss: return "DATA_LOSS";
    case StatusCode::kFailedPrecondition: return "FAILED_PRECONDITION";
    case StatusCode::kInternal: return "INTERNAL";
  }
  return "UNKNOWN";
}

namespace {

// A message is formatted piece by piece: literal text, a conversion rendered by snprintf into
// a scratch buffer, or a plain `%s` argument (no width, precision or length modifier) referred
// to in place. Only plain `%s` pieces are elidable: they are what carries paths and nested
// messages, and a `%.*s` view may not be NUL-terminated, so its length is never measured.
struct Piece {
  const char* text;
  std::size_t len;
  bool elidable;
};

constexpr std::size_t kMaxPieces = 24;
constexpr std::size_t kScratch = 512;
constexpr std::size_t kEllipsis = 3;  // "..."
constexpr std::size_t kMinElided = 16;  // an elided piece keeps at least this many characters

class Pieces {
 public:
  // false: more pieces than fit, or a conversion this formatter does not know (the caller
  // then formats the whole message with vsnprintf, cut at its end as before).
  bool Parse(const char* fmt, va_list* args) {
    const char* p = fmt;
    while (*p != '\0') {
      if (*p != '%') {
        const char* start = p;
        while (*p != '\0' && *p != '%') ++p;
        if (!Add(start, static_cast<std::size_t>(p - start), false)) return false;
        continue;
      }
      if (p[1] == '%') {
        if (!Add(p, 1, false)) return false;
        p += 2;
        continue;
      }
      if (!Conversion(p, args)) return false;
    }
    return true;
  }

  std::size_t Total() const {
    std::size_t total = 0;
    for (std::size_t i = 0; i < n_; ++i) total += shown_[i];
    return total;
  }

  // Shortens the longest elidable pieces in their middle until the message fits `limit`: all
  // pieces above a common length are cut to it (water filling), so two long paths keep equal
  // shares. A cut piece keeps a quarter of its room at the head and the rest at the tail (a
  // path's end names what is missing). Pieces never shrink below kMinElided; what is still too
  // long is cut at its end by CopyTo.
  void Elide(std::size_t limit) {
    const std::size_t total = Total();
    if (total <= limit) return;
    const std::size_t excess = total - limit;
    std::size_t hi = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      if (pieces_[i].elidable && shown_[i] > hi) hi = shown_[i];
    }
    auto reduction = [&](std::size_t level) {
      std::size_t sum = 0;
      for (std::size_t i = 0; i < n_; ++i) {
        if (pieces_[i].elidable && shown_[i] > level) sum += shown_[i] - level;
      }
      return sum;
    };
    std::size_t lo = kMinElided;
    if (hi <= lo) return;
    if (reduction(lo) > excess) {
      // The largest level whose cut is enough: reduction(lo) >= excess > reduction(hi) == 0.
      while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (reduction(mid) >= excess) lo = mid; else hi = mid;
      }
    }
    // What the level cuts beyond the excess is fewer characters than pieces it cuts: one back
    // to each of the first few, so the message is exactly `limit` long.
    std::size_t surplus = reduction(lo) > excess ? reduction(lo) - excess : 0;
    for (std::size_t i = 0; i < n_; ++i) {
      if (!pieces_[i].elidable || shown_[i] <= lo) continue;
      shown_[i] = lo;
      if (surplus > 0) {
        ++shown_[i];
        --surplus;
      }
    }
  }

  void CopyTo(char* out, std::size_t size) const {
    std::size_t at = 0;
    auto put = [&](const char* s, std::size_t len) {
      const std::size_t room = size - 1 - at;
      const std::size_t k = len < room ? len : room;
      std::memcpy(out + at, s, k);
      at += k;
    };
    for (std::size_t i = 0; i < n_; ++i) {
      const Piece& piece = pieces_[i];
      if (shown_[i] >= piece.len) {
        put(piece.text, piece.len);
        continue;
      }
      const std::size_t keep = shown_[i] - kEllipsis;
      const std::size_t head = keep / 4;
      const std::size_t tail = keep - head;
      put(piece.text, head);
      put("...", kEllipsis);
      put(piece.text + piece.len - tail, tail);
    }
    out[at] = '\0';
  }

 private:
  bool Add(const char* text, std::size_t len, bool elidable) {
    if (n_ == kMaxPieces) return false;
    pieces_[n_] = Piece{text, len, elidable};
    shown_[n_] = len;
    ++n_;
    return true;
  }

  // Parses one conversion at `p` ('%' ...), consumes its arguments, adds its piece. The
  // va_list is passed by pointer: on AArch64 it is a struct, and a copy would not advance.
  bool Conversion(const char*& p, va_list* args) {
    char spec[48];
    std::size_t k = 0;
    auto append = [&](const char* s, std::size_t len) {
      if (k + len >= sizeof(spec)) return false;
      std::memcpy(spec + k, s, len);
      k += len;
      return true;
    };
    const char* q = p + 1;
    bool plain = true;  // no flag, width, precision or length modifier
    if (!append("%", 1)) return false;
    while (std::strchr("-+ #0", *q) != nullptr && *q != '\0') {
      if (!append(q++, 1)) return false;
      plain = false;
    }
    auto number_or_star = [&]() {
      if (*q == '*') {
        char digits[16];
        const int n = std::snprintf(digits, sizeof(digits), "%d", va_arg(*args, int));
        ++q;
        return n > 0 && append(digits, static_cast<std::size_t>(n));
      }
      const char* start = q;
      while (*q >= '0' && *q <= '9') ++q;
      return append(start, static_cast<std::size_t>(q - start));
    };
    if (*q == '*' || (*q >= '1' && *q <= '9')) {
      plain = false;
      if (!number_or_star()) return false;
    }
    if (*q == '.') {
      plain = false;
      if (!append(q++, 1) || !number_or_star()) return false;
    }
    enum class Length { kNone, kHh, kH, kL, kLl, kJ, kZ, kT, kBigL } length = Length::kNone;
    const char* length_start = q;
    if (q[0] == 'h' && q[1] == 'h') { length = Length::kHh; q += 2; }
    else if (q[0] == 'l' && q[1] == 'l') { length = Length::kLl; q += 2; }
    else if (*q == 'h') { length = Length::kH; ++q; }
    else if (*q == 'l') { length = Length::kL; ++q; }
    else if (*q == 'j') { length = Length::kJ; ++q; }
    else if (*q == 'z') { length = Length::kZ; ++q; }
    else if (*q == 't') { length = Length::kT; ++q; }
    else if (*q == 'L') { length = Length::kBigL; ++q; }
    if (length != Length::kNone) plain = false;
    if (!append(length_start, static_cast<std::size_t>(q - length_start))) return false;
    const char conv = *q;
    if (conv == '\0' || !append(q, 1)) return false;
    spec[k] = '\0';
    p = q + 1;

    if (conv == 's' && plain) {
      const char* s = va_arg(*args, const char*);
      if (s == nullptr) s = "(null)";
      return Add(s, std::strlen(s), true);
    }
    const std::size_t room = kScratch - used_;
    char* out = scratch_ + used_;
    int n = -1;
    switch (conv) {
      case 'd': case 'i':
        switch (length) {
          case Length::kL: n = std::snprintf(out, room, spec, va_arg(*args, long)); break;
          case Length::kLl: n = std::snprintf(out, room, spec, va_arg(*args, long long)); break;
          case Length::kJ: n = std::snprintf(out, room, spec, va_arg(*args, std::intmax_t)); break;
          case Length::kZ: n = std::snprintf(out, room, spec, va_arg(*args, std::ptrdiff_t)); break;
          case Length::kT: n = std::snprintf(out, room, spec, va_arg(*args, std::ptrdiff_t)); break;
          case Length::kBigL: return false;
          default: n = std::snprintf(out, room, spec, va_arg(*args, int)); break;
        }
        break;
      case 'u': case 'o': case 'x': case 'X':
        switch (length) {
          case Length::kL: n = std::snprintf(out, room, spec, va_arg(*args, unsigned long)); break;
          case Length::kLl: n = std::snprintf(out, room, spec, va_arg(*args, unsigned long long)); break;
          case Length::kJ: n = std::snprintf(out, room, spec, va_arg(*args, std::uintmax_t)); break;
          case Length::kZ: n = std::snprintf(out, room, spec, va_arg(*args, std::size_t)); break;
          case Length::kT: n = std::snprintf(out, room, spec, va_arg(*args, std::ptrdiff_t)); break;
          case Length::kBigL: return false;
          default: n = std::snprintf(out, room, spec, va_arg(*args, unsigned)); break;
        }
        break;
      case 'c':
        if (length != Length::kNone) return false;
        n = std::snprintf(out, room, spec, va_arg(*args, int));
        break;
      case 's':
        if (length != Length::kNone) return false;
        n = std::snprintf(out, room, spec, va_arg(*args, const char*));
        break;
      case 'p':
        n = std::snprintf(out, room, spec, va_arg(*args, void*));
        break;
      case 'f': case 'F': case 'e': case 'E': case 'g': case 'G': case 'a': case 'A':
        if (length == Length::kBigL) {
          n = std::snprintf(out, room, spec, va_arg(*args, long double));
        } else {
          n = std::snprintf(out, room, spec, va_arg(*args, double));
        }
        break;
      default:
        return false;  // %n and anything unknown: the caller falls back to vsnprintf
    }
    if (n < 0) return false;
    const std::size_t len = static_cast<std::size_t>(n) < room ? static_cast<std::size_t>(n) : room - 1;
    used_ += len;
    return Add(out, len, false);
  }

  Piece pieces_[kMaxPieces];
  std::size_t shown_[kMaxPieces] = {};
  std::size_t n_ = 0;
  char scratch_[kScratch];
  std::size_t used_ = 0;
};

}  // namespace

Status::Status(StatusCode code, const char* fmt, ...) : code_(code) {
  va_list args;
  va_start(args, fmt);
  va_list again;
  va_copy(again, args);
  // Formats into our inline buffer and the stack only: no allocation, no I/O.
  Pieces pieces;
  if (pieces.Parse(fmt, &args)) {
    pieces.Elide(sizeof(message_) - 1);
    pieces.CopyTo(message_, sizeof(message_));
  } else {
    std::vsnprintf(message_, sizeof(message_), fmt, again);
  }
  va_end(again);
  va_end(args);
}

}  // namespace gw
