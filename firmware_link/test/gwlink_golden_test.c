/* firmware_link_golden: gwlink (the C side) against protocol/golden/can_vectors.txt, the
 * vectors the C++ codecs produced, protocol/golden/e2e_p01_vectors.txt, AUTOSAR E2E Profile 1
 * frames computed with crcmod (independent of both codecs), plus gwlink's error paths.
 *   - every Profile 1 vector's byte 0 is gwlink_e2e_crc of its data id and bytes, and a fresh
 *     receiver accepts it;
 *   - every @joints / @arm_pose directive, encoded by gwlink, gives byte for byte the frames
 *     that follow it in the file;
 *   - every GW_EVENT / GW_STATUS frame, decoded by gwlink in file order with one E2E receiver
 *     per message, gives the outcome (ok, lost=N, crc, repeated) and the field values on its
 *     line (floats exactly: both sides compute the correctly rounded counts * unit);
 *   - the quantization equals round((double)x * 10000) (libm, exact for a float x) over many
 *     pseudo-random floats, and the documented errors leave outputs untouched.
 * Usage: firmware_link_golden <can_vectors.txt> <e2e_p01_vectors.txt>. A host test program: stdio and libm are fine
 * here, the library itself uses neither. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gwlink.h"

static int g_checks;
static int g_failures;
static int g_line;

#define CHECK(cond)                                                                      \
  do {                                                                                   \
    ++g_checks;                                                                          \
    if (!(cond)) {                                                                       \
      ++g_failures;                                                                      \
      fprintf(stderr, "%s:%d: CHECK(%s) failed (vector line %d)\n", __FILE__, __LINE__, #cond, g_line); \
    }                                                                                    \
  } while (0)

/* ---- parsing ------------------------------------------------------------------------- */

/* The value of "key=" in a space-separated line, copied into buf; NULL if absent. */
static const char* field(const char* line, const char* key, char* buf, size_t size) {
  const size_t n = strlen(key);
  for (const char* p = line; (p = strstr(p, key)) != NULL; p += n) {
    if ((p == line || p[-1] == ' ') && p[n] == '=') {
      const char* v = p + n + 1;
      size_t len = strcspn(v, " \n");
      if (len >= size) len = size - 1;
      memcpy(buf, v, len);
      buf[len] = '\0';
      return buf;
    }
  }
  return NULL;
}

static size_t float_list(const char* csv, float* out, size_t max) {
  size_t n = 0;
  const char* p = csv;
  while (*p != '\0' && n < max) {
    char* end = NULL;
    out[n++] = strtof(p, &end);
    if (end == p) break;
    p = (*end == ',') ? end + 1 : end;
  }
  return n;
}

/* "(ts) iface ID#HEX <rest>": fills frame, returns a pointer to <rest> or NULL. */
static const char* parse_candump(const char* line, gwlink_frame* f) {
  const char* sp = strchr(line, ' ');
  if (sp == NULL) return NULL;
  sp = strchr(sp + 1, ' ');
  if (sp == NULL) return NULL;
  const char* hash = strchr(sp, '#');
  if (hash == NULL) return NULL;
  memset(f, 0, sizeof(*f));
  f->id = (uint32_t)strtoul(sp + 1, NULL, 16);
  f->extended = (hash - sp - 1) > 3;
  const char* h = hash + 1;
  while (f->len < 8 && h[0] != ' ' && h[0] != '\0' && h[1] != '\0') {
    char byte[3] = {h[0], h[1], '\0'};
    f->data[f->len++] = (uint8_t)strtoul(byte, NULL, 16);
    h += 2;
  }
  return *h == ' ' ? h + 1 : NULL;
}

static bool same_frame(const gwlink_frame* a, const gwlink_frame* b) {
  if (a->id != b->id || a->len != b->len || a->extended != b->extended) return false;
  for (int i = 0; i < a->len; ++i) {
    if (a->data[i] != b->data[i]) return false;
  }
  return true;
}

static long ival(const char* line, const char* key) {
  char buf[64];
  const char* v = field(line, key, buf, sizeof(buf));
  CHECK(v != NULL);
  return v ? strtol(v, NULL, 10) : -1;
}

static float fval(const char* line, const char* key) {
  char buf[64];
  const char* v = field(line, key, buf, sizeof(buf));
  CHECK(v != NULL);
  return v ? strtof(v, NULL) : NAN;
}

