/* QEMU mps2-an386 (AN386, Cortex-M4F): 4 MiB SSRAM1 at 0x0 holds the
   code (the "flash"), 4 MiB SSRAM2/3 at 0x20000000 the data. A real
   180 MHz Cortex-M4F (e.g. 2 MiB flash, 256 KiB SRAM) would need the
   reported .text + .rodata in flash and .data + .bss + stack in RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
