/* examples/firmware/trap_rv.c - report an unexpected RISC-V trap and exit. */
#include "fw.h"

void fw_trap_report(uint32_t mcause, uint32_t mepc);
void fw_trap_report(uint32_t mcause, uint32_t mepc)
{
    fw_printf("\nTRAP: mcause %lu at 0x%08lx\n", (unsigned long)mcause, (unsigned long)mepc);
    fw_exit(3);
}
