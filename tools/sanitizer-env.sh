#!/usr/bin/env bash
# tools/sanitizer-env.sh - make the host fit for ASan/UBSan/libFuzzer runs.
#
# The sanitizer runtimes of gcc 12 and clang 14 map their shadow memory at
# fixed addresses; with vm.mmap_rnd_bits above 28 (the default of newer
# kernels is 32) a randomised mapping can land on the shadow, and the
# program loops forever printing "AddressSanitizer:DEADLYSIGNAL".
# This script reads /proc/sys/vm/mmap_rnd_bits; when it is above 28 it
# lowers it to 28 if run as root (sysctl -w, or a write to /proc), and
# otherwise prints what to do and exits 1.  Exit 0: fit to run.
#
#   tools/sanitizer-env.sh        check (and fix when root)
#   tools/sanitizer-env.sh -q     the same, silent when nothing needs doing
set -u
quiet=0
[ "${1:-}" = "-q" ] && quiet=1
f=/proc/sys/vm/mmap_rnd_bits
if [ ! -r "$f" ]; then
  # Not Linux, or /proc is hidden: nothing we can check.
  [ $quiet -eq 1 ] || echo "sanitizer-env: $f not readable; not checked"
  exit 0
fi
bits=$(cat "$f")
if [ "$bits" -le 28 ]; then
  [ $quiet -eq 1 ] || echo "sanitizer-env: vm.mmap_rnd_bits = $bits (fine for ASan)"
  exit 0
fi
if [ "$(id -u)" -eq 0 ]; then
  if command -v sysctl >/dev/null 2>&1 && sysctl -q -w vm.mmap_rnd_bits=28 >/dev/null 2>&1; then :
  else echo 28 > "$f" 2>/dev/null; fi
  now=$(cat "$f")
  if [ "$now" -le 28 ]; then
    echo "sanitizer-env: lowered vm.mmap_rnd_bits from $bits to $now (sanitizer runtimes of gcc 12 / clang 14 loop on DEADLYSIGNAL above 28)"
    exit 0
  fi
  echo "sanitizer-env: vm.mmap_rnd_bits is $bits and could not be lowered (read-only /proc/sys in a container?)." >&2
else
  echo "sanitizer-env: vm.mmap_rnd_bits is $bits (above 28): the ASan runtimes of gcc 12 / clang 14 can hang printing DEADLYSIGNAL." >&2
fi
echo "sanitizer-env: fix it with:  sudo sysctl -w vm.mmap_rnd_bits=28" >&2
echo "sanitizer-env: (persist: echo vm.mmap_rnd_bits=28 | sudo tee /etc/sysctl.d/90-asan.conf), or run under 'setarch \$(uname -m) -R'." >&2
exit 1
