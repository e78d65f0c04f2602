#include "protocol/can_id_plan.h"

#include <doctest/doctest.h>

#include <string>

namespace gw::can {
namespace {

bool Fails(const CanIdPlan& p, const char* word) {
  const Status s = ValidateIdPlan(p);
  return s.code() == StatusCode::kInvalidArgument && std::string(s.message()).find(word) != std::string::npos;
}

TEST_CASE("the default plan is valid and outside every Allegro id") {
  const CanIdPlan p;
  CHECK(ValidateIdPlan(p).ok());
  CHECK(p.event == 0x040);
  CHECK(p.service_request == 0x7A0);
  CHECK(p.service_response == 0x7A8);
  for (std::uint32_t id : {p.event, p.status, p.joints, p.arm_pose_position, p.arm_pose_orientation, p.measurement,
                           p.service_request, p.service_response}) {
    CHECK_FALSE(IsAllegroId(id));
  }
}

TEST_CASE("IsAllegroId covers every (cmd << 2) | hand_id the hand uses, for hands 0..3") {
  const unsigned cmds[] = {0x20, 0x21, 0x22, 0x23, 0x30, 0x38, 0x39, 0x3A, 0x3B, 0x40, 0x41, 0x60,
                           0x61, 0x62, 0x63, 0x68, 0x80, 0x81, 0x88, 0xE0, 0xE1, 0xE2, 0xE3};
  for (unsigned c : cmds) {
    for (unsigned h = 0; h < 4; ++h) CHECK(IsAllegroId((c << 2) | h));
  }
  CHECK_FALSE(IsAllegroId(0x07F));
  CHECK_FALSE(IsAllegroId(0x090));
  CHECK_FALSE(IsAllegroId(0x390));
}

TEST_CASE("invalid plans name the problem") {
  CanIdPlan p;
  p.measurement = 0x800;
  CHECK(Fails(p, "11-bit"));
  p = CanIdPlan{};
  p.joints = 0x084;
  CHECK(Fails(p, "Allegro"));
  p = CanIdPlan{};
  p.status = p.event;
  CHECK(Fails(p, "share"));
  p = CanIdPlan{};
  p.event = 0x050;
  CHECK(Fails(p, "lowest"));
  p = CanIdPlan{};
  p.service_request = 0x800;
  CHECK(Fails(p, "service_request"));
  p = CanIdPlan{};
  p.service_response = p.service_request;
  CHECK(Fails(p, "share"));
  p = CanIdPlan{};
  p.service_response = 0x100;  // an Allegro command id
  CHECK(Fails(p, "service_response"));
  p = CanIdPlan{};
  p.service_request = 0x3F0;  // below the measurement frame: would outrank telemetry
  CHECK(Fails(p, "service ids"));
  p = CanIdPlan{};
  p.service_request = 0x7B0;  // any order between the two service ids is fine
  CHECK(ValidateIdPlan(p).ok());
  p = CanIdPlan{};
  p.allegro_hand_id = 4;
  CHECK(Fails(p, "allegro_hand_id"));
}

}  // namespace
}  // namespace gw::can
