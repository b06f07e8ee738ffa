/* The memory of an STM32F407-class Cortex-M4F (1 MiB flash, 128 KiB SRAM), placed where
   QEMU's mps2-an386 has RAM: SSRAM1 at 0x0000_0000 holds the image, SSRAM2/3 at 0x2000_0000
   the data and stack. The board has 4 MiB of each; the image is held to the smaller chip. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
