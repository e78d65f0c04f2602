#include "grasp/calibration_windows.h"

#include <algorithm>

namespace gw {

CalibrationWindows::CalibrationWindows(int frames, int width)
    : r_(std::clamp(frames, 2, kMaxReferenceFrames)),
      w_(std::clamp(width, 1, std::min(kMaxSmoothing, r_ - 1))),
      count_(w_ == 1 ? r_ : kCalibrationWindows) {}

bool CalibrationWindows::Next(int (&order)[kMaxReferenceFrames]) {
  if (t_ >= count_) return false;
  if (t_ < r_ - w_ + 1) {
    for (int i = 0; i < w_; ++i) order[i] = t_ + i;
  } else {
    for (int i = 0; i < r_; ++i) order[i] = i;
    for (int i = 0; i < w_; ++i) {  // partial Fisher–Yates
      lcg_ = lcg_ * 1664525u + 1013904223u;
      const int k = i + static_cast<int>((lcg_ >> 8) % static_cast<std::uint32_t>(r_ - i));
      std::swap(order[i], order[k]);
    }
  }
  ++t_;
  return true;
}

}  // namespace gw
