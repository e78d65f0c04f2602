#ifndef GWLINK_H
#define GWLINK_H
/**
 * \file
 * gwlink: the graspwatch CAN link for the hand controller's firmware (issue #4). A C99,
 * freestanding library: no heap, no stdio, no libm, no <string.h>; only <stdint.h>, <stddef.h>
 * and <stdbool.h>. It is a second, independent implementation of protocol/graspwatch.dbc (the
 * host's C++ codecs in protocol/ are the first); protocol/golden/can_vectors.txt holds frames
 * both sides must encode and decode identically.
 *
 * What the firmware does with it:
 *   - encode the generic joint frames GW_JOINTS (gwlink_encode_joints) and the arm pose
 *     GW_ARM_POSE_POSITION / _ORIENTATION (gwlink_encode_arm_pose) it sends to graspwatch;
 *   - decode graspwatch's GW_EVENT and GW_STATUS (gwlink_decode_event, gwlink_decode_status)
 *     with the E2E check (AUTOSAR E2E Profile 1: CRC over the data id and bytes 1..7 in
 *     byte 0, counter 0..14 in bits 8..11).
 *
 * Wire format (little-endian "Intel" bit fields, bit k = bit k%8 of data[k/8]):
 *   GW_JOINTS 0x048: bits 0..7 sample counter (the same in every frame of one sample, +1 per
 *     sample, wraps 255 -> 0), 8..11 frame index i, 12..15 last frame index F-1, then three
 *     int16 joints 3i, 3i+1, 3i+2 at bits 16/32/48, 1e-4 rad (or m) per count, +-32767;
 *     -32768 = "no joint" (only in the last frame, after the last joint).
 *   GW_ARM_POSE_POSITION 0x04C: bits 0..7 pose counter, x/y/z int16 at 8/24/40 (1e-4 m),
 *     bits 56..63 reserved 0. GW_ARM_POSE_ORIENTATION 0x04D: bits 0..7 the same counter,
 *     qw/qx/qy/qz int14 at 8/22/36/50, 1/8191 per count.
 *   GW_EVENT 0x040 (data id 0x4701): byte 0 CRC, bits 8..11 counter, 12..15 kind (1..5),
 *     16..27 deformation level, 28..39 intersection level (0..4000 counts of 0.00025),
 *     40..63 frame index (low 24 bits).
 *   GW_STATUS 0x041 (data id 0x4702): byte 0 CRC, bits 8..11 counter, 12..15 state (0..4),
 *     16..31 fps (0.01 per count), bits 32..36 error flags, 37..39 reserved 0, 40..63 uptime s.
 *
 * Quantization (encoders): value / unit rounded to nearest, halves away from zero. For
 * float inputs this is computed exactly in integer arithmetic (no FPU needed), which is
 * bit-identical to the C++ codecs' double arithmetic (there x / 1e-4 is exact for a float x).
 * The quaternion is normalized in double (software on a Cortex-M4, like the C++); its norm
 * uses a Newton square root that may differ from libm's correctly rounded one by one ulp,
 * which changes a count only if q/|q|*8191 is within ~1e-12 of a half count.
 *
 * Every function is O(1) (joints: O(frames)), uses no memory but its arguments and a few
 * bytes of stack, never blocks and is reentrant (state lives in caller-owned structs). On
 * error, outputs are left untouched (all-or-nothing); receiver state changes only as
 * documented.
 */

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Result of every fallible call. */
typedef enum gwlink_status {
  GWLINK_OK = 0,
  GWLINK_INVALID_ARGUMENT = 1,  /**< NULL pointer, an input outside its range, id > 0x7FF */
  GWLINK_BUFFER_TOO_SMALL = 2,  /**< the output array holds fewer frames than needed */
  GWLINK_WRONG_FRAME = 3,       /**< extended frame, id not the expected one, or len != 8 */
  GWLINK_BAD_FIELD = 4,         /**< CRC holds but a field (the E2E counter included: 15) is
                                     outside its range, or reserved != 0 */
  GWLINK_CRC_MISMATCH = 5,      /**< E2E CRC does not match: frame corrupted or misrouted */
  GWLINK_REPEATED_COUNTER = 6   /**< E2E counter equals the last accepted one: stuck sender */
} gwlink_status;

/** A short constant name for `s` ("ok", "crc mismatch", ...); never NULL. */
const char* gwlink_status_name(gwlink_status s);

