// Writes a candump log through CandumpLogBus and, next to it, the frames it sent as a plain
// expected-values file for pycan_crosscheck_test.py (python-can reads the log independently):
//   <t_us> <id hex> <ext 0/1> <rtr 0/1> <fd 0/1> <brs 0/1> <esi 0/1> <err 0/1> <len> <data hex|->
// Usage: candump_pycan_writer <log path> <expected path>
#include <cstdio>
#include <random>

#include "can/bus_frame_check.h"
#include "can/candump_log_bus.h"

int main(int argc, char** argv) {
  using namespace gw::can;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <log> <expected>\n", argv[0]);
    return 2;
  }
  std::int64_t now = 1700000000000000;
  std::mt19937 rng(2024);
  CandumpLogBus bus;
  CandumpLogOptions o;
  o.write_path = argv[1];
  o.interface = "vcan0";
  o.clock = [&] { return now += 1 + static_cast<std::int64_t>(rng() % 5000); };
  if (const gw::Status s = bus.Open(o); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message());
    return 2;
  }
  std::FILE* exp = std::fopen(argv[2], "w");
  if (exp == nullptr) return 2;
  constexpr unsigned kFdLens[] = {0, 3, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int i = 0; i < 400; ++i) {
    BusFrame f;
    const unsigned kind = i < 5 ? static_cast<unsigned>(i) : rng() % 5;  // each kind at least once
    f.extended = kind == 1 || ((kind == 2 || kind == 3) && rng() % 2 == 0);
    f.id = f.extended ? rng() & kMaxExtendedId : rng() & kMaxStandardId;
    f.rtr = kind == 2;
    f.fd = kind == 3;
    if (kind == 4) {  // python-can marks error frames that carry CAN_ERR_BUSERROR
      f.error = true;
      f.extended = false;
      f.id = 0x80 | (rng() & 0x47);
    }
    f.len = static_cast<std::uint8_t>(f.fd ? kFdLens[rng() % 10] : rng() % 9);
    if (f.error) f.len = 8;
    if (f.fd) {
      f.brs = rng() % 2 == 0;
      f.esi = rng() % 2 == 0;
    }
    if (!f.rtr) {
      for (int k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    }
    if (const gw::Status s = bus.Send(f); !s.ok()) {
      std::fprintf(stderr, "frame %d: %s\n", i, s.message());
      return 1;
    }
    std::fprintf(exp, "%lld %X %d %d %d %d %d %d %u ", static_cast<long long>(now), static_cast<unsigned>(f.id),
                 f.extended, f.rtr, f.fd, f.brs, f.esi, f.error, f.len);
    if (f.rtr || f.len == 0) std::fputc('-', exp);
    for (int k = 0; !f.rtr && k < f.len; ++k) std::fprintf(exp, "%02X", f.data[k]);
    std::fputc('\n', exp);
  }
  if (!bus.Flush().ok() || std::fclose(exp) != 0) return 1;
  return 0;
}
