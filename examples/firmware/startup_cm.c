/*
 * examples/firmware/startup_cm.c - Cortex-M reset and vector table.
 *
 * Copies .data, clears .bss, enables the FPU on hard-float builds (CPACR
 * CP10/CP11 full access, before any floating-point instruction), runs
 * main() and exits qemu with its return value.  A fault prints the
 * exception number and exits with status 3.
 */
#include "fw.h"

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
int main(void);

void Reset_Handler(void) __attribute__((naked, noreturn));
void Default_Handler(void);
void SysTick_Handler(void);
void fw_reset_c(void) __attribute__((noreturn, used));

typedef void (*fw_vector)(void);

__attribute__((section(".isr_vector"), used))
const fw_vector fw_vectors[16] = {
    (fw_vector)(uintptr_t)_estack,
    Reset_Handler,
    Default_Handler,    /* NMI */
    Default_Handler,    /* HardFault */
    Default_Handler,    /* MemManage */
    Default_Handler,    /* BusFault */
    Default_Handler,    /* UsageFault */
    0, 0, 0, 0,
    Default_Handler,    /* SVCall */
    Default_Handler,    /* DebugMonitor */
    0,
    Default_Handler,    /* PendSV */
    SysTick_Handler,
};

void Reset_Handler(void)
{
#if defined(__ARM_FP)
    __asm__ volatile("ldr r0, =0xE000ED88\n\t"
                     "ldr r1, [r0]\n\t"
                     "ldr r2, =0x00F00000\n\t"
                     "orrs r1, r2\n\t"
                     "str r1, [r0]\n\t"
                     "dsb\n\t"
                     "isb");
#endif
    __asm__ volatile("ldr r0, =_estack\n\t"
                     "mov sp, r0\n\t"
                     "b fw_reset_c\n\t"
                     ".ltorg");
}

void fw_reset_c(void)
{
    uint32_t *s = _sidata, *d = _sdata;
    while (d < _edata)
        *d++ = *s++;
    for (d = _sbss; d < _ebss;)
        *d++ = 0;
    fw_exit(main());
}

void Default_Handler(void)
{
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    fw_printf("\nFAULT: exception %u\n", (unsigned)(ipsr & 0x1ffu));
    fw_exit(3);
}

/* Programs that do not count instructions get a harmless SysTick handler. */
__attribute__((weak)) void SysTick_Handler(void)
{
}
