#!/usr/bin/env bash
# tests/mcu/linked_size.sh MAP ELF SIZE-TOOL
#
# What the library costs inside a linked firmware: the input sections that
# came from libqlight.a (after --gc-sections dropped what the program does
# not call), from the linker map, plus the ELF's RAM (.data + .bss).
set -u
map=$1; elf=$2; sz=$3
awk '
  function hex(s,    i, c, v) { v = 0; s = tolower(substr(s, 3))
    for (i = 1; i <= length(s); i++) { c = index("0123456789abcdef", substr(s, i, 1)) - 1; v = v * 16 + c }
    return v }
  /^Linker script and memory map/ { live = 1; next }
  !live { next }
  # a section line: " .text.name  0xADDR  0xSIZE  file" (possibly wrapped after the name)
  /^ \.[a-z]/ && NF == 1 { pend = $1; next }
  {
    if (pend != "" && $1 ~ /^0x/ && NF >= 3) { name = pend; addr = $1; size = $2; file = $3 }
    else if ($1 ~ /^\.[a-z]/ && $2 ~ /^0x/ && NF >= 4) { name = $1; size = $3; file = $4 }
    else { pend = ""; next }
    pend = ""
    if (file !~ /libqlight\.a/) next
    n = hex(size)
    if (name ~ /^\.text/) t += n; else if (name ~ /^\.s?rodata/) r += n
    else if (name ~ /^\.s?data/) d += n; else if (name ~ /^\.s?bss/) b += n
  }
  END { printf "   library as linked: .text %d  .rodata %d  .data %d  .bss %d  (flash %d bytes = %.1f KB)\n", t, r, d, b, t + r + d, (t + r + d) / 1024 }' "$map"
"$sz" -A "$elf" | awk '$1 ~ /^\.s?(data|bss)$/ { ram += $2 } END { printf "   whole firmware RAM (.data + .bss): %d bytes\n", ram }'
