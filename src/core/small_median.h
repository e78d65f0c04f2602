#pragma once
/// \file
/// The median of a handful of floats (temporal median windows: the detector's smoothing,
/// PlateBend's 3 frames).
/// Errors: none (n < 1 is the caller's error). Complexity O(n²) (insertion sort, for n of a few
/// frames). Memory: none; sorts v in place; never allocates.

namespace gw {

/// Median of v[0..n), n >= 1: the middle value for an odd n, the mean of the middle two for an
/// even n. Reorders v[0..n) (sorted ascending on return).
inline float SmallMedian(float* v, int n) {
  for (int i = 1; i < n; ++i) {
    const float x = v[i];
    int j = i - 1;
    while (j >= 0 && v[j] > x) {
      v[j + 1] = v[j];
      --j;
    }
    v[j + 1] = x;
  }
  return (n % 2 == 1) ? v[n / 2] : 0.5f * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace gw