/* "ok" / "lost=N" / "crc" / "repeated" for a decode result. */
static void outcome(gwlink_status s, uint8_t lost, char* buf, size_t size) {
  if (s == GWLINK_OK) {
    if (lost) {
      snprintf(buf, size, "lost=%u", (unsigned)lost);
    } else {
      snprintf(buf, size, "ok");
    }
  } else if (s == GWLINK_CRC_MISMATCH) {
    snprintf(buf, size, "crc");
  } else if (s == GWLINK_REPEATED_COUNTER) {
    snprintf(buf, size, "repeated");
  } else {
    snprintf(buf, size, "invalid");
  }
}

/* ---- the golden file ----------------------------------------------------------------- */

typedef struct {
  int joint_samples, arm_poses, encoded_frames, events, statuses, crc, repeated, lost, other;
} tally;

static void check_event(const char* rest, const gwlink_frame* f, gwlink_e2e_receiver* rx, tally* t) {
  gwlink_event e;
  memset(&e, 0, sizeof(e));
  const gwlink_status s = gwlink_decode_event(f, GWLINK_ID_EVENT, rx, &e);
  char got[32];
  char want[32];
  outcome(s, e.lost_before, got, sizeof(got));
  sscanf(rest, "%*s %31s", want);
  CHECK(strcmp(got, want) == 0);
  if (strcmp(got, want) != 0) fprintf(stderr, "  GW_EVENT outcome %s, file says %s\n", got, want);
  ++t->events;
  t->crc += s == GWLINK_CRC_MISMATCH;
  t->repeated += s == GWLINK_REPEATED_COUNTER;
  t->lost += s == GWLINK_OK && e.lost_before > 0;
  CHECK(ival(rest, "EventCrc") == f->data[0]);
  CHECK(ival(rest, "EventCounter") == (f->data[1] & 0x0F));
  if (s != GWLINK_OK) return;
  CHECK(e.counter == (f->data[1] & 0x0F));
  CHECK(ival(rest, "EventKind") == e.kind);
  CHECK(fval(rest, "EventDeformationLevel") == e.deformation_level);
  CHECK(fval(rest, "EventIntersectionLevel") == e.intersection_level);
  CHECK(ival(rest, "EventFrameIndex") == (long)e.frame_index);
}

static void check_status(const char* rest, const gwlink_frame* f, gwlink_e2e_receiver* rx, tally* t) {
  gwlink_status_msg m;
  memset(&m, 0, sizeof(m));
  const gwlink_status s = gwlink_decode_status(f, GWLINK_ID_STATUS, rx, &m);
  char got[32];
  char want[32];
  outcome(s, m.lost_before, got, sizeof(got));
  sscanf(rest, "%*s %31s", want);
  CHECK(strcmp(got, want) == 0);
  if (strcmp(got, want) != 0) fprintf(stderr, "  GW_STATUS outcome %s, file says %s\n", got, want);
  ++t->statuses;
  t->crc += s == GWLINK_CRC_MISMATCH;
  t->repeated += s == GWLINK_REPEATED_COUNTER;
  t->lost += s == GWLINK_OK && m.lost_before > 0;
  CHECK(ival(rest, "StatusCrc") == f->data[0]);
  CHECK(ival(rest, "StatusCounter") == (f->data[1] & 0x0F));
  if (s != GWLINK_OK) return;
  CHECK(m.counter == (f->data[1] & 0x0F));
  CHECK(ival(rest, "StatusState") == m.state);
  CHECK(fval(rest, "StatusFps") == m.fps);
  CHECK(ival(rest, "StatusErrSensorStalled") == ((m.errors & GWLINK_ERR_SENSOR_STALLED) ? 1 : 0));
  CHECK(ival(rest, "StatusErrJointsStale") == ((m.errors & GWLINK_ERR_JOINTS_STALE) ? 1 : 0));
  CHECK(ival(rest, "StatusErrCan") == ((m.errors & GWLINK_ERR_CAN) ? 1 : 0));
  CHECK(ival(rest, "StatusErrOverload") == ((m.errors & GWLINK_ERR_OVERLOAD) ? 1 : 0));
  CHECK(ival(rest, "StatusErrCalibrationDrift") == ((m.errors & GWLINK_ERR_CALIBRATION_DRIFT) ? 1 : 0));
  CHECK(ival(rest, "StatusUptime") == (long)m.uptime_s);
}

