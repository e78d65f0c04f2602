/* The Arm MPS2 AN386 FPGA image (Cortex-M4) as qemu-system-arm -M mps2-an386 models it: 4 MiB
 * ZBT SSRAM1 at 0x00000000 (code, vector table at 0), 4 MiB SSRAM2/3 at 0x20000000 (data). For
 * the semihosted golden test (newlib + librdimon, --specs=rdimon.specs). qemu loads every ELF
 * segment where it is linked, and rdimon's start-up code (_start) zeroes .bss but does not
 * copy .data: so .data is linked and loaded in RAM directly (no separate load address). */
MEMORY
{
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(gw_qemu_reset)
SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > CODE
  .text : {
    *(.text*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    __fini_array_start = .;
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    __fini_array_end = .;
    KEEP(*(.eh_frame*))
  } > CODE
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  __exidx_start = .;
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE
  __exidx_end = .;
  .data : { . = ALIGN(4); *(.data*) . = ALIGN(4); } > RAM
  .bss (NOLOAD) : {
    . = ALIGN(4);
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM
  /* The heap (newlib's sbrk) starts here; semihosting SYS_HEAPINFO may move heap and stack. */
  end = .;
  __end__ = .;
  __stack = ORIGIN(RAM) + LENGTH(RAM);
  __heap_limit = __stack - 64K;
}
