/*
 * QEMU mps2-an386 (Cortex-M4F, AN386 FPGA image): 4 MiB SSRAM1 at 0 holds
 * the code (QEMU loads the ELF there), 4 MiB SSRAM2/3 at 0x20000000 the data.
 * Only a fraction is used; the figures of `make firmware-report` come from
 * the map, not from these sizes.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
REGION_ALIAS("STACK_REGION", RAM);
STACK_SIZE = 16K;
INCLUDE cm4.ld.inc