static int run_golden(const char* path) {
  FILE* in = fopen(path, "r");
  if (in == NULL) {
    fprintf(stderr, "cannot open %s\n", path);
    return 1;
  }
  tally t;
  memset(&t, 0, sizeof(t));
  gwlink_e2e_receiver event_rx;
  gwlink_e2e_receiver status_rx;
  gwlink_e2e_receiver_init(&event_rx);
  gwlink_e2e_receiver_init(&status_rx);
  gwlink_frame expected[GWLINK_MAX_JOINT_FRAMES];
  size_t pending = 0;
  size_t next = 0;
  static char line[8192];
  char buf[4096];
  g_line = 0;
  while (fgets(line, sizeof(line), in) != NULL) {
    ++g_line;
    if (line[0] == '#' || line[0] == '\n') continue;
    if (line[0] == '@') {
      CHECK(next == pending); /* the previous directive's frames all followed it */
      pending = 0;
      next = 0;
      const long counter = ival(line, "counter");
      if (strncmp(line, "@joints ", 8) == 0) {
        float joints[GWLINK_MAX_JOINTS + 1];
        const size_t n = float_list(field(line, "joints", buf, sizeof(buf)), joints, GWLINK_MAX_JOINTS + 1);
        CHECK(gwlink_encode_joints(joints, n, (uint8_t)counter, GWLINK_ID_JOINTS, expected,
                                   GWLINK_MAX_JOINT_FRAMES, &pending) == GWLINK_OK);
        ++t.joint_samples;
      } else if (strncmp(line, "@arm_pose ", 10) == 0) {
        gwlink_arm_pose p;
        p.counter = (uint8_t)counter;
        CHECK(float_list(field(line, "position", buf, sizeof(buf)), p.position, 3) == 3);
        CHECK(float_list(field(line, "orientation", buf, sizeof(buf)), p.orientation, 4) == 4);
        CHECK(gwlink_encode_arm_pose(&p, GWLINK_ID_ARM_POSE_POSITION, GWLINK_ID_ARM_POSE_ORIENTATION, &expected[0],
                                     &expected[1]) == GWLINK_OK);
        pending = 2;
        ++t.arm_poses;
      }
      continue; /* @event/@status/@measurement: the firmware does not encode those */
    }
    gwlink_frame f;
    const char* rest = parse_candump(line, &f);
    CHECK(rest != NULL);
    if (rest == NULL) continue;
    if (next < pending) {
      CHECK(same_frame(&expected[next], &f));
      if (!same_frame(&expected[next], &f)) {
        fprintf(stderr, "  gwlink encoded %03X#", (unsigned)expected[next].id);
        for (int i = 0; i < expected[next].len; ++i) fprintf(stderr, "%02X", expected[next].data[i]);
        fprintf(stderr, ", the C++ codecs: %s", line);
      }
      ++next;
      ++t.encoded_frames;
      continue;
    }
    if (strncmp(rest, "GW_EVENT ", 9) == 0) {
      check_event(rest, &f, &event_rx, &t);
    } else if (strncmp(rest, "GW_STATUS ", 10) == 0) {
      check_status(rest, &f, &status_rx, &t);
    } else {
      ++t.other;
    }
  }
  fclose(in);
  CHECK(next == pending);
  /* The file exercises every path (a truncated or emptied file fails here). */
  CHECK(t.joint_samples >= 4);
  CHECK(t.arm_poses >= 10);
  CHECK(t.encoded_frames >= 50);
  CHECK(t.events >= 7);
  CHECK(t.statuses >= 9);
  CHECK(t.crc >= 2);
  CHECK(t.repeated >= 2);
  CHECK(t.lost >= 2);
  /* Rejected: events 1 repeated + 1 crc; statuses 1 repeated + 1 crc + 1 counter 15. */
  CHECK(event_rx.accepted == (uint32_t)t.events - 2u && status_rx.accepted == (uint32_t)t.statuses - 3u);
  CHECK(status_rx.invalid_counter == 1u && event_rx.invalid_counter == 0u);
  printf("golden vectors: %d joint samples + %d arm poses encoded to %d identical frames; %d events, %d status "
         "decoded identically (%d CRC errors, %d repeated, %d counter jumps); %d other frames\n",
         t.joint_samples, t.arm_poses, t.encoded_frames, t.events, t.statuses, t.crc, t.repeated, t.lost, t.other);
  return 0;
}

