/* gwlink_size.elf: a minimal bare-metal image (vector table, reset handler, main) that calls
 * every gwlink function once, so `arm-none-eabi-size` of it is what the library costs the
 * firmware in flash (text + data) and RAM (data + bss). Not meant to run on hardware. */
#include "gwlink.h"

extern uint32_t _estack;
void gw_reset_handler(void);

/* The first two entries of the vector table: initial stack pointer, reset handler. */
struct vector_table {
  const uint32_t* initial_sp;
  void (*reset)(void);
};
__attribute__((section(".vectors"), used)) static const struct vector_table vectors = {&_estack, gw_reset_handler};

/* Inputs the compiler cannot see through, results it must keep. */
volatile float g_in[8] = {0.1f, -0.2f, 0.3f, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
volatile uint32_t g_sink;
static gwlink_frame g_frames[GWLINK_MAX_JOINT_FRAMES];
static gwlink_e2e_receiver g_event_rx;
static gwlink_e2e_receiver g_status_rx;

int main(void);

int main(void) {
  float joints[GWLINK_MAX_JOINTS];
  for (unsigned i = 0; i < GWLINK_MAX_JOINTS; ++i) joints[i] = g_in[i % 3u];
  size_t n = 0;
  uint32_t acc = (uint32_t)gwlink_encode_joints(joints, GWLINK_MAX_JOINTS, 1, GWLINK_ID_JOINTS, g_frames,
                                                GWLINK_MAX_JOINT_FRAMES, &n);
  gwlink_arm_pose pose = {7, {g_in[0], g_in[1], g_in[2]}, {g_in[3], g_in[4], g_in[5], g_in[6]}};
  acc += (uint32_t)gwlink_encode_arm_pose(&pose, GWLINK_ID_ARM_POSE_POSITION, GWLINK_ID_ARM_POSE_ORIENTATION,
                                          &g_frames[0], &g_frames[1]);
  gwlink_e2e_receiver_init(&g_event_rx);
  gwlink_e2e_receiver_init(&g_status_rx);
  gwlink_event ev;
  gwlink_status_msg st;
  g_frames[2].id = GWLINK_ID_EVENT;
  g_frames[3].id = GWLINK_ID_STATUS;
  acc += (uint32_t)gwlink_decode_event(&g_frames[2], GWLINK_ID_EVENT, &g_event_rx, &ev);
  acc += (uint32_t)gwlink_decode_status(&g_frames[3], GWLINK_ID_STATUS, &g_status_rx, &st);
  acc += gwlink_crc8_sae_j1850(g_frames[0].data, 8);
  acc += (uint32_t)gwlink_e2e_check(&g_event_rx, GWLINK_DATA_ID_EVENT, &g_frames[2], NULL, NULL);
  gwlink_e2e_resync(&g_event_rx);
  acc += (uint8_t)gwlink_status_name(GWLINK_OK)[0];
  g_sink = acc + (uint32_t)n;
  return 0;
}

void gw_reset_handler(void) {
  extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss;
  /* CPACR: full access to CP10/CP11 (the FPU) before any float instruction. */
  *(volatile uint32_t*)0xE000ED88u |= 0xFu << 20;
  const uint32_t* src = &_sidata;
  for (uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  (void)main();
  for (;;) {
  }
}
