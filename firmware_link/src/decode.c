#include "gwlink_internal.h"

static bool is_frame(const gwlink_frame* f, uint32_t id) { return !f->extended && f->id == id && f->len == 8; }

gwlink_status gwlink_decode_event(const gwlink_frame* frame, uint32_t id, gwlink_e2e_receiver* rx,
                                  gwlink_event* out) {
  if (frame == NULL || rx == NULL || out == NULL) return GWLINK_INVALID_ARGUMENT;
  if (!is_frame(frame, id)) return GWLINK_WRONG_FRAME;
  const uint64_t w = gwlink_load_le64(frame);
  const uint32_t kind = gwlink_get_bits(w, 12, 4);
  const uint32_t d = gwlink_get_bits(w, 16, 12);
  const uint32_t io = gwlink_get_bits(w, 28, 12);
  /* Ranges are judged only when the CRC holds: a corrupted frame reports its CRC. */
  if (frame->data[0] == gwlink_e2e_crc(GWLINK_DATA_ID_EVENT, frame)) {
    if (kind < 1 || kind > 5 || d > 4000u || io > 4000u) return GWLINK_BAD_FIELD;
  }
  uint8_t counter = 0;
  uint8_t lost = 0;
  const gwlink_status s = gwlink_e2e_check(rx, GWLINK_DATA_ID_EVENT, frame, &counter, &lost);
  if (s != GWLINK_OK) return s;
  out->kind = (uint8_t)kind;
  /* One IEEE division: the correctly rounded float of counts / 4000, as the host's
   * float(counts * 0.00025) is. */
  out->deformation_level = (float)d / 4000.0f;
  out->intersection_level = (float)io / 4000.0f;
  out->frame_index = gwlink_get_bits(w, 40, 24);
  out->counter = counter;
  out->lost_before = lost;
  return GWLINK_OK;
}

gwlink_status gwlink_decode_status(const gwlink_frame* frame, uint32_t id, gwlink_e2e_receiver* rx,
                                   gwlink_status_msg* out) {
  if (frame == NULL || rx == NULL || out == NULL) return GWLINK_INVALID_ARGUMENT;
  if (!is_frame(frame, id)) return GWLINK_WRONG_FRAME;
  const uint64_t w = gwlink_load_le64(frame);
  const uint32_t state = gwlink_get_bits(w, 12, 4);
  const uint32_t errors = gwlink_get_bits(w, 32, 8);
  if (frame->data[0] == gwlink_e2e_crc(GWLINK_DATA_ID_STATUS, frame)) {
    if (state > 4u || (errors & ~0x1Fu) != 0u) return GWLINK_BAD_FIELD;
  }
  uint8_t counter = 0;
  uint8_t lost = 0;
  const gwlink_status s = gwlink_e2e_check(rx, GWLINK_DATA_ID_STATUS, frame, &counter, &lost);
  if (s != GWLINK_OK) return s;
  out->state = (uint8_t)state;
  out->fps = (float)gwlink_get_bits(w, 16, 16) / 100.0f;
  out->errors = (uint8_t)errors;
  out->uptime_s = gwlink_get_bits(w, 40, 24);
  out->counter = counter;
  out->lost_before = lost;
  return GWLINK_OK;
}