/* ---- unit checks ----------------------------------------------------------------------- */

static uint32_t g_seed = 2463534242u;
static uint32_t xorshift(void) {
  g_seed ^= g_seed << 13;
  g_seed ^= g_seed >> 17;
  g_seed ^= g_seed << 5;
  return g_seed;
}

static void check_quantization(void) {
  /* Random floats within +-3.28 plus every value near the ties k + 0.5 counts. */
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    float x;
    if (k % 2 == 0) {
      x = (float)((double)xorshift() / 4294967296.0 * 6.56 - 3.28);
    } else {
      const double tie = ((double)(int32_t)(xorshift() % 65534u) - 32767.0 + 0.5) / 10000.0;
      x = (float)tie;
      for (int step = (int)(xorshift() % 5u); step > 0; --step) x = nextafterf(x, (k & 2) ? 10.0f : -10.0f);
    }
    const double ref = round((double)x * 10000.0); /* exact product, libm rounds halves away */
    gwlink_frame f[1];
    size_t n = 0;
    const gwlink_status s = gwlink_encode_joints(&x, 1, 0, GWLINK_ID_JOINTS, f, 1, &n);
    if (ref < -32767.0 || ref > 32767.0) {
      CHECK(s == GWLINK_INVALID_ARGUMENT);
      continue;
    }
    CHECK(s == GWLINK_OK);
    const int16_t raw = (int16_t)(f[0].data[2] | (f[0].data[3] << 8));
    if (raw != (int16_t)ref) fprintf(stderr, "  %.9g: gwlink %d, reference %.0f\n", (double)x, raw, ref);
    CHECK(raw == (int16_t)ref);
    ++checked;
  }
  CHECK(checked > 190000);
}

