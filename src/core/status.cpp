#include "core/status.h"

#include <cstdarg>
#include <cstdio>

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

Status::Status(StatusCode code, const char* fmt, ...) : code_(code) {
  va_list args;
  va_start(args, fmt);
  // vsnprintf formats into our inline buffer only: no allocation, no I/O.
  std::vsnprintf(message_, sizeof(message_), fmt, args);
  va_end(args);
}

}  // namespace gw
