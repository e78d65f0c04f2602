#include "protocol/measurement_frame.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "testing/says.h"

namespace gw::can {
namespace {

using ::gw::testing::Says;

constexpr double kCm3 = 1e-6;

MeasurementMessage Msg(WireFsmState fsm, float d, bool found, double h, double o, double i) {
  MeasurementMessage m;
  m.fsm = fsm;
  m.deformation_level = d;
  m.object_found = found;
  m.hand_volume = h;
  m.object_volume = o;
  m.intersection_volume = i;
  return m;
}

// deformed (2), counter 14, d 0.2 (50), H 1000 cm^3 (4000), O 65 cm^3 (260), I 1.5 cm^3 (6):
// fields at bits 12, 14, 22, 36, 50; E2E Profile 1 CRC (crcmod: CRC-8 poly 0x1D, init 0, no
// xorout) of 03 47 AE 0C E8 43 10 18 00 = 0x63.
const CanFrame kGolden{0x400, 8, false, {0x63, 0xAE, 0x0C, 0xE8, 0x43, 0x10, 0x18, 0x00}};
// object not found: O and I = 16383 (not available), undeformed, counter 0, H 1000 cm^3; CRC of
// 03 47 00 00 E8 F3 FF FF FF = 0x84.
const CanFrame kGoldenNotFound{0x400, 8, false, {0x84, 0x00, 0x00, 0xE8, 0xF3, 0xFF, 0xFF, 0xFF}};

TEST_CASE("golden measurement frames") {
  CanFrame f;
  REQUIRE(EncodeMeasurement(Msg(WireFsmState::kDeformed, 0.2f, true, 1000 * kCm3, 65 * kCm3, 1.5 * kCm3), 14, 0x400, f).ok());
  for (int i = 0; i < 8; ++i) CHECK(f.data[i] == kGolden.data[i]);
  REQUIRE(EncodeMeasurement(Msg(WireFsmState::kUndeformed, 0, false, 1000 * kCm3, 7, 7), 0, 0x400, f).ok());
  for (int i = 0; i < 8; ++i) CHECK(f.data[i] == kGoldenNotFound.data[i]);
  E2eReceiver rx;
  MeasurementMessage m;
  REQUIRE(DecodeMeasurement(kGolden, 0x400, rx, m).ok());
  CHECK(m.fsm == WireFsmState::kDeformed);
  CHECK(m.deformation_level == doctest::Approx(0.2f));
  CHECK(m.object_found);
  CHECK(m.hand_volume == doctest::Approx(1000 * kCm3));
  CHECK(m.object_volume == doctest::Approx(65 * kCm3));
  CHECK(m.intersection_volume == doctest::Approx(1.5 * kCm3));
  REQUIRE(DecodeMeasurement(kGoldenNotFound, 0x400, rx, m).ok());
  CHECK_FALSE(m.object_found);
  CHECK(m.object_volume == 0.0);
  CHECK(m.e2e.counter == 0);
}

TEST_CASE("round trip (quantization 0.125 cm^3), saturation") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> vol(0.0, 4000 * kCm3);
  E2eSender tx;
  E2eReceiver rx;
  for (int k = 0; k < 500; ++k) {
    const auto fsm = static_cast<WireFsmState>(k % 3);
    const float d = static_cast<float>(k % 251) / 250.0f;
    const MeasurementMessage in = Msg(fsm, d, k % 5 != 0, vol(rng), vol(rng), vol(rng));
    CanFrame f;
    REQUIRE(EncodeMeasurement(in, tx.Next(), 0x400, f).ok());
    MeasurementMessage m;
    REQUIRE(DecodeMeasurement(f, 0x400, rx, m).ok());
    CHECK(m.fsm == fsm);
    CHECK(std::abs(m.deformation_level - d) <= 0.002f + 1e-6f);
    CHECK(m.object_found == in.object_found);
    CHECK(std::abs(m.hand_volume - in.hand_volume) <= 0.125 * kCm3 + 1e-12);
    if (in.object_found) {
      CHECK(std::abs(m.object_volume - in.object_volume) <= 0.125 * kCm3 + 1e-12);
      CHECK(std::abs(m.intersection_volume - in.intersection_volume) <= 0.125 * kCm3 + 1e-12);
    }
  }
  CanFrame f;
  REQUIRE(EncodeMeasurement(Msg(WireFsmState::kOnHold, 1, true, 1.0, 5000 * kCm3, 0), 0, 0x400, f).ok());
  MeasurementMessage m;
  E2eReceiver rx2;
  REQUIRE(DecodeMeasurement(f, 0x400, rx2, m).ok());
  CHECK(m.hand_volume == doctest::Approx(4095.5 * kCm3));  // saturated
  CHECK(m.object_volume == doctest::Approx(4095.5 * kCm3));
}

TEST_CASE("measurement errors are reported") {
  E2eReceiver rx;
  MeasurementMessage m;
  CanFrame f = kGolden;
  f.len = 9;
  CHECK(Says(DecodeMeasurement(f, 0x400, rx, m), "len 9"));
  f = kGolden;
  f.data[3] ^= 0x40;
  CHECK(Says(DecodeMeasurement(f, 0x400, rx, m), "CRC"));
  f = kGolden;
  f.data[1] |= 0x30;  // FSM 3
  E2eProtect(kDataIdMeasurement, 14, f);
  CHECK(Says(DecodeMeasurement(f, 0x400, rx, m), "FSM state 3"));
  f = kGoldenNotFound;
  f.data[7] = 0x7F;  // I available, O not
  E2eProtect(kDataIdMeasurement, 0, f);
  CHECK(Says(DecodeMeasurement(f, 0x400, rx, m), "only one of O and I"));
  CHECK(EncodeMeasurement(Msg(WireFsmState::kDeformed, 0, true, -1, 0, 0), 0, 0x400, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeMeasurement(Msg(WireFsmState::kDeformed, 0, true, 0, NAN, 0), 0, 0x400, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeMeasurement(Msg(WireFsmState::kDeformed, 2, true, 0, 0, 0), 0, 0x400, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeMeasurement(Msg(static_cast<WireFsmState>(3), 0, true, 0, 0, 0), 0, 0x400, f).code() ==
        StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gw::can
