/*
 * STM32F405xG: 1 MiB flash at 0x08000000, 128 KiB SRAM1/2 at 0x20000000
 * and 64 KiB CCM RAM at 0x10000000 (core-coupled: CPU only, no DMA). The
 * loop's state (.data/.bss) goes to SRAM, the main stack to CCM, so that a
 * stack overflow faults at the bottom of CCM instead of corrupting data.
 * The image gets flash sectors 0-3 (64 KiB); sector 4 holds the boot session
 * counter (board.c, adse_hal_boot_session), sectors 5-11 are free.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 64K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
    CCM   (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}
REGION_ALIAS("STACK_REGION", CCM);
STACK_SIZE = 4K;
INCLUDE cm4.ld.inc
