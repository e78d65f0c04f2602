#ifndef GWLINK_INTERNAL_H
#define GWLINK_INTERNAL_H
/* Bit-field access and exact quantization shared by the gwlink sources (not public API). */

#include "gwlink.h"

/* The 8 data bytes as one little-endian word: bit k of the word is DBC (Intel) bit k. */
uint64_t gwlink_load_le64(const gwlink_frame* f);
void gwlink_store_le64(uint64_t word, gwlink_frame* f);

static inline uint32_t gwlink_get_bits(uint64_t word, unsigned start, unsigned width) {
  return (uint32_t)((word >> start) & ((1ull << width) - 1u));
}

/* Two's-complement field of width 2..32. */
static inline int32_t gwlink_get_signed_bits(uint64_t word, unsigned start, unsigned width) {
  const uint32_t u = gwlink_get_bits(word, start, width);
  const uint32_t sign = 1u << (width - 1u);
  return (int32_t)((int64_t)(u ^ sign) - (int64_t)sign);
}

static inline void gwlink_set_bits(uint64_t* word, unsigned start, unsigned width, uint32_t value) {
  const uint64_t mask = ((1ull << width) - 1u) << start;
  *word = (*word & ~mask) | (((uint64_t)value << start) & mask);
}

/* round(x * scale), halves away from zero, computed exactly from the float's bits (scale
 * <= 2^14, so mantissa * scale fits 38 bits). false if x is not finite or the result is
 * outside lo..hi (|lo|, |hi| < 2^23). */
bool gwlink_scale_round(float x, uint32_t scale, int32_t lo, int32_t hi, int32_t* out);

#endif
