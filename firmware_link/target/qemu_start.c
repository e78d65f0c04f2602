/* Start-up of the semihosted test images on qemu-system-arm -M mps2-an386 (Cortex-M4F): the
 * vector table, a reset handler that enables the FPU (the code is built -mfloat-abi=hard, and
 * the first VFP instruction faults while CP10/CP11 are off) and then enters newlib/rdimon's
 * _start (stack, .bss, semihosting handles, argv from qemu's -append, main, exit), and a fault
 * handler that reports the fault and exits with status 134, so a crash fails the test at once
 * instead of hanging qemu. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t __stack;
void gw_qemu_reset(void);
void gw_qemu_fault(void);
void _start(void);

__attribute__((naked, noreturn)) void gw_qemu_reset(void) {
  __asm volatile(
      "ldr r0, =0xE000ED88\n" /* CPACR */
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n" /* CP10, CP11: full access */
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b _start\n");
}

void gw_qemu_fault(void) {
  volatile uint32_t* const cfsr = (volatile uint32_t*)0xE000ED28u;
  volatile uint32_t* const hfsr = (volatile uint32_t*)0xE000ED2Cu;
  fprintf(stderr, "cortex-m fault: CFSR=%08lx HFSR=%08lx\n", (unsigned long)*cfsr, (unsigned long)*hfsr);
  _Exit(134);
}

/* Initial SP, then reset, NMI, HardFault, MemManage, BusFault, UsageFault. */
struct gw_qemu_vector_table {
  const uint32_t* initial_sp;
  void (*handlers[6])(void);
};
__attribute__((section(".vectors"), used)) static const struct gw_qemu_vector_table gw_qemu_vectors = {
    &__stack, {gw_qemu_reset, gw_qemu_fault, gw_qemu_fault, gw_qemu_fault, gw_qemu_fault, gw_qemu_fault}};
