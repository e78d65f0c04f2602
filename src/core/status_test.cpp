#include "core/status.h"

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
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
  CHECK(std::string(s.message()).find("...") != std::string::npos);
  Status literal = DataLoss(big.c_str());  // a message with no arguments: the same rule
  CHECK(std::strlen(literal.message()) == Status::kMaxMessage - 1);
}

TEST_CASE("a long path keeps the end that names it") {
  // A clone ~150 characters deep: the message used to be cut at its end, naming a folder that
  // exists (the clone's build folder) instead of the missing one.
  std::string path = "/work";
  while (path.size() < 150) path += "/a-fairly-long-folder-name";
  path += "/build/host/nowhere";
  Status s = Unavailable("session folder %s does not exist", path.c_str());
  const std::string m = s.message();
  CHECK(m.size() == Status::kMaxMessage - 1);
  CHECK(m.rfind("session folder /work", 0) == 0);
  const std::string end = "/build/host/nowhere does not exist";
  REQUIRE(m.size() > end.size());
  CHECK(m.substr(m.size() - end.size()) == end);
  CHECK(m.find("...") != std::string::npos);
}

TEST_CASE("two long arguments are both shortened, each keeping its end") {
  const std::string a = std::string(100, 'a') + "END-A";
  const std::string b = std::string(100, 'b') + "END-B";
  Status s = InvalidArgument("%s: %s (line %d)", a.c_str(), b.c_str(), 7);
  const std::string m = s.message();
  CHECK(m.size() == Status::kMaxMessage - 1);
  CHECK(m.find("END-A: ") != std::string::npos);
  CHECK(m.find("END-B (line 7)") != std::string::npos);
  // The longest first: both end up the same length within one character.
  const long shown_a = static_cast<long>(m.find(": "));
  const long shown_b = static_cast<long>(m.size()) - shown_a - 2 - static_cast<long>(std::string(" (line 7)").size());
  CHECK(std::labs(shown_a - shown_b) <= 1);
}

TEST_CASE("conversions render as the C library renders them") {
  // The independent implementation: std::snprintf on the same format and arguments.
  char want[256];
  const char view[4] = {'a', 'b', 'c', 'd'};  // not NUL-terminated: %.*s must not measure it
  std::snprintf(want, sizeof(want), "%d|%5.2f|%-6s|%x|%zu|%lld|%c|%%|%*d|%.*s|%g|%e|%hhu|%+i|%08.3f|%lu|%o",
                -42, 3.14159, "ab", 255u, std::size_t{12}, -9000000000LL, 'q', 4, 7, 3, view, 1e-7,
                2.5e10, static_cast<unsigned char>(200), 5, -1.5, 123456789ul, 8u);
  Status s = Internal("%d|%5.2f|%-6s|%x|%zu|%lld|%c|%%|%*d|%.*s|%g|%e|%hhu|%+i|%08.3f|%lu|%o", -42,
                      3.14159, "ab", 255u, std::size_t{12}, -9000000000LL, 'q', 4, 7, 3, view, 1e-7,
                      2.5e10, static_cast<unsigned char>(200), 5, -1.5, 123456789ul, 8u);
  CHECK(std::string(s.message()) == want);
  const char* volatile null_string = nullptr;  // volatile: the compiler may not see the null
  Status n = Internal("%s and %s", null_string, "x");
  CHECK(std::string(n.message()) == "(null) and x");
  Status p = InvalidArgument("%%s is not an argument: %s", "arg");
  CHECK(std::string(p.message()) == "%s is not an argument: arg");
}

TEST_CASE("a message of many pieces falls back to the end cut") {
  // 30 conversions are more pieces than the formatter keeps: vsnprintf's output, cut at its end.
  char want[512];
  std::snprintf(want, sizeof(want), "%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d",
                1000001, 1000002, 1000003, 1000004, 1000005, 1000006, 1000007, 1000008, 1000009, 1000010,
                1000011, 1000012, 1000013, 1000014, 1000015, 1000016, 1000017, 1000018, 1000019, 1000020,
                1000021, 1000022, 1000023, 1000024, 1000025, 1000026, 1000027, 1000028, 1000029, 1000030);
  Status s = DataLoss("%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d",
                      1000001, 1000002, 1000003, 1000004, 1000005, 1000006, 1000007, 1000008, 1000009, 1000010,
                      1000011, 1000012, 1000013, 1000014, 1000015, 1000016, 1000017, 1000018, 1000019, 1000020,
                      1000021, 1000022, 1000023, 1000024, 1000025, 1000026, 1000027, 1000028, 1000029, 1000030);
  want[Status::kMaxMessage - 1] = '\0';  // the end cut
  CHECK(std::string(s.message()) == want);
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
