#!/usr/bin/env bash
# tools/deps.sh GROUP... - install the Debian 12 packages a part of the build needs.
#
# Idempotent: packages already installed are left alone and nothing runs apt
# when all are present.  Uses sudo when not root.  Prints what it installs.
# Groups:
#   host    compilers and tools for the host library, tests and demo
#   test    what `make test` needs beyond host (cross compilers, netpbm, ...)
#   bench   libfixmath-dev (the Q16.16 peer measured by `make bench`)
#   mcu     qemu for the firmware tests and benchmarks
#   gpiod   libgpiod v1 development files (Linux panel port)
#   vm      what the real-kernel VM test needs (qemu-system-x86, busybox, ...)
#   fuzz    libFuzzer and sanitizer runtimes
set -euo pipefail

declare -A GROUP=(
  [host]="gcc make"
  [test]="gcc make clang libclang-rt-14-dev binutils gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-riscv64-unknown-elf netpbm pkg-config"
  [bench]="libfixmath-dev"
  [mcu]="qemu-system-arm qemu-system-misc gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf"
  [gpiod]="libgpiod-dev pkg-config"
  [vm]="qemu-system-x86 busybox-static cpio kmod xz-utils dpkg-dev linux-source-6.1 linux-headers-amd64 bc flex bison libelf-dev libssl-dev"
  [fuzz]="clang libclang-rt-14-dev valgrind"
)

if [ $# -eq 0 ]; then
  echo "usage: $0 GROUP... (groups: ${!GROUP[*]})" >&2
  exit 2
fi

want=()
for g in "$@"; do
  if [ -z "${GROUP[$g]+x}" ]; then
    echo "deps.sh: unknown group '$g' (groups: ${!GROUP[*]})" >&2
    exit 2
  fi
  for p in ${GROUP[$g]}; do want+=("$p"); done
done

missing=()
for p in $(printf '%s\n' "${want[@]}" | sort -u); do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "deps.sh: need root or sudo to install: ${missing[*]}" >&2; exit 1
  fi
fi

echo "deps.sh: installing ${missing[*]} (for: $*)"
export DEBIAN_FRONTEND=noninteractive
# One update per run; a stale or empty package list makes installs fail.
$SUDO apt-get update -qq >/dev/null || { echo "deps.sh: apt-get update failed" >&2; exit 1; }
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/qlight-deps.$$.log 2>&1; then
  echo "deps.sh: apt-get install failed for: ${missing[*]}; log:" >&2
  tail -n 30 /tmp/qlight-deps.$$.log >&2
  rm -f /tmp/qlight-deps.$$.log
  exit 1
fi
rm -f /tmp/qlight-deps.$$.log
echo "deps.sh: installed ${missing[*]}"
