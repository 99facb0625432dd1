#!/usr/bin/env bash
# tests/mcu/qemu.sh [--icount SHIFT] [--log FILE] [--timeout S] MACHINE ELF
#
# Run one firmware ELF under qemu and leave with its semihosting exit status
# (124 on timeout).  MACHINE: microbit | mps2-an385 | mps2-an386 | virt.
# --icount makes instruction counts exact and repeatable (guest-side SysTick
# or minstret, see examples/firmware/count.c); --log keeps the console output.
set -u
shift_n=""; log=""; tmo=120
while [ $# -gt 2 ]; do
  case $1 in
    --icount) shift_n=$2; shift 2 ;;
    --log) log=$2; shift 2 ;;
    --timeout) tmo=$2; shift 2 ;;
    *) echo "qemu.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ $# -eq 2 ] || { echo "usage: $0 [--icount N] [--log FILE] [--timeout S] MACHINE ELF" >&2; exit 2; }
machine=$1; elf=$2
[ -f "$elf" ] || { echo "qemu.sh: no such ELF: $elf" >&2; exit 2; }
case $machine in
  microbit|mps2-an385|mps2-an386) q=(qemu-system-arm -M "$machine") ;;
  virt) q=(qemu-system-riscv32 -M virt -bios none) ;;
  *) echo "qemu.sh: unknown machine $machine" >&2; exit 2 ;;
esac
q+=(-nographic -monitor none -serial none -semihosting-config enable=on,target=native)
[ -n "$shift_n" ] && q+=(-icount "shift=$shift_n")
q+=(-kernel "$elf")
if [ -n "$log" ]; then
  mkdir -p "$(dirname "$log")"
  timeout "$tmo" "${q[@]}" < /dev/null 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
else
  timeout "$tmo" "${q[@]}" < /dev/null 2>&1
  rc=$?
fi
[ "$rc" -eq 124 ] && echo "qemu.sh: timeout after ${tmo}s: $elf on $machine"
exit "$rc"
