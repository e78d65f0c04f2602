#include "gwlink_internal.h"

/* AUTOSAR E2E Profile 1: the counter runs 0..14, deltas are taken modulo 15. */
#define GWLINK_COUNTER_MODULO 15u
#define GWLINK_COUNTER_MAX 14u

static uint8_t crc8_update(uint8_t crc, uint8_t byte) {
  unsigned int c = (unsigned int)crc ^ (unsigned int)byte;
  for (int b = 0; b < 8; ++b) c = ((c & 0x80u) != 0u) ? (((c << 1) ^ 0x1Du) & 0xFFu) : ((c << 1) & 0xFFu);
  return (uint8_t)c;
}

uint8_t gwlink_crc8_sae_j1850(const uint8_t* bytes, size_t n) {
  uint8_t crc = 0xFFu;
  for (size_t i = 0; i < n; ++i) crc = crc8_update(crc, bytes[i]);
  return (uint8_t)(crc ^ 0xFFu);
}

/* Profile 1 chains Crc_CalculateCRC8(..., IsFirstCall = FALSE) from start 0xFF and XORs the
 * result with 0xFF; each call's XOR with 0xFF on entry and exit cancels the previous one, so
 * the shift register simply starts at 0x00 and is never XORed. */
uint8_t gwlink_e2e_crc(uint16_t data_id, const gwlink_frame* frame) {
  uint8_t crc = 0x00u;
  crc = crc8_update(crc, (uint8_t)(data_id & 0xFFu));
  crc = crc8_update(crc, (uint8_t)(data_id >> 8));
  for (int i = 1; i < 8; ++i) crc = crc8_update(crc, frame->data[i]);
  return crc;
}

void gwlink_e2e_receiver_init(gwlink_e2e_receiver* rx) {
  if (rx == NULL) return;
  rx->accepted = 0;
  rx->crc_errors = 0;
  rx->repeated = 0;
  rx->invalid_counter = 0;
  rx->counter_jumps = 0;
  rx->lost_frames = 0;
  rx->last_counter = 0;
  rx->synced = false;
}

void gwlink_e2e_resync(gwlink_e2e_receiver* rx) {
  if (rx != NULL) rx->synced = false;
}

gwlink_status gwlink_e2e_check(gwlink_e2e_receiver* rx, uint16_t data_id, const gwlink_frame* frame,
                               uint8_t* counter, uint8_t* lost_before) {
  if (rx == NULL || frame == NULL) return GWLINK_INVALID_ARGUMENT;
  if (frame->data[0] != gwlink_e2e_crc(data_id, frame)) {
    ++rx->crc_errors;
    return GWLINK_CRC_MISMATCH;
  }
  const uint8_t c = (uint8_t)(frame->data[1] & 0x0Fu);
  if (c > GWLINK_COUNTER_MAX) {
    ++rx->invalid_counter;
    return GWLINK_BAD_FIELD;
  }
  uint8_t lost = 0;
  if (rx->synced) {
    const uint8_t delta = (uint8_t)((c + GWLINK_COUNTER_MODULO - rx->last_counter) % GWLINK_COUNTER_MODULO);
    if (delta == 0) {
      ++rx->repeated;
      return GWLINK_REPEATED_COUNTER;
    }
    lost = (uint8_t)(delta - 1u);
  }
  if (lost > 0) {
    ++rx->counter_jumps;
    rx->lost_frames += lost;
  }
  ++rx->accepted;
  rx->last_counter = c;
  rx->synced = true;
  if (counter != NULL) *counter = c;
  if (lost_before != NULL) *lost_before = lost;
  return GWLINK_OK;
}

const char* gwlink_status_name(gwlink_status s) {
  switch (s) {
    case GWLINK_OK: return "ok";
    case GWLINK_INVALID_ARGUMENT: return "invalid argument";
    case GWLINK_BUFFER_TOO_SMALL: return "buffer too small";
    case GWLINK_WRONG_FRAME: return "wrong frame";
    case GWLINK_BAD_FIELD: return "bad field";
    case GWLINK_CRC_MISMATCH: return "crc mismatch";
    case GWLINK_REPEATED_COUNTER: return "repeated counter";
  }
  return "unknown";
}
