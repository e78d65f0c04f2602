#include "can/candump_log_bus.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw::can {
namespace {

// This process's scratch folder, removed when the suite exits.
struct TempDir {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gw_candump_test_" + std::to_string(::getpid()));
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

std::string TempPath(const std::string& name) {
  static TempDir temp;
  std::filesystem::create_directories(temp.dir);
  return (temp.dir / name).string();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<BusFrame> Frames() {
  std::vector<BusFrame> v;
  BusFrame a;
  a.id = 0x040;
  a.len = 8;
  for (int i = 0; i < 8; ++i) a.data[i] = static_cast<std::uint8_t>(0x11 * i);
  v.push_back(a);
  BusFrame b;
  b.id = 0x1ABCDEF0;
  b.extended = true;
  b.len = 3;
  b.data[2] = 0x7E;
  v.push_back(b);
  BusFrame r;
  r.id = 0x080;
  r.rtr = true;
  r.len = 8;
  v.push_back(r);
  BusFrame fd;
  fd.id = 0x123;
  fd.fd = true;
  fd.brs = true;
  fd.len = 64;
  for (int i = 0; i < 64; ++i) fd.data[i] = static_cast<std::uint8_t>(i);
  v.push_back(fd);
  BusFrame e;
  e.error = true;
  e.id = 0x40;  // bus-off
  e.len = 8;
  v.push_back(e);
  return v;
}

}  // namespace

TEST_CASE("candump log bus: what Send wrote, Receive yields with the clock's timestamps") {
  const std::string path = TempPath("roundtrip.log");
  std::int64_t now = 1700000000000000;
  const std::vector<BusFrame> frames = Frames();
  {
    CandumpLogBus w;
    CandumpLogOptions o;
    o.write_path = path;
    o.interface = "vcan0";
    o.clock = [&now] { return now += 1500; };
    REQUIRE(w.Open(o).ok());
    for (const BusFrame& f : frames) REQUIRE(w.Send(f).ok());
    CHECK(w.counters().tx_frames == frames.size());
    BusFrame x;
    bool got = true;
    CHECK(w.Receive(x, got).ok());  // nothing to read
    CHECK(!got);
    CHECK(w.AtEnd());
    CHECK(w.Flush().ok());
  }
  const std::string text = ReadFile(path);
  CHECK(text.substr(0, 50) == "(1700000000.001500) vcan0 040#0011223344556677\n(17");

  CandumpLogBus r;
  CandumpLogOptions o;
  o.read_path = path;
  REQUIRE(r.Open(o).ok());
  CHECK(!r.AtEnd());
  std::int64_t t = 1700000000000000;
  for (const BusFrame& f : frames) {
    BusFrame x;
    bool got = false;
    REQUIRE(r.Receive(x, got).ok());
    REQUIRE(got);
    t += 1500;
    CHECK(x.t_us == t);
    CHECK(x.id == f.id);
    CHECK(x.extended == f.extended);
    CHECK(x.rtr == f.rtr);
    CHECK(x.fd == f.fd);
    CHECK(x.brs == f.brs);
    CHECK(x.error == f.error);
    CHECK(x.len == f.len);
    if (!f.rtr) CHECK(std::memcmp(x.data, f.data, f.len) == 0);
    CHECK(r.last_interface() == "vcan0");
  }
  BusFrame x;
  bool got = true;
  CHECK(r.Receive(x, got).ok());
  CHECK(!got);
  CHECK(r.AtEnd());
  CHECK(r.counters().rx_frames == frames.size());
  CHECK(r.counters().error_frames == 1);
  CHECK(r.counters().bus_off == 1);
  CHECK(r.counters().rx_dropped == 0);
}

TEST_CASE("candump log bus: malformed lines are kDataLoss naming the line, counted, skipped") {
  const std::string path = TempPath("bad.log");
  WriteFile(path,
            "(1.000000) can0 040#00\n"
            "\n"
            "(1.100000) can0 800#00\n"
            "garbage\n"
            "(1.200000) can0 041#01\r\n" +
                std::string(600, 'x') + "\n" +
                "(1.300000) can0 042#02");  // no final newline
  CandumpLogBus r;
  CandumpLogOptions o;
  o.read_path = path;
  REQUIRE(r.Open(o).ok());
  std::vector<std::uint32_t> ids;
  std::vector<std::string> errors;
  for (int i = 0; i < 20 && !r.AtEnd(); ++i) {
    BusFrame f;
    bool got = false;
    const Status s = r.Receive(f, got);
    if (!s.ok()) {
      CHECK(s.code() == StatusCode::kDataLoss);
      CHECK(!got);
      errors.push_back(s.message());
    } else if (got) {
      ids.push_back(f.id);
    }
  }
  CHECK(ids == std::vector<std::uint32_t>{0x40, 0x41, 0x42});
  REQUIRE(errors.size() == 3);
  CHECK(errors[0] == "bad.log line 3: id: standard id 0x800 > 0x7FF");
  CHECK(errors[1] == "bad.log line 4: expected '(timestamp) interface id#data', got 1 field");
  CHECK(errors[2] == "bad.log line 6: longer than 512 characters");
  CHECK(r.counters().rx_dropped == 3);
  CHECK(r.counters().rx_frames == 3);
  CHECK(r.line_number() == 7);
}

TEST_CASE("candump log bus: a line of megabytes without a newline is skipped in bounded steps") {
  // 1 MiB of NULs (as /dev/zero gives) and then one good frame: one kDataLoss for the line, then
  // calls that each read at most kReadBudget bytes and return (got = false, not at the end), so
  // a caller's stop check runs between them; then the frame.
  const std::string path = TempPath("zeros.log");
  WriteFile(path, std::string(std::size_t{1} << 20, '\0') + "\n" + std::string(200000, '\n') +
                      "(1.000000) can0 040#00\n");
  CandumpLogBus r;
  CandumpLogOptions o;
  o.read_path = path;
  REQUIRE(r.Open(o).ok());
  int errors = 0, empty_calls = 0, calls = 0;
  std::vector<std::uint32_t> ids;
  while (!r.AtEnd() && calls < 1000) {
    ++calls;
    BusFrame f;
    bool got = false;
    const Status s = r.Receive(f, got);
    if (!s.ok()) {
      ++errors;
      CHECK(std::string(s.message()) == "zeros.log line 1: longer than 512 characters");
    } else if (got) {
      ids.push_back(f.id);
    } else if (!r.AtEnd()) {
      ++empty_calls;
    }
  }
  CHECK(errors == 1);
  CHECK(ids == std::vector<std::uint32_t>{0x40});
  // 1 MiB / 64 KiB = 16 skipping calls, 200000 blank lines / 64 KiB = 3: each call bounded.
  CHECK(empty_calls >= (1 << 20) / static_cast<int>(CandumpLogBus::kReadBudget) - 1);
  CHECK(empty_calls <= (1 << 20) / static_cast<int>(CandumpLogBus::kReadBudget) + 200000 / static_cast<int>(CandumpLogBus::kReadBudget) + 2);
  CHECK(r.line_number() == 200002);
}

TEST_CASE("candump log bus: a device or a folder is refused as what it is") {
  CandumpLogBus r;
  CandumpLogOptions o;
  o.read_path = "/dev/zero";
  Status s = r.Open(o);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "/dev/zero is a character device, not a candump log");
  o.read_path = "/tmp";
  s = r.Open(o);
  CHECK(std::string(s.message()) == "/tmp is a directory, not a candump log");
}

TEST_CASE("candump log bus: open errors and refused sends") {
  CandumpLogBus r;
  CandumpLogOptions o;
  o.read_path = "/nonexistent/dir/x.log";
  const Status s = r.Open(o);
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(std::string(s.message()) == "cannot read /nonexistent/dir/x.log: No such file or directory (errno 2)");
  CandumpLogOptions bad;
  bad.interface = "has blank";
  CHECK(r.Open(bad).code() == StatusCode::kInvalidArgument);

  CandumpLogBus ro;
  CHECK(ro.Open(CandumpLogOptions()).ok());
  CHECK(ro.Send(BusFrame()).code() == StatusCode::kFailedPrecondition);

  CandumpLogBus w;
  CandumpLogOptions wo;
  wo.write_path = TempPath("classic.log");
  wo.fd = false;
  wo.clock = [] { return std::int64_t{1}; };
  REQUIRE(w.Open(wo).ok());
  CHECK(w.Open(wo).code() == StatusCode::kFailedPrecondition);
  BusFrame fd;
  fd.fd = true;
  CHECK(w.Send(fd).code() == StatusCode::kInvalidArgument);
  BusFrame big;
  big.len = 9;
  CHECK(w.Send(big).code() == StatusCode::kInvalidArgument);
  CHECK(w.counters().tx_frames == 0);
}

TEST_CASE("candump log bus: steady-state Receive and Send allocate nothing") {
  const std::string in = TempPath("steady_in.log");
  std::string text;
  for (int i = 0; i < 200; ++i) text += "(1.000000) can0 040#0011223344556677\n(1.1) can0 bad\n";
  WriteFile(in, text);
  CandumpLogBus bus;
  CandumpLogOptions o;
  o.read_path = in;
  o.write_path = TempPath("steady_out.log");
  o.clock = [] { return std::int64_t{42}; };
  REQUIRE(bus.Open(o).ok());
  BusFrame f;
  bool got = false;
  REQUIRE(bus.Receive(f, got).ok());  // first use: the FILE buffers
  REQUIRE(bus.Send(f).ok());
  int frames = 0, errors = 0, sent = 0;
  std::uint64_t allocations = 0;
  {
    gw::alloc::Scope s;
    while (!bus.AtEnd()) {
      const Status st = bus.Receive(f, got);
      if (!st.ok()) {
        ++errors;
      } else if (got) {
        ++frames;
        sent += bus.Send(f).ok() ? 1 : 0;
      }
    }
    allocations = s.allocations();
  }
  CHECK(frames == 199);
  CHECK(errors == 200);
  CHECK(sent == 199);
  CHECK(allocations == 0);
}

}  // namespace gw::can
