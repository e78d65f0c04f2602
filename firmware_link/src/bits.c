#include "gwlink_internal.h"

uint64_t gwlink_load_le64(const gwlink_frame* f) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | f->data[i];
  return v;
}

void gwlink_store_le64(uint64_t word, gwlink_frame* f) {
  for (int i = 0; i < 8; ++i) {
    f->data[i] = (uint8_t)(word & 0xFFu);
    word >>= 8;
  }
}

bool gwlink_scale_round(float x, uint32_t scale, int32_t lo, int32_t hi, int32_t* out) {
  /* Union punning is defined in C99 (TC3) and needs no <string.h>. */
  union {
    float f;
    uint32_t u;
  } bits;
  bits.f = x;
  const uint32_t biased = (bits.u >> 23) & 0xFFu;
  uint32_t mantissa = bits.u & 0x7FFFFFu;
  if (biased == 0xFFu) return false; /* inf, NaN */
  int exponent = -149;               /* x = mantissa * 2^exponent */
  if (biased != 0) {
    mantissa |= 0x800000u;
    exponent = (int)biased - 150;
  }
  const uint64_t v = (uint64_t)mantissa * scale;
  uint64_t magnitude = 0;
  if (exponent >= 0) {
    if (v != 0) return false; /* |x| >= 2^23: beyond every field of ours */
  } else {
    const int shift = -exponent;
    /* v < 2^38: for shift > 39 the quotient is below 1/2 and rounds to 0. */
    if (shift <= 39) magnitude = (v + (1ull << (shift - 1))) >> shift;
  }
  const bool negative = (bits.u >> 31) != 0u;
  if (magnitude > 0x7FFFFFu) return false;
  const int32_t r = negative ? -(int32_t)magnitude : (int32_t)magnitude;
  if (r < lo || r > hi) return false;
  *out = r;
  return true;
}
