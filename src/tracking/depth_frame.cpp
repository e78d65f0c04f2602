#include "tracking/depth_frame.h"

#include <cmath>

namespace gw {

Status ValidateDepthFrame(const DepthFrame& frame) {
  const Intrinsics& k = frame.intrinsics;
  const std::size_t pixels = std::size_t{k.width} * k.height;
  if (pixels == 0) return InvalidArgument("tracker: frame is %ux%u", k.width, k.height);
  if (frame.depth_m.empty() == frame.depth_raw.empty())
    return InvalidArgument("tracker: give the depth in metres or raw, one of them");
  const std::size_t depth_n = frame.depth_m.empty() ? frame.depth_raw.size() : frame.depth_m.size();
  if (depth_n != pixels)
    return InvalidArgument("tracker: depth has %zu pixels, frame %zu", depth_n, pixels);
  if (!frame.depth_raw.empty() && !(frame.depth_scale > 0.0f && std::isfinite(frame.depth_scale)))
    return InvalidArgument("tracker: depth_scale must be finite and > 0");
  if (!frame.hand_mask.empty() && frame.hand_mask.size() != pixels)
    return InvalidArgument("tracker: hand mask has %zu pixels, frame %zu", frame.hand_mask.size(),
                           pixels);
  if (!frame.object_mask.empty() && frame.object_mask.size() != pixels)
    return InvalidArgument("tracker: object mask has %zu pixels, frame %zu", frame.object_mask.size(),
                           pixels);
  if (!(k.fx > 0.0f) || !(k.fy > 0.0f) || !std::isfinite(k.fx) || !std::isfinite(k.fy) ||
      !std::isfinite(k.cx) || !std::isfinite(k.cy))
    return InvalidArgument("tracker: focal lengths must be finite and > 0");
  return Status::Ok();
}

}  // namespace gw
