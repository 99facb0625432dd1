/*
 * examples/firmware/count.c - guest-side instruction counting under -icount.
 *
 * RISC-V: minstret/minstreth; qemu counts retired instructions exactly
 * when run with -icount.  Cortex-M: SysTick clocked by the core
 * (CLKSOURCE = 1), 24 bits, its wraps counted by the SysTick exception.
 * Under -icount shift=S each instruction advances virtual time by 2^S ns
 * and SysTick ticks every FW_TICK_PS picoseconds, so
 *     instructions = ticks * FW_TICK_PS / (1000 * 2^S).
 * The wrap handler costs a few instructions every 2^24 ticks (well under
 * one per million) and is part of the counts.
 */
#include "fw.h"

#if defined(__arm__)
#ifndef FW_TICK_PS
#error "FW_TICK_PS (SysTick period in ps) must be given by the build"
#endif
#ifndef FW_ICOUNT_SHIFT
#define FW_ICOUNT_SHIFT 6
#endif

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)
#define ICSR_PENDSTSET (1u << 26)

static volatile uint32_t wraps;

void SysTick_Handler(void);
void SysTick_Handler(void)
{
    wraps++;
}

void fw_count_init(void)
{
    SYST_CSR = 0;
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;               /* any write clears it; reload on the next tick */
    wraps = 0;
    SYST_CSR = 7;               /* enable, exception on wrap, core clock */
}

uint64_t fw_count(void)
{
    uint32_t w0, w1, v, pend;
    do {
        w0 = wraps;
        v = SYST_CVR;
        pend = SCB_ICSR & ICSR_PENDSTSET;
        w1 = wraps;
    } while (w0 != w1);
    /* A wrap that happened but whose exception is not taken yet: CVR has
     * already reloaded near the top. */
    if (pend && v > 0x00800000u)
        w0++;
    return ((uint64_t)w0 << 24) + (0x00FFFFFFu - v);
}

uint64_t fw_count_insns(uint64_t delta)
{
    /* delta * ps_per_tick / ps_per_insn, rounded; no overflow below 2^40 ticks */
    const uint64_t ps_insn = 1000u << FW_ICOUNT_SHIFT;
    return (delta * (uint64_t)FW_TICK_PS + ps_insn / 2) / ps_insn;
}

/* Two instructions per iteration: subs + bne (the last bne not taken). */
static uint64_t known_loop(uint32_t n)
{
    uint64_t t0 = fw_count(), t1;
    __asm__ volatile(".syntax unified\n1: subs %0, %0, #1\n\tbne 1b\n\t.syntax divided" : "+l"(n) : : "cc");
    t1 = fw_count();
    return t1 - t0;
}
#elif defined(__riscv)
void fw_count_init(void)
{
}

uint64_t fw_count(void)
{
    uint32_t hi, lo, hi2;
    do {
        __asm__ volatile("csrr %0, minstreth" : "=r"(hi));
        __asm__ volatile("csrr %0, minstret" : "=r"(lo));
        __asm__ volatile("csrr %0, minstreth" : "=r"(hi2));
    } while (hi != hi2);
    return ((uint64_t)hi << 32) | lo;
}

uint64_t fw_count_insns(uint64_t delta)
{
    return delta;
}

/* Two instructions per iteration: addi + bnez. */
static uint64_t known_loop(uint32_t n)
{
    uint64_t t0 = fw_count(), t1;
    __asm__ volatile("1: addi %0, %0, -1\n\tbnez %0, 1b" : "+r"(n));
    t1 = fw_count();
    return t1 - t0;
}
#endif

int fw_count_check(void)
{
    /* The difference of two loop lengths cancels the reading overhead. */
    uint64_t a = fw_count_insns(known_loop(1000));
    uint64_t b = fw_count_insns(known_loop(201000));
    uint64_t d = b - a, want = 400000;
    if (d + 2 < want || d > want + 2) {
        fw_printf("fw_count_check: a loop of %lu instructions counted as %lu "
                  "(is qemu running with -icount shift=%d?)\n",
                  (unsigned long)want, (unsigned long)d,
#if defined(__arm__)
                  FW_ICOUNT_SHIFT
#else
                  0
#endif
        );
        return 1;
    }
    return 0;
}
