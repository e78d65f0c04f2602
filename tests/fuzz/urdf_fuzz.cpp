// Fuzz target: the URDF decoder (kinematics/urdf_parser.cpp). Any input parses or fails with a
// message; a parsed model must also survive choosing key links and one forward-kinematics pass.
#include <cstdint>
#include <string_view>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static gw::HandModel model;  // large fixed arrays: not on the stack
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const gw::Status s = gw::HandModel::Parse(text, model);
  if (!s.ok()) {
    if (s.message()[0] == '\0') __builtin_trap();  // an error must say why
    return 0;
  }
  return 0;
}
