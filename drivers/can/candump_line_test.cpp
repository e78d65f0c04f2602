#include "can/candump_line.h"

#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <string>

#include "can/bus_frame_check.h"
#include "core/alloc_counter.h"

namespace gw::can {
namespace {

std::string Fmt(const BusFrame& f, std::string_view ifc = "can0") {
  char buf[kCandumpLineMax];
  const Result<std::size_t> n = FormatCandumpLine(f, ifc, buf);
  REQUIRE_MESSAGE(n.ok(), n.status().message());
  return std::string(buf, *n);
}

// The parsed interface is a view into the line: keep the last line alive.
CandumpLine Parse(const std::string& line) {
  static std::string kept;
  kept = line;
  CandumpLine out;
  const Status s = ParseCandumpLine(kept, out, 1, "t.log");
  REQUIRE_MESSAGE(s.ok(), s.message());
  return out;
}

std::string Err(const std::string& line) {
  CandumpLine out;
  const Status s = ParseCandumpLine(line, out, 2, "can.log");
  CHECK(s.code() == StatusCode::kInvalidArgument);
  return s.message();
}

bool Same(const BusFrame& a, const BusFrame& b) {
  return a.t_us == b.t_us && a.id == b.id && a.extended == b.extended && a.rtr == b.rtr && a.fd == b.fd &&
         a.brs == b.brs && a.esi == b.esi && a.error == b.error && a.len == b.len &&
         std::memcmp(a.data, b.data, a.len) == 0;
}

}  // namespace

TEST_CASE("candump line: each kind parses to the frame candump meant") {
  CandumpLine c = Parse("(1700000000.123456) can0 123#DEADBEEF");
  CHECK(c.frame.t_us == 1700000000123456);
  CHECK(c.interface == "can0");
  CHECK(c.frame.id == 0x123);
  CHECK(!c.frame.extended);
  CHECK(c.frame.IsClassicData());
  CHECK(c.frame.len == 4);
  CHECK(c.frame.data[0] == 0xDE);
  CHECK(c.frame.data[3] == 0xEF);

  c = Parse("(0.5) vcan1 1ABCDEF0#01.02");
  CHECK(c.frame.t_us == 500000);
  CHECK(c.frame.extended);
  CHECK(c.frame.id == 0x1ABCDEF0);
  CHECK(c.frame.len == 2);
  CHECK(c.frame.data[1] == 0x02);

  c = Parse("(1.000001) can0 7FF#R");
  CHECK(c.frame.rtr);
  CHECK(c.frame.len == 0);
  CHECK(!c.frame.IsClassicData());
  c = Parse("(1.000001) can0 00000123#r8");
  CHECK(c.frame.rtr);
  CHECK(c.frame.extended);
  CHECK(c.frame.len == 8);

  c = Parse("(2.000000) can0 456##3" + std::string(24, 'a'));
  CHECK(c.frame.fd);
  CHECK(c.frame.brs);
  CHECK(c.frame.esi);
  CHECK(c.frame.len == 12);
  CHECK(c.frame.data[11] == 0xAA);
  c = Parse("(2.000000) can0 456##5" + std::string(128, '1'));  // FDF bit 4 ignored
  CHECK(c.frame.fd);
  CHECK(c.frame.brs);
  CHECK(!c.frame.esi);
  CHECK(c.frame.len == 64);
  c = Parse("(2.000000) can0 456##0");
  CHECK(c.frame.fd);
  CHECK(c.frame.len == 0);

  c = Parse("(3.000000) can0 20000044#0010000000000000");  // bus-off + controller
  CHECK(c.frame.error);
  CHECK(!c.frame.extended);
  CHECK(c.frame.id == 0x44);
  CHECK(c.frame.len == 8);
  CHECK(c.frame.data[1] == 0x10);

  // Blanks around, '\r', a direction field, extra fraction digits (dropped past 6).
  c = Parse("  (4.1234567) can0\t001#11 R\r");
  CHECK(c.frame.t_us == 4123456);
  CHECK(c.frame.id == 1);
}

TEST_CASE("candump line: Format writes candump -l text") {
  BusFrame f;
  f.t_us = 1700000000123456;
  f.id = 0x123;
  f.len = 4;
  f.data[0] = 0xDE; f.data[1] = 0xAD; f.data[2] = 0xBE; f.data[3] = 0xEF;
  CHECK(Fmt(f) == "(1700000000.123456) can0 123#DEADBEEF\n");
  f.t_us = 5000000;
  f.len = 0;
  CHECK(Fmt(f, "vcan0") == "(0000000005.000000) vcan0 123#\n");
  f.extended = true;
  f.id = 0x42;
  f.len = 1;
  CHECK(Fmt(f) == "(0000000005.000000) can0 00000042#DE\n");
  f.rtr = true;
  f.len = 3;
  CHECK(Fmt(f) == "(0000000005.000000) can0 00000042#R3\n");
  f.len = 0;
  CHECK(Fmt(f) == "(0000000005.000000) can0 00000042#R\n");
  BusFrame fd;
  fd.t_us = 7;
  fd.id = 0x7FF;
  fd.fd = true;
  fd.brs = true;
  fd.len = 12;
  CHECK(Fmt(fd) == "(0000000000.000007) can0 7FF##1000000000000000000000000\n");
  fd.esi = true;
  fd.brs = false;
  fd.len = 0;
  CHECK(Fmt(fd) == "(0000000000.000007) can0 7FF##2\n");
  BusFrame e;
  e.error = true;
  e.id = 0x80;
  e.len = 8;
  CHECK(Fmt(e) == "(0000000000.000000) can0 20000080#0000000000000000\n");
}

TEST_CASE("candump line: Format refuses what candump cannot carry") {
  char buf[kCandumpLineMax];
  BusFrame f;
  f.len = 9;
  CHECK(FormatCandumpLine(f, "can0", buf).status().code() == StatusCode::kInvalidArgument);
  f.len = 8;
  f.id = 0x800;
  CHECK(FormatCandumpLine(f, "can0", buf).status().code() == StatusCode::kInvalidArgument);
  f.id = 1;
  f.t_us = -1;
  CHECK(FormatCandumpLine(f, "can0", buf).status().code() == StatusCode::kInvalidArgument);
  f.t_us = 0;
  CHECK(FormatCandumpLine(f, "", buf).status().code() == StatusCode::kInvalidArgument);
  CHECK(FormatCandumpLine(f, "can 0", buf).status().code() == StatusCode::kInvalidArgument);
  CHECK(FormatCandumpLine(f, std::string(65, 'x'), buf).status().code() == StatusCode::kInvalidArgument);
  char small[20];
  CHECK(FormatCandumpLine(f, "can0", small).status().code() == StatusCode::kResourceExhausted);
  f.fd = true;
  f.len = 9;
  CHECK(std::string(FormatCandumpLine(f, "can0", buf).status().message()) ==
        "CAN FD: 9 bytes is not a valid FD length");
  f.len = 8;
  f.rtr = true;
  CHECK(FormatCandumpLine(f, "can0", buf).status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("candump line: every bad field is named with the line") {
  CHECK(Err("(1.5) can0 800#00") == "can.log line 2: id: standard id 0x800 > 0x7FF");
  CHECK(Err("(1.5) can0 12#00") == "can.log line 2: id: expected 3 (standard) or 8 (extended) hex digits, got '12'");
  CHECK(Err("(1.5) can0 12G#00") == "can.log line 2: id: expected 3 (standard) or 8 (extended) hex digits, got '12G'");
  CHECK(Err("(1.5) can0 4FFFFFFF#00") == "can.log line 2: id: extended id 0x4FFFFFFF > 0x1FFFFFFF");
  CHECK(Err("(1.5) can0 123#001122334455667788") ==
        "can.log line 2: data: expected up to 8 hex byte pairs, got '001122334455667788'");
  CHECK(Err("(1.5) can0 123#ABC") == "can.log line 2: data: expected up to 8 hex byte pairs, got 'ABC'");
  CHECK(Err("(1.5) can0 123#0011_9") == "can.log line 2: data: raw DLC suffix '_' is not supported");
  CHECK(Err("(1.5) can0 123##1" + std::string(18, '0')) == "can.log line 2: CAN FD data: 9 bytes is not a valid FD length");
  CHECK(Err("(1.5) can0 123##1" + std::string(130, '0')) ==
        "can.log line 2: CAN FD data: expected up to 64 hex byte pairs, got '000000000000000000000000...'");
  CHECK(Err("(1.5) can0 123##") == "can.log line 2: CAN FD: expected a flags hex digit after '##'");
  CHECK(Err("(1.5) can0 123##X00") == "can.log line 2: CAN FD: expected a flags hex digit after '##'");
  CHECK(Err("(1.5) can0 123#R9") == "can.log line 2: remote frame: expected R or R<0..8>, got 'R9'");
  CHECK(Err("(1.5) can0 123#R12") == "can.log line 2: remote frame: expected R or R<0..8>, got 'R12'");
  CHECK(Err("(1.5) can0 20000080##100") == "can.log line 2: error frame: expected classic data, got CAN FD");
  CHECK(Err("(1.5) can0 20000080#R") == "can.log line 2: error frame: expected classic data, got a remote frame");
  CHECK(Err("1.5 can0 123#00") == "can.log line 2: timestamp: expected (seconds.micros), got '1.5'");
  CHECK(Err("(-1.5) can0 123#00") == "can.log line 2: timestamp: expected (seconds.micros), got '(-1.5)'");
  CHECK(Err("(15) can0 123#00") == "can.log line 2: timestamp: expected (seconds.micros), got '(15)'");
  CHECK(Err("(.5) can0 123#00") == "can.log line 2: timestamp: expected (seconds.micros), got '(.5)'");
  CHECK(Err("(1.) can0 123#00") == "can.log line 2: timestamp: expected (seconds.micros), got '(1.)'");
  CHECK(Err("(1234567890123.5) can0 123#00") ==
        "can.log line 2: timestamp: expected (seconds.micros), got '(1234567890123.5)'");
  CHECK(Err("(1.5) can0") == "can.log line 2: expected '(timestamp) interface id#data', got 2 fields");
  CHECK(Err("") == "can.log line 2: expected '(timestamp) interface id#data', got 0 fields");
  CHECK(Err("(1.5) can0 123#00 X") == "can.log line 2: expected '(timestamp) interface id#data', got 4 fields");
  CHECK(Err("(1.5) can0 12300") == "can.log line 2: frame: expected id#data, got '12300'");
  CHECK(Err("(1.5) ca\x01n0 123#00") == "can.log line 2: interface: 'ca?n0' has a control character");
  CHECK(Err("(1.5) " + std::string(65, 'c') + " 123#00") ==
        "can.log line 2: interface: 'cccccccccccccccccccccccc...' is longer than 64 characters");
  // Prefix forms.
  CandumpLine out;
  CHECK(std::string(ParseCandumpLine("x", out).message()) == "expected '(timestamp) interface id#data', got 1 field");
  CHECK(std::string(ParseCandumpLine("x", out, 9).message()) ==
        "line 9: expected '(timestamp) interface id#data', got 1 field");
  // Nothing written on error.
  out.frame.id = 0x55;
  CHECK(!ParseCandumpLine("(1.5) can0 800#00", out).ok());
  CHECK(out.frame.id == 0x55);
}

TEST_CASE("candump line: random frames round-trip Format -> Parse -> Format") {
  std::mt19937 rng(7);
  constexpr unsigned kFdLens[] = {0, 1, 5, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int i = 0; i < 3000; ++i) {
    BusFrame f;
    f.t_us = static_cast<std::int64_t>(rng() % 4000000000u) * 1000003 % 999999999999999999;
    const unsigned kind = rng() % 5;  // classic, extended, rtr, fd, error
    f.extended = kind == 1 || (kind == 2 && rng() % 2 == 0) || (kind == 3 && rng() % 2 == 0);
    f.id = f.extended ? rng() & kMaxExtendedId : rng() & kMaxStandardId;
    if (kind == 4) {
      f.error = true;
      f.extended = false;
      f.id = rng() & 0x1FF;
    }
    f.rtr = kind == 2;
    f.fd = kind == 3;
    if (f.fd) {
      f.len = static_cast<std::uint8_t>(kFdLens[rng() % 11]);
      f.brs = rng() % 2 == 0;
      f.esi = rng() % 2 == 0;
    } else {
      f.len = static_cast<std::uint8_t>(rng() % 9);
    }
    if (!f.rtr) {
      for (int k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    }
    REQUIRE(CheckBusFrame(f, true).ok());
    const std::string line = Fmt(f, i % 2 ? "can0" : "vcan12");
    REQUIRE(line.back() == '\n');
    const CandumpLine back = Parse(line.substr(0, line.size() - 1));
    CHECK_MESSAGE(Same(back.frame, f), line);
    CHECK(back.interface == (i % 2 ? "can0" : "vcan12"));
    CHECK(Fmt(back.frame, back.interface) == line);
  }
}

TEST_CASE("candump line: parse and format allocate nothing") {
  const std::string line = "(1700000000.123456) can0 456##1" + std::string(128, 'b');
  char buf[kCandumpLineMax];
  CandumpLine out;
  int ok = 0;
  std::uint64_t allocations = 0;
  {
    gw::alloc::Scope s;
    for (int i = 0; i < 100; ++i) {
      ok += ParseCandumpLine(line, out, 1, "x.log").ok() ? 1 : 0;
      ok += FormatCandumpLine(out.frame, out.interface, buf).ok() ? 1 : 0;
    }
    allocations = s.allocations();
  }
  CHECK(ok == 200);
  CHECK(allocations == 0);
}

}  // namespace gw::can
