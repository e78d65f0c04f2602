#include "gwlink_internal.h"

#define GWLINK_JOINT_NOT_PRESENT (-32768)
#define GWLINK_NORM_TOLERANCE 0.01

static void clear_frame(gwlink_frame* f, uint32_t id) {
  f->id = id;
  f->len = 8;
  f->extended = false;
  for (int i = 0; i < 8; ++i) f->data[i] = 0;
}

gwlink_status gwlink_encode_joints(const float* joints, size_t joint_count, uint8_t sample_counter, uint32_t id,
                                   gwlink_frame* out, size_t out_capacity, size_t* frames_written) {
  if (joints == NULL || out == NULL || frames_written == NULL) return GWLINK_INVALID_ARGUMENT;
  if (joint_count < 1 || joint_count > GWLINK_MAX_JOINTS || id > GWLINK_MAX_STANDARD_ID) {
    return GWLINK_INVALID_ARGUMENT;
  }
  const size_t frames = GWLINK_JOINT_FRAME_COUNT(joint_count);
  if (out_capacity < frames) return GWLINK_BUFFER_TOO_SMALL;
  int16_t raw[GWLINK_MAX_JOINTS];
  for (size_t j = 0; j < joint_count; ++j) {
    int32_t c = 0;
    /* -32768 is the "no joint" marker, so joints are +-32767 counts. */
    if (!gwlink_scale_round(joints[j], 10000u, -32767, 32767, &c)) return GWLINK_INVALID_ARGUMENT;
    raw[j] = (int16_t)c;
  }
  for (size_t i = 0; i < frames; ++i) {
    uint64_t w = 0;
    gwlink_set_bits(&w, 0, 8, sample_counter);
    gwlink_set_bits(&w, 8, 4, (uint32_t)i);
    gwlink_set_bits(&w, 12, 4, (uint32_t)(frames - 1u));
    for (unsigned s = 0; s < GWLINK_JOINTS_PER_FRAME; ++s) {
      const size_t j = i * GWLINK_JOINTS_PER_FRAME + s;
      const int32_t v = j < joint_count ? raw[j] : GWLINK_JOINT_NOT_PRESENT;
      gwlink_set_bits(&w, 16u + 16u * s, 16, (uint32_t)v);
    }
    clear_frame(&out[i], id);
    gwlink_store_le64(w, &out[i]);
  }
  *frames_written = frames;
  return GWLINK_OK;
}

/* Newton's iteration from 1: the caller has checked 0.9 < x < 1.1, so the error falls
 * 0.05 -> 1e-3 -> 1e-6 -> 1e-12 -> below one ulp; six steps leave r within an ulp of sqrt(x)
 * without libm. */
static double sqrt_near_one(double x) {
  double r = 1.0;
  for (int i = 0; i < 6; ++i) r = 0.5 * (r + x / r);
  return r;
}

/* |x| < 2^30: nearest integer, halves away from zero (C's lround without libm). x - trunc(x)
 * is exact in binary floating point. */
static int32_t round_half_away(double x) {
  int32_t t = (int32_t)x;
  const double f = x - (double)t;
  if (f >= 0.5) {
    ++t;
  } else if (f <= -0.5) {
    --t;
  }
  return t;
}

gwlink_status gwlink_encode_arm_pose(const gwlink_arm_pose* pose, uint32_t position_id, uint32_t orientation_id,
                                     gwlink_frame* position_frame, gwlink_frame* orientation_frame) {
  if (pose == NULL || position_frame == NULL || orientation_frame == NULL) return GWLINK_INVALID_ARGUMENT;
  if (position_id > GWLINK_MAX_STANDARD_ID || orientation_id > GWLINK_MAX_STANDARD_ID) {
    return GWLINK_INVALID_ARGUMENT;
  }
  int32_t p[3];
  for (int i = 0; i < 3; ++i) {
    if (!gwlink_scale_round(pose->position[i], 10000u, -32768, 32767, &p[i])) return GWLINK_INVALID_ARGUMENT;
  }
  const double q[4] = {(double)pose->orientation[0], (double)pose->orientation[1], (double)pose->orientation[2],
                       (double)pose->orientation[3]};
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  /* |norm - 1| <= 0.01 implies 0.98 < n2 < 1.03; the comparison also rejects NaN. */
  if (!(n2 > 0.9 && n2 < 1.1)) return GWLINK_INVALID_ARGUMENT;
  const double norm = sqrt_near_one(n2);
  const double dev = norm > 1.0 ? norm - 1.0 : 1.0 - norm;
  if (dev > GWLINK_NORM_TOLERANCE) return GWLINK_INVALID_ARGUMENT;
  /* Same operations, in the same order, as the host codec: q / norm / (1 / 8191). */
  const double unit = 1.0 / 8191.0;
  uint64_t wp = 0;
  gwlink_set_bits(&wp, 0, 8, pose->counter);
  for (unsigned i = 0; i < 3; ++i) gwlink_set_bits(&wp, 8u + 16u * i, 16, (uint32_t)p[i]);
  uint64_t wq = 0;
  gwlink_set_bits(&wq, 0, 8, pose->counter);
  for (unsigned i = 0; i < 4; ++i) {
    gwlink_set_bits(&wq, 8u + 14u * i, 14, (uint32_t)round_half_away(q[i] / norm / unit));
  }
  clear_frame(position_frame, position_id);
  gwlink_store_le64(wp, position_frame);
  clear_frame(orientation_frame, orientation_id);
  gwlink_store_le64(wq, orientation_frame);
  return GWLINK_OK;
}