static void check_errors(void) {
  CHECK(gwlink_crc8_sae_j1850((const uint8_t*)"123456789", 9) == 0x4B);
  CHECK(strcmp(gwlink_status_name(GWLINK_CRC_MISMATCH), "crc mismatch") == 0);

  float joints[49] = {0};
  gwlink_frame out[GWLINK_MAX_JOINT_FRAMES];
  memset(out, 0xAB, sizeof(out));
  size_t n = 99;
  CHECK(gwlink_encode_joints(joints, 0, 0, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  CHECK(gwlink_encode_joints(joints, 49, 0, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  CHECK(gwlink_encode_joints(joints, 3, 0, 0x800, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  CHECK(gwlink_encode_joints(NULL, 3, 0, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  CHECK(gwlink_encode_joints(joints, 7, 0, GWLINK_ID_JOINTS, out, 2, &n) == GWLINK_BUFFER_TOO_SMALL);
  joints[5] = NAN;
  CHECK(gwlink_encode_joints(joints, 6, 0, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  joints[5] = INFINITY;
  CHECK(gwlink_encode_joints(joints, 6, 0, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  joints[5] = -3.27675f; /* rounds to -32768: the "no joint" marker, not a joint */
  CHECK(gwlink_encode_joints(joints, 6, 0, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  CHECK(n == 99 && out[0].data[0] == 0xAB && out[1].id == 0xABABABABu); /* untouched */
  joints[5] = 1e30f;
  CHECK(gwlink_encode_joints(joints, 6, 0, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_INVALID_ARGUMENT);
  joints[5] = 0.0f;
  CHECK(gwlink_encode_joints(joints, 48, 9, GWLINK_ID_JOINTS, out, 16, &n) == GWLINK_OK);
  CHECK(n == 16 && out[15].data[1] == 0xFF && out[15].data[0] == 9);

  gwlink_arm_pose p = {1, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}};
  gwlink_frame pf;
  gwlink_frame of;
  memset(&pf, 0xCD, sizeof(pf));
  memset(&of, 0xCD, sizeof(of));
  p.orientation[0] = 1.0101f; /* norm just above 1 + 0.01 */
  CHECK(gwlink_encode_arm_pose(&p, GWLINK_ID_ARM_POSE_POSITION, GWLINK_ID_ARM_POSE_ORIENTATION, &pf, &of) ==
        GWLINK_INVALID_ARGUMENT);
  p.orientation[0] = 0.0f; /* zero quaternion */
  CHECK(gwlink_encode_arm_pose(&p, GWLINK_ID_ARM_POSE_POSITION, GWLINK_ID_ARM_POSE_ORIENTATION, &pf, &of) ==
        GWLINK_INVALID_ARGUMENT);
  p.orientation[0] = NAN;
  CHECK(gwlink_encode_arm_pose(&p, GWLINK_ID_ARM_POSE_POSITION, GWLINK_ID_ARM_POSE_ORIENTATION, &pf, &of) ==
        GWLINK_INVALID_ARGUMENT);
  p.orientation[0] = 0.9901f;
  p.position[1] = 3.27675f; /* 32768 counts */
  CHECK(gwlink_encode_arm_pose(&p, GWLINK_ID_ARM_POSE_POSITION, GWLINK_ID_ARM_POSE_ORIENTATION, &pf, &of) ==
        GWLINK_INVALID_ARGUMENT);
  CHECK(pf.data[0] == 0xCD && of.data[0] == 0xCD);
  p.position[1] = -3.27675f; /* -32768 counts: a valid position */
  CHECK(gwlink_encode_arm_pose(&p, GWLINK_ID_ARM_POSE_POSITION, GWLINK_ID_ARM_POSE_ORIENTATION, &pf, &of) ==
        GWLINK_OK);
  CHECK(pf.data[3] == 0x00 && pf.data[4] == 0x80 && pf.data[7] == 0);
  CHECK((of.data[1] | ((of.data[2] & 0x3F) << 8)) == 8191); /* qw normalized to 1 */

  /* Decoders: wrong frame, then a frame whose CRC holds but a field is out of range. */
  gwlink_e2e_receiver rx;
  gwlink_e2e_receiver_init(&rx);
  gwlink_event e;
  memset(&e, 0x5A, sizeof(e));
  gwlink_frame f = {GWLINK_ID_EVENT, 8, false, {0, 0x00, 0, 0, 0, 0, 0, 0}}; /* kind 0 */
  f.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &f);
  CHECK(gwlink_decode_event(&f, GWLINK_ID_EVENT, &rx, &e) == GWLINK_BAD_FIELD);
  f.data[1] = 0x10; /* kind 1 */
  f.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &f);
  CHECK(gwlink_decode_event(&f, GWLINK_ID_STATUS, &rx, &e) == GWLINK_WRONG_FRAME);
  f.len = 7;
  CHECK(gwlink_decode_event(&f, GWLINK_ID_EVENT, &rx, &e) == GWLINK_WRONG_FRAME);
  f.len = 8;
  f.extended = true;
  CHECK(gwlink_decode_event(&f, GWLINK_ID_EVENT, &rx, &e) == GWLINK_WRONG_FRAME);
  CHECK(e.kind == 0x5A && rx.accepted == 0 && rx.crc_errors == 0);
  f.extended = false;
  CHECK(gwlink_decode_event(&f, GWLINK_ID_EVENT, &rx, &e) == GWLINK_OK);
  CHECK(e.kind == 1 && e.counter == 0 && e.lost_before == 0 && rx.accepted == 1);
  /* The same frame on the status id's data id fails the CRC (misrouted). */
  gwlink_status_msg st;
  f.id = GWLINK_ID_STATUS;
  CHECK(gwlink_decode_status(&f, GWLINK_ID_STATUS, &rx, &st) == GWLINK_CRC_MISMATCH);
  gwlink_frame g = {GWLINK_ID_STATUS, 8, false, {0, 0x01, 0, 0, 0x20, 0, 0, 0}}; /* reserved bit 37 */
  g.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_STATUS, &g);
  gwlink_e2e_receiver srx;
  gwlink_e2e_receiver_init(&srx);
  CHECK(gwlink_decode_status(&g, GWLINK_ID_STATUS, &srx, &st) == GWLINK_BAD_FIELD);
  CHECK(gwlink_decode_status(NULL, GWLINK_ID_STATUS, &srx, &st) == GWLINK_INVALID_ARGUMENT);
  /* Counter wrap 14 -> 0 is delta 1; 15 is refused (good CRC or not, state unchanged); a gap
   * across the wrap counts modulo 15; resync accepts any counter. */
  gwlink_e2e_receiver w;
  gwlink_e2e_receiver_init(&w);
  gwlink_frame h = {GWLINK_ID_EVENT, 8, false, {0, 0x1E, 0, 0, 0, 0, 0, 0}};
  h.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &h);
  uint8_t c = 0;
  uint8_t lost = 9;
  CHECK(gwlink_e2e_check(&w, GWLINK_DATA_ID_EVENT, &h, &c, &lost) == GWLINK_OK && c == 14 && lost == 0);
  h.data[1] = 0x1F;
  h.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &h);
  CHECK(gwlink_e2e_check(&w, GWLINK_DATA_ID_EVENT, &h, &c, &lost) == GWLINK_BAD_FIELD);
  CHECK(w.invalid_counter == 1 && w.accepted == 1 && w.last_counter == 14);
  h.data[1] = 0x10;
  h.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &h);
  CHECK(gwlink_e2e_check(&w, GWLINK_DATA_ID_EVENT, &h, &c, &lost) == GWLINK_OK && c == 0 && lost == 0);
  CHECK(gwlink_e2e_check(&w, GWLINK_DATA_ID_EVENT, &h, &c, &lost) == GWLINK_REPEATED_COUNTER);
  h.data[1] = 0x1D; /* 0 -> 13: 12 lost */
  h.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &h);
  CHECK(gwlink_e2e_check(&w, GWLINK_DATA_ID_EVENT, &h, &c, &lost) == GWLINK_OK && c == 13 && lost == 12);
  h.data[1] = 0x12; /* 13 -> 2 across the wrap: delta (2 - 13) mod 15 = 4, 3 lost */
  h.data[0] = gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &h);
  CHECK(gwlink_e2e_check(&w, GWLINK_DATA_ID_EVENT, &h, &c, &lost) == GWLINK_OK && c == 2 && lost == 3);
  gwlink_e2e_resync(&w);
  CHECK(gwlink_e2e_check(&w, GWLINK_DATA_ID_EVENT, &h, &c, &lost) == GWLINK_OK && lost == 0);
  CHECK(w.accepted == 5 && w.repeated == 1 && w.lost_frames == 15);
  /* The CRC is Profile 1's, not SAE-J1850's: hand-worked in e2e_p01_vectors.txt's header. */
  gwlink_frame z = {GWLINK_ID_EVENT, 8, false, {0, 0, 0, 0, 0, 0, 0, 0}};
  CHECK(gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, &z) == 0xBB);
}

/* protocol/golden/e2e_p01_vectors.txt: "<data id hex> <16 hex digits>" per line. */
static int run_p01(const char* path) {
  FILE* in = fopen(path, "r");
  if (in == NULL) {
    fprintf(stderr, "cannot open %s\n", path);
    return 1;
  }
  char line[256];
  int vectors = 0;
  g_line = 0;
  while (fgets(line, sizeof(line), in) != NULL) {
    ++g_line;
    if (line[0] == '#' || line[0] == '\n') continue;
    unsigned id = 0;
    char hex[17] = {0};
    CHECK(sscanf(line, "%4x %16s", &id, hex) == 2 && strlen(hex) == 16);
    gwlink_frame f;
    memset(&f, 0, sizeof(f));
    f.len = 8;
    for (int i = 0; i < 8; ++i) {
      char byte[3] = {hex[2 * i], hex[2 * i + 1], '\0'};
      f.data[i] = (uint8_t)strtoul(byte, NULL, 16);
    }
    const uint8_t crc = gwlink_e2e_crc((uint16_t)id, &f);
    CHECK(crc == f.data[0]);
    if (crc != f.data[0]) fprintf(stderr, "  gwlink_e2e_crc 0x%02X, vector says 0x%02X\n", crc, f.data[0]);
    gwlink_e2e_receiver rx;
    gwlink_e2e_receiver_init(&rx);
    uint8_t counter = 0xFF;
    CHECK(gwlink_e2e_check(&rx, (uint16_t)id, &f, &counter, NULL) == GWLINK_OK && counter == (f.data[1] & 0x0Fu));
    ++vectors;
  }
  fclose(in);
  CHECK(vectors >= 45);
  printf("e2e p01 vectors: %d frames, CRC and check identical\n", vectors);
  return 0;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: %s can_vectors.txt e2e_p01_vectors.txt\n", argv[0]);
    return 2;
  }
  check_errors();
  check_quantization();
  const int rc = run_golden(argv[1]) | run_p01(argv[2]);
  printf("firmware_link_golden: %d checks, %d failures\n", g_checks, g_failures);
  return (rc == 0 && g_failures == 0) ? 0 : 1;
}
