#include "protocol/status_frame.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "testing/says.h"

namespace gw::can {
namespace {

using ::gw::testing::Says;

StatusMessage Msg(ModuleState st, float fps, std::uint8_t errors, std::uint32_t uptime) {
  StatusMessage m;
  m.state = st;
  m.fps = fps;
  m.errors = errors;
  m.uptime_s = uptime;
  return m;
}

// supervising (2), counter 9, 29.97 fps (2997 = 0x0BB5), joints stale | overload (0x0A),
// uptime 3600 s (0x000E10); E2E Profile 1 CRC (crcmod: CRC-8 poly 0x1D, init 0, no xorout) of
// 02 47 29 B5 0B 0A 10 0E 00 = 0xAE.
const CanFrame kGolden{0x041, 8, false, {0xAE, 0x29, 0xB5, 0x0B, 0x0A, 0x10, 0x0E, 0x00}};

TEST_CASE("golden status frame") {
  CanFrame f;
  REQUIRE(EncodeStatus(Msg(ModuleState::kSupervising, 29.97f, kErrorJointsStale | kErrorOverload, 3600), 9, 0x041, f).ok());
  for (int i = 0; i < 8; ++i) CHECK(f.data[i] == kGolden.data[i]);
  E2eReceiver rx;
  StatusMessage m;
  REQUIRE(DecodeStatus(kGolden, 0x041, rx, m).ok());
  CHECK(m.state == ModuleState::kSupervising);
  CHECK(m.fps == doctest::Approx(29.97f));
  CHECK(m.errors == (kErrorJointsStale | kErrorOverload));
  CHECK(m.uptime_s == 3600);
  CHECK(m.e2e.counter == 9);
}

TEST_CASE("round trip of all states and error bits; uptime saturates") {
  E2eSender tx;
  E2eReceiver rx;
  for (unsigned st = 0; st <= 4; ++st) {
    for (unsigned err = 0; err <= kErrorMask; ++err) {
      const float fps = static_cast<float>(st * 31 + err) * 0.37f;
      CanFrame f;
      REQUIRE(EncodeStatus(Msg(static_cast<ModuleState>(st), fps, static_cast<std::uint8_t>(err), err * 100000u), tx.Next(),
                           0x041, f).ok());
      StatusMessage m;
      REQUIRE(DecodeStatus(f, 0x041, rx, m).ok());
      CHECK(static_cast<unsigned>(m.state) == st);
      CHECK(m.errors == err);
      CHECK(std::abs(m.fps - fps) <= 0.005f + 1e-4f);
      CHECK(m.uptime_s == err * 100000u);
    }
  }
  CanFrame f;
  REQUIRE(EncodeStatus(Msg(ModuleState::kIdle, 30, 0, 0xFFFFFFFFu), 0, 0x041, f).ok());
  StatusMessage m;
  E2eReceiver rx2;
  REQUIRE(DecodeStatus(f, 0x041, rx2, m).ok());
  CHECK(m.uptime_s == kMaxUptime);
}

TEST_CASE("status errors are reported") {
  E2eReceiver rx;
  StatusMessage m;
  CanFrame f = kGolden;
  f.len = 0;
  CHECK(Says(DecodeStatus(f, 0x041, rx, m), "len 0"));
  f = kGolden;
  f.data[0] ^= 0xFF;
  CHECK(Says(DecodeStatus(f, 0x041, rx, m), "CRC"));
  f = kGolden;
  f.data[4] = 0x20;  // reserved error bit 37
  E2eProtect(kDataIdStatus, 9, f);
  CHECK(Says(DecodeStatus(f, 0x041, rx, m), "reserved"));
  f = kGolden;
  f.data[1] = 0x59;  // state 5
  E2eProtect(kDataIdStatus, 9, f);
  CHECK(Says(DecodeStatus(f, 0x041, rx, m), "state 5"));
  CHECK(EncodeStatus(Msg(ModuleState::kIdle, -1, 0, 0), 0, 0x041, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeStatus(Msg(ModuleState::kIdle, 700, 0, 0), 0, 0x041, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeStatus(Msg(ModuleState::kIdle, 30, 0x20, 0), 0, 0x041, f).code() == StatusCode::kInvalidArgument);
  // Bit 36, the calibration drift, is a flag of its own.
  REQUIRE(EncodeStatus(Msg(ModuleState::kIdle, 30, kErrorCalibrationDrift, 0), 10, 0x041, f).ok());
  CHECK(f.data[4] == 0x10);
  REQUIRE(DecodeStatus(f, 0x041, rx, m).ok());
  CHECK(m.errors == kErrorCalibrationDrift);
  CHECK(EncodeStatus(Msg(static_cast<ModuleState>(5), 30, 0, 0), 0, 0x041, f).code() == StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gw::can

TEST_CASE("status: ModuleStateName names every state, '?' outside the enum") {
  CHECK(std::string(gw::can::ModuleStateName(gw::can::ModuleState::kStarting)) == "starting");
  CHECK(std::string(gw::can::ModuleStateName(gw::can::ModuleState::kIdle)) == "idle");
  CHECK(std::string(gw::can::ModuleStateName(gw::can::ModuleState::kSupervising)) == "supervising");
  CHECK(std::string(gw::can::ModuleStateName(gw::can::ModuleState::kMaintenance)) == "maintenance");
  CHECK(std::string(gw::can::ModuleStateName(gw::can::ModuleState::kFault)) == "fault");
  CHECK(std::string(gw::can::ModuleStateName(static_cast<gw::can::ModuleState>(9))) == "?");
}
