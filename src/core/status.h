#pragma once
/// \file
/// Status and Result<T>: the error vocabulary of the graspwatch core (no exceptions).
///
/// A code plus a message held inline (no heap). Over kMaxMessage-1 chars, the longest plain %s
/// arguments lose their middle ("...": a path keeps its end), then the end is cut. Memory: 1 +
/// kMaxMessage bytes; ~1.3 KB of stack while formatting. All operations O(message length).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

namespace gw {

enum class StatusCode : std::uint8_t {
  kOk = 0,
  kInvalidArgument,    ///< The caller passed something malformed or out of range.
  kResourceExhausted,  ///< A capacity was hit; the operation did not (fully) happen.
  kUnavailable,        ///< No data yet (e.g. no joint sample, empty crop).
  kDeadlineExceeded,   ///< A timeout expired.
  kDataLoss,           ///< CRC / decode failure / truncated input.
  kFailedPrecondition, ///< The object is not in a state that allows the call.
  kInternal,           ///< An invariant broke: a bug.
};

/// Name of a code, e.g. "INVALID_ARGUMENT". Never null.
const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  static constexpr std::size_t kMaxMessage = 119;

  constexpr Status() = default;
  /// Builds a status with a printf-style message (shortened to kMaxMessage-1 chars as above).
  Status(StatusCode code, const char* fmt, ...) __attribute__((format(printf, 3, 4)));

  static constexpr Status Ok() { return Status(); }

  [[nodiscard]] constexpr bool ok() const { return code_ == StatusCode::kOk; }
  [[nodiscard]] constexpr StatusCode code() const { return code_; }
  /// The message; "" for kOk. Never null.
  [[nodiscard]] const char* message() const { return message_; }

  /// Explicitly discards a status where the caller has a reason to (write the reason nearby).
  void IgnoreError() const {}

 private:
  StatusCode code_ = StatusCode::kOk;
  char message_[kMaxMessage] = {};
};

// Constructors by code, e.g. `return InvalidArgument("bins must be > 0, got %d", n);`
#define GW_STATUS_FACTORY(Name)                                                   \
  template <typename... Args>                                                     \
  [[nodiscard]] inline Status Name(const char* fmt, Args... args) {               \
    if constexpr (sizeof...(Args) == 0) {                                         \
      return Status(StatusCode::k##Name, "%s", fmt);                              \
    } else {                                                                      \
      return Status(StatusCode::k##Name, fmt, args...);                           \
    }                                                                             \
  }
GW_STATUS_FACTORY(InvalidArgument)
GW_STATUS_FACTORY(ResourceExhausted)
GW_STATUS_FACTORY(Unavailable)
GW_STATUS_FACTORY(DeadlineExceeded)
GW_STATUS_FACTORY(DataLoss)
GW_STATUS_FACTORY(FailedPrecondition)
GW_STATUS_FACTORY(Internal)
#undef GW_STATUS_FACTORY

/// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Status status) : status_(status) {      // NOLINT: implicit by design
    if (status_.ok()) status_ = Status(StatusCode::kInternal, "Result built from an OK status");
  }

  [[nodiscard]] bool ok() const { return status_.ok(); }
  [[nodiscard]] const Status& status() const { return status_; }
  /// Precondition: ok().
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace gw

/// Returns from the enclosing function if `expr` (a Status) is not OK.
#define GW_RETURN_IF_ERROR(expr)              \
  do {                                        \
    ::gw::Status gw_status_tmp_ = (expr);     \
    if (!gw_status_tmp_.ok()) return gw_status_tmp_; \
  } while (0)