/** Default CAN ids (deployments may remap them; the E2E data ids never change). */
#define GWLINK_ID_EVENT 0x040u
#define GWLINK_ID_STATUS 0x041u
#define GWLINK_ID_JOINTS 0x048u
#define GWLINK_ID_ARM_POSE_POSITION 0x04Cu
#define GWLINK_ID_ARM_POSE_ORIENTATION 0x04Du
#define GWLINK_ID_MEASUREMENT 0x400u
#define GWLINK_MAX_STANDARD_ID 0x7FFu

#define GWLINK_DATA_ID_EVENT 0x4701u
#define GWLINK_DATA_ID_STATUS 0x4702u
#define GWLINK_DATA_ID_MEASUREMENT 0x4703u

#define GWLINK_JOINTS_PER_FRAME 3u
#define GWLINK_MAX_JOINT_FRAMES 16u
#define GWLINK_MAX_JOINTS 48u
/** Frames needed for n joints (n = 1..48). */
#define GWLINK_JOINT_FRAME_COUNT(n) (((n) + 2u) / 3u)

/** One classic CAN frame. */
typedef struct gwlink_frame {
  uint32_t id;       /**< 11-bit identifier (extended ids are never ours) */
  uint8_t len;       /**< data length, 0..8 */
  bool extended;     /**< 29-bit identifier */
  uint8_t data[8];
} gwlink_frame;

/* ---- CRC and E2E --------------------------------------------------------------------- */

/** CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF, not reflected) of n bytes;
 *  check("123456789") = 0x4B: AUTOSAR's Crc_CalculateCRC8 for a first call. O(n), bitwise
 *  (no table: 0 bytes of flash for data). */
uint8_t gwlink_crc8_sae_j1850(const uint8_t* bytes, size_t n);

/** The AUTOSAR E2E Profile 1 CRC (DataIDMode BOTH, CRC in byte 0) a protected frame must
 *  carry in data[0]: Crc_CalculateCRC8 chained from start 0xFF over [data_id & 0xFF,
 *  data_id >> 8, data[1], ..., data[7]], XORed with 0xFF, which is CRC-8 poly 0x1D with
 *  init 0x00 and no final xor over those 9 bytes. O(9 bytes), bitwise. */
uint8_t gwlink_e2e_crc(uint16_t data_id, const gwlink_frame* frame);

/** E2E receiver state for one data id. Zero-initialize or call gwlink_e2e_receiver_init. */
typedef struct gwlink_e2e_receiver {
  uint32_t accepted;       /**< frames accepted (incl. those after a counter jump) */
  uint32_t crc_errors;     /**< frames rejected: CRC mismatch */
  uint32_t repeated;       /**< frames rejected: same counter as the last accepted */
  uint32_t invalid_counter; /**< frames rejected: counter 15 with a good CRC */
  uint32_t counter_jumps;  /**< accepted frames whose counter skipped (delta >= 2) */
  uint32_t lost_frames;    /**< sum of (delta - 1) over the jumps (a lower bound) */
  uint8_t last_counter;
  bool synced;             /**< false: the next frame is accepted as the initial one */
} gwlink_e2e_receiver;

void gwlink_e2e_receiver_init(gwlink_e2e_receiver* rx);
/** Forget the last counter (after a bus-off, say); the counts are kept. */
void gwlink_e2e_resync(gwlink_e2e_receiver* rx);

/** Checks CRC and counter of an 8-byte protected frame (the caller checked id and len), as an
 *  AUTOSAR E2E_P01Check with MaxDeltaCounter 14: CRC mismatch -> GWLINK_CRC_MISMATCH
 *  (WRONGCRC); counter 15 -> GWLINK_BAD_FIELD (not a Profile 1 value); then
 *  delta = (counter - last) mod 15: first frame (INITIAL) or delta 1 (OK) -> GWLINK_OK;
 *  delta 2..14 (OKSOMELOST) -> GWLINK_OK with *lost_before = delta - 1; delta 0 (REPEATED)
 *  -> GWLINK_REPEATED_COUNTER. On error only the counts change. counter/lost_before may be
 *  NULL. */
gwlink_status gwlink_e2e_check(gwlink_e2e_receiver* rx, uint16_t data_id, const gwlink_frame* frame,
                               uint8_t* counter, uint8_t* lost_before);

/* ---- Encoders (firmware -> graspwatch) ------------------------------------------------ */

/** Encodes one joint sample (the URDF's joints in order, rad or m) into
 *  out[0 .. GWLINK_JOINT_FRAME_COUNT(joint_count) - 1], all with `sample_counter` (use +1 per
 *  sample, wrapping), and stores the frame count in *frames_written.
 *  GWLINK_INVALID_ARGUMENT: NULL pointer, joint_count not 1..48, a joint non-finite or
 *  |joint| > 3.2767 (rounds beyond +-32767 counts), id > 0x7FF. GWLINK_BUFFER_TOO_SMALL:
 *  out_capacity < frames needed. O(joint_count). */
