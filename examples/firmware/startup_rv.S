/*
 * examples/firmware/startup_rv.S - RV32 M-mode reset for qemu virt -bios none.
 *
 * Sets the stack and global pointer, installs a trap handler (any trap
 * prints mcause and exits with status 3), copies .data (a no-op when it
 * runs in place, as on virt), clears .bss, calls main and exits qemu.
 */
    .section .text.init, "ax"
    .globl _start
_start:
    .option push
    .option norelax
    la   gp, __global_pointer$
    .option pop
    la   sp, _estack
    la   t0, fw_trap
    csrw mtvec, t0
    la   t0, _sidata
    la   t1, _sdata
    la   t2, _edata
1:  bgeu t1, t2, 2f
    lw   t3, 0(t0)
    sw   t3, 0(t1)
    addi t0, t0, 4
    addi t1, t1, 4
    j    1b
2:  la   t0, _sbss
    la   t1, _ebss
3:  bgeu t0, t1, 4f
    sw   zero, 0(t0)
    addi t0, t0, 4
    j    3b
4:  call main
    call fw_exit
5:  j    5b

    .align 4
fw_trap:
    la   sp, _estack
    csrr a0, mcause
    csrr a1, mepc
    call fw_trap_report
6:  j    6b
