#include "protocol/can_id_plan.h"

namespace gw::can {

bool IsAllegroId(std::uint32_t id) {
  return (id >= 0x080 && id <= 0x08F) || (id >= 0x0C0 && id <= 0x0C3) ||
         (id >= 0x0E0 && id <= 0x0EF) || (id >= 0x100 && id <= 0x38F);
}

Status ValidateIdPlan(const CanIdPlan& plan) {
  struct Entry {
    const char* name;
    std::uint32_t id;
  };
  const Entry entries[] = {{"event", plan.event},
                           {"status", plan.status},
                           {"joints", plan.joints},
                           {"arm_pose_position", plan.arm_pose_position},
                           {"arm_pose_orientation", plan.arm_pose_orientation},
                           {"measurement", plan.measurement},
                           {"service_request", plan.service_request},
                           {"service_response", plan.service_response}};
  for (const Entry& e : entries) {
    if (e.id > kMaxStandardId) {
      return InvalidArgument("CAN id plan: %s id 0x%X is not an 11-bit id", e.name, e.id);
    }
    if (IsAllegroId(e.id)) {
      return InvalidArgument("CAN id plan: %s id 0x%03X collides with the Allegro hand's ids", e.name, e.id);
    }
  }
  for (const Entry& a : entries) {
    for (const Entry& b : entries) {
      if (&a < &b && a.id == b.id) {
        return InvalidArgument("CAN id plan: %s and %s share id 0x%03X", a.name, b.name, a.id);
      }
    }
  }
  for (const Entry& e : entries) {
    if (&e != &entries[0] && e.id < plan.event) {
      return InvalidArgument("CAN id plan: event id 0x%03X must be the lowest (highest priority), %s is 0x%03X",
                             plan.event, e.name, e.id);
    }
  }
  for (const Entry& e : entries) {
    if (e.id != plan.service_request && e.id != plan.service_response &&
        (e.id > plan.service_request || e.id > plan.service_response)) {
      return InvalidArgument("CAN id plan: service ids 0x%03X/0x%03X must be above %s id 0x%03X (lowest priority)",
                             plan.service_request, plan.service_response, e.name, e.id);
    }
  }
  if (plan.allegro_hand_id > 3) {
    return InvalidArgument("CAN id plan: allegro_hand_id must be 0..3, got %u", unsigned{plan.allegro_hand_id});
  }
  return Status::Ok();
}

}  // namespace gw::can
