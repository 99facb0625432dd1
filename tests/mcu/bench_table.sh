#!/usr/bin/env bash
# tests/mcu/bench_table.sh LOGDIR
#
# Turn the "@ KEY VALUE" lines of the bench firmware (examples/firmware/
# bench.c; VALUE in tenths of an instruction) into one table per machine.
# LOGDIR holds bench-MACHINE-OPT.txt for OPT in O2 and Os.  Figures only:
# nothing here passes or fails except a missing or incomplete log.
set -u
dir=${1:?usage: $0 LOGDIR}
status=0
for m in microbit mps2-an385 mps2-an386 virt; do
  o2=$dir/bench-$m-O2.txt; os=$dir/bench-$m-Os.txt
  [ -f "$o2" ] || continue
  if ! grep -q '^@ end' "$o2" || ! grep -q '^@ end' "$os" 2>/dev/null; then
    echo "bench_table: incomplete log for $m"; status=1; continue
  fi
  awk -v m="$m" '
    FNR == 1 { f++ }
    $1 == "@" && f == 1 { a[$2] = $3 }
    $1 == "@" && f == 2 { b[$2] = $3 }
    function t(v) { return sprintf("%.1f", v / 10) }
    function r(x, y) { return y > 0 ? sprintf("%.1fx", x / y) : "-" }
    function mi(v) { return sprintf("%.2f M", v / 1e7) }
    function fps(v, hz) { return v > 0 ? sprintf("%.1f", hz / (v / 10)) : "-" }
    END {
      core["microbit"] = "cortex-m0plus code (armv6-m) on qemu microbit (Cortex-M0, 16 KB RAM)"
      core["mps2-an385"] = "cortex-m0plus code (armv6-m) on qemu mps2-an385 (4 MB RAM)"
      core["mps2-an386"] = "cortex-m4 hard-float ABI on qemu mps2-an386 (float in hardware, double soft)"
      core["virt"] = "rv32imac on qemu virt (float and double soft)"
      printf "\n== %s\n", core[m]
      printf "   instructions, library at -O2 (-Os beside), float/double: the same equation in plain C at -O2\n"
      n = split("1p_phong:1 point light, Phong|1p_blinn:1 point light, Blinn|2l_phong:2 lights, Phong|2l_blinn:2 lights, Blinn", rows, "|")
      printf "   %-26s %10s %10s %10s %10s %12s %12s\n", "ql_shade per call", "fixed -O2", "fixed -Os", "float", "double", "float/fixed", "double/fixed"
      for (i = 1; i <= n; i++) {
        split(rows[i], kv, ":"); k = "shade." kv[1]
        printf "   %-26s %10s %10s %10s %10s %12s %12s\n", kv[2], t(a[k ".fixed"]), t(b[k ".fixed"]),
          t(a[k ".float"]), t(a[k ".double"]), r(a[k ".float"], a[k ".fixed"]), r(a[k ".double"], a[k ".fixed"])
      }
      if ("shade.1p_phong_att.fixed" in a)
        printf "   %-26s %10s %10s\n", "1 point light, attenuated", t(a["shade.1p_phong_att.fixed"]), t(b["shade.1p_phong_att.fixed"])
      nq = split("fast.1p_phong:1 point light, Phong|fast.1p_blinn:1 point light, Blinn|fast.2l_phong:2 lights, Phong", qrows, "|")
      hdr = 0
      for (i = 1; i <= nq; i++) {
        split(qrows[i], kv, ":")
        if (!(kv[1] in a)) continue
        if (!hdr) { printf "   %-26s %10s %10s\n", "ql_shade_fast per call", "-O2", "-Os"; hdr = 1 }
        printf "   %-26s %10s %10s\n", kv[2], t(a[kv[1]]), t(b[kv[1]])
      }
      hdr = 0
      for (k in a) if (k ~ /^fn\./) { names[k] = 1 }
      nf = split("fn.mul fn.div fn.sqrt fn.rsqrt fn.dot fn.normalize fn.spec_pow fn.normalize30 fn.dot30 fn.pow30", fns, " ")
      for (i = 1; i <= nf; i++) if (fns[i] in a) {
        if (!hdr) { printf "   %-26s %10s %10s\n", "per call (building blocks)", "-O2", "-Os"; hdr = 1 }
        printf "   %-26s %10s %10s\n", substr(fns[i], 4), t(a[fns[i]]), t(b[fns[i]])
      }
      if ("span.flat" in a) {
        printf "   %-26s %10s %10s\n", "per pixel (span)", "-O2", "-Os"
        split("flat gouraud phong phong_prep phong_prep_m phong_prep_l", sp, " ")
        split("flat|gouraud|phong (ql_shade)|phong prepared|  V, L interpolated units|  N, V, L interpolated units", spn, "|")
        for (i = 1; i <= 6; i++) if (("span." sp[i]) in a) printf "   %-26s %10s %10s\n", spn[i], t(a["span." sp[i]]), t(b["span." sp[i]])
      }
      if ("vertex.gouraud" in a) {
        printf "   %-26s %10s %10s\n", "per vertex (transform+light)", "-O2", "-Os"
        printf "   %-26s %10s %10s\n", "transform + project", t(a["vertex.transform"]), t(b["vertex.transform"])
        printf "   %-26s %10s %10s\n", "transform + light (Gouraud)", t(a["vertex.gouraud"]), t(b["vertex.gouraud"])
        if ("vertex.gouraud_prep" in a)
          printf "   %-26s %10s %10s\n", "  the same, params.prep", t(a["vertex.gouraud_prep"]), t(b["vertex.gouraud_prep"])
      }
      hdr = 0
      split("sphere teapot", sc, " "); split("flat gouraud gouraud_prep phong phong_prep", sh, " ")
      for (i = 1; i <= 2; i++) for (j = 1; j <= 5; j++) {
        k = "frame." sc[i] "." sh[j]
        if (!(k in a)) continue
        if (!hdr) { printf "   %-26s %10s %10s %10s %10s %14s\n", "240x240 frame", "-O2", "-Os", "fps@133MHz", "fps@64MHz", "CRC-32"; hdr = 1 }
        printf "   %-26s %10s %10s %10s %10s %14s\n", sc[i] " " sh[j], mi(a[k]), mi(b[k]), fps(a[k], 133e6), fps(a[k], 64e6), a["crc." sc[i] "." sh[j]]
      }
    }' "$o2" "$os"
done
exit $status
