#!/usr/bin/env bash
# tests/mcu/profile.sh MACHINE ELF
#
# Per-function instruction counts from qemu's execution trace: runs the ELF
# with one instruction per translation block (-singlestep) and every block
# logged (-d exec,nochain), and counts, for each region between a call of
# fw_prof_begin and of fw_prof_end, the instructions executed in each
# function (self counts, by the ELF symbol qemu names; inlined code counts
# in its caller).  The firmware prints "profile N: LABEL, K calls" before
# region N.  A figure for understanding, not a benchmark: the bench uses
# -icount and the guest counter.
set -u
machine=${1:?usage: $0 MACHINE ELF}; elf=${2:?usage: $0 MACHINE ELF}
case $machine in
  virt) q=(qemu-system-riscv32 -M virt -bios none) ;;
  *) q=(qemu-system-arm -M "$machine") ;;
esac
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkfifo "$tmp/trace"
timeout 1200 "${q[@]}" -nographic -monitor none -serial none -semihosting-config enable=on,target=native \
  -singlestep -d exec,nochain -D "$tmp/trace" -kernel "$elf" > "$tmp/out" 2>&1 &
qpid=$!
awk -v out="$tmp/out" '
  $1 == "Trace" {
    s = $NF
    if (s == "fw_prof_begin") { on = 1; seg++; next }
    if (s == "fw_prof_end") { on = 0; next }
    if (on) { if (!((seg, s) in c)) syms[seg] = syms[seg] SUBSEP s; c[seg, s]++; tot[seg]++ }
  }
  END {
    while ((getline l < out) > 0) if (l ~ /^profile [0-9]+:/) { split(l, p, ": "); sub(/^profile /, "", p[1]); lab[p[1]] = p[2] }
    for (g = 1; g <= seg; g++) {
      printf "\n%s: %d instructions\n", (g in lab ? lab[g] : "region " g), tot[g]
      n = 0; delete seen
      m = split(syms[g], a, SUBSEP)
      for (i = 2; i <= m; i++) if (!(a[i] in seen)) { seen[a[i]] = 1; names[++n] = a[i] }
      # sort by count, descending (insertion sort: few names)
      for (i = 2; i <= n; i++) { v = names[i]; j = i - 1
        while (j >= 1 && c[g, names[j]] < c[g, v]) { names[j + 1] = names[j]; j-- } names[j + 1] = v }
      for (i = 1; i <= n; i++) printf "  %-28s %10d  %5.1f%%\n", names[i], c[g, names[i]], 100 * c[g, names[i]] / tot[g]
    }
  }' "$tmp/trace"
wait $qpid
