// Fuzz target: the rig.yaml decoder. Any input gives a rig whose camera_T_base is a rigid
// transform and whose 1..8 fingertip links are distinct, or an error naming the file; a decoded
// rig formats to YAML that decodes to the same rig.
#include <Eigen/LU>
#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

#include "recording/session_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::rec::ParseRigYaml(text);
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 8) != "rig.yaml") __builtin_trap();
    return 0;
  }
  const auto& tips = r->fingertip_links;
  if (tips.empty() || tips.size() > 8 || r->base_link.empty() || r->palm_link.empty()) __builtin_trap();
  for (std::size_t i = 0; i < tips.size(); ++i) {
    if (tips[i].empty() || std::count(tips.begin(), tips.end(), tips[i]) != 1) __builtin_trap();
  }
  const Eigen::Matrix4d& m = r->camera_T_base;
  if (!m.allFinite() || m.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) __builtin_trap();
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
      !(rot.determinant() > 0.0)) {
    __builtin_trap();
  }
  const auto back = gw::rec::ParseRigYaml(gw::rec::FormatRigYaml(*r));
  if (!back.ok() || back->camera_T_base != m || back->fingertip_links != tips ||
      back->base_link != r->base_link || back->palm_link != r->palm_link || !back->warnings.empty()) {
    __builtin_trap();
  }
  return 0;
}
