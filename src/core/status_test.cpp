#include "core/status.h"

#include <doctest/doctest.h>

#include <cstring>
#include <string>

namespace gw {
namespace {

Status Fails(int n) {
  if (n < 0) return InvalidArgument("n must be >= 0, got %d", n);
  return Status::Ok();
}
Status Chain(int n) {
  GW_RETURN_IF_ERROR(Fails(n));
  return Internal("reached the end");
}
Result<int> Half(int n) {
  if (n % 2 != 0) return InvalidArgument("%d is odd", n);
  return n / 2;
}

TEST_CASE("Status carries code and formatted message") {
  Status s = Fails(-3);
  CHECK_FALSE(s.ok());
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "n must be >= 0, got -3");
  CHECK(std::string(StatusCodeName(s.code())) == "INVALID_ARGUMENT");
  CHECK(Fails(1).ok());
  CHECK(std::string(Status::Ok().message()).empty());
}

TEST_CASE("GW_RETURN_IF_ERROR propagates the first error") {
  CHECK(Chain(-1).code() == StatusCode::kInvalidArgument);
  CHECK(Chain(1).code() == StatusCode::kInternal);
}

TEST_CASE("long messages are truncated, not overflowed") {
  std::string big(500, 'x');
  Status s = DataLoss("%s", big.c_str());
  CHECK(std::strlen(s.message()) == Status::kMaxMessage - 1);
}

TEST_CASE("Result holds a value or a status") {
  auto r = Half(8);
  REQUIRE(r.ok());
  CHECK(*r == 4);
  auto e = Half(7);
  CHECK_FALSE(e.ok());
  CHECK(std::string(e.status().message()) == "7 is odd");
  Result<int> bad = Status::Ok();  // programmer error turns into kInternal, not a fake value
  CHECK(bad.status().code() == StatusCode::kInternal);
}

}  // namespace
}  // namespace gw