gwlink_status gwlink_encode_joints(const float* joints, size_t joint_count, uint8_t sample_counter, uint32_t id,
                                   gwlink_frame* out, size_t out_capacity, size_t* frames_written);

/** The arm pose ^R T_E (robot base -> end effector). */
typedef struct gwlink_arm_pose {
  uint8_t counter;        /**< pose counter, shared by both frames (+1 per pose, wraps) */
  float position[3];      /**< x, y, z in m, each within +-3.2767 */
  float orientation[4];   /**< quaternion w, x, y, z, norm within 1 +- 0.01 (sent normalized) */
} gwlink_arm_pose;

/** Fills both halves of a pose. GWLINK_INVALID_ARGUMENT: NULL pointer, a non-finite value,
 *  a coordinate rounding outside -32768..32767 counts, |q| outside 1 +- 0.01, an id > 0x7FF. */
gwlink_status gwlink_encode_arm_pose(const gwlink_arm_pose* pose, uint32_t position_id, uint32_t orientation_id,
                                     gwlink_frame* position_frame, gwlink_frame* orientation_frame);

/* ---- Decoders (graspwatch -> firmware) ------------------------------------------------ */

/** GW_EVENT kinds. */
enum {
  GWLINK_EVENT_DEFORMED = 1,
  GWLINK_EVENT_CONTACT_LOST = 2,
  GWLINK_EVENT_OBJECT_FELL = 3,
  GWLINK_EVENT_TRACKING_LOST = 4,
  GWLINK_EVENT_CALIBRATION_DRIFT = 5 /**< the marker board's pose left the rig (levels 0) */
};

typedef struct gwlink_event {
  uint8_t kind;               /**< GWLINK_EVENT_* */
  float deformation_level;    /**< d(t), 0..1 */
  float intersection_level;   /**< I/O, 0..1 */
  uint32_t frame_index;       /**< low 24 bits of graspwatch's depth frame index */
  uint8_t counter;            /**< E2E counter 0..14 */
  uint8_t lost_before;        /**< events lost just before this one (counter gap - 1) */
} gwlink_event;

/** Checks, in order: id/extended/len (GWLINK_WRONG_FRAME); if the CRC holds, the fields
 *  (GWLINK_BAD_FIELD: kind not 1..5, a level > 4000 counts); then E2E (GWLINK_CRC_MISMATCH,
 *  GWLINK_BAD_FIELD for counter 15, GWLINK_REPEATED_COUNTER). `out` and rx's sequence state change only on GWLINK_OK.
 *  GWLINK_INVALID_ARGUMENT: a NULL pointer. */
gwlink_status gwlink_decode_event(const gwlink_frame* frame, uint32_t id, gwlink_e2e_receiver* rx,
                                  gwlink_event* out);

/** GW_STATUS module states and error flags. */
enum {
  GWLINK_STATE_STARTING = 0,
  GWLINK_STATE_IDLE = 1,
  GWLINK_STATE_SUPERVISING = 2,
  GWLINK_STATE_MAINTENANCE = 3,
  GWLINK_STATE_FAULT = 4
};
#define GWLINK_ERR_SENSOR_STALLED 0x01u
#define GWLINK_ERR_JOINTS_STALE 0x02u
#define GWLINK_ERR_CAN 0x04u
#define GWLINK_ERR_OVERLOAD 0x08u
#define GWLINK_ERR_CALIBRATION_DRIFT 0x10u

typedef struct gwlink_status_msg {
  uint8_t state;       /**< GWLINK_STATE_* */
  float fps;           /**< depth frames per second, 0..655.35 */
  uint8_t errors;      /**< GWLINK_ERR_* bits */
  uint32_t uptime_s;   /**< seconds since start, saturates at 16777215 */
  uint8_t counter;     /**< E2E counter 0..14 */
  uint8_t lost_before; /**< heartbeats lost just before this one */
} gwlink_status_msg;

/** As gwlink_decode_event; GWLINK_BAD_FIELD: state > 4 or reserved bits 37..39 set. */
gwlink_status gwlink_decode_status(const gwlink_frame* frame, uint32_t id, gwlink_e2e_receiver* rx,
                                   gwlink_status_msg* out);

#ifdef __cplusplus
}
#endif

#endif /* GWLINK_H */
