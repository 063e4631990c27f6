/*
 * The stm32f405 replay image (replay_main.c): the chip's flash and SRAM as in
 * link.ld, but the stack at the top of SRAM, because QEMU 7.2's STM32F405
 * does not map the CCM RAM at 0x10000000. Same 4 KiB stack as the flight image.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
REGION_ALIAS("STACK_REGION", RAM);
STACK_SIZE = 4K;
INCLUDE cm4.ld.inc
