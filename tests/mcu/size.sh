#!/usr/bin/env bash
# tests/mcu/size.sh SIZE-TOOL TITLE LIBDIR [ENTRY...]
#
# Per module (object file in LIBDIR): the bytes of .text, .rodata, .data and
# .bss (with -ffunction-sections, every .text.* counts as .text, and so on;
# .srodata/.sdata/.sbss count with their big sisters), and the total.
# These are the bytes before the final link drops unused functions
# (--gc-sections), so the total is what linking everything costs.
#
# Stack: from the .ci files of -fcallgraph-info=su (each function's own
# frame and its calls), the deepest chain from each ENTRY: own frame plus
# the deepest callee, recursively.  Calls to functions outside the library
# (libgcc's division, memcpy, ...) count HELPER_STACK bytes (default 16,
# more than those leaf helpers use); an indirect call or recursion is
# reported, since the figure then does not bound it.
set -u
sz=$1; title=$2; dir=$3; shift 3
helper=${HELPER_STACK:-16}
printf "\n== %s\n" "$title"
printf "   %-14s %8s %8s %8s %8s\n" module .text .rodata .data .bss
for o in "$dir"/*.o; do
  "$sz" -A "$o" | awk -v m="$(basename "$o" .o).c" '
    $1 ~ /^\.text/ { t += $2 } $1 ~ /^\.s?rodata/ { r += $2 }
    $1 ~ /^\.s?data/ { d += $2 } $1 ~ /^\.s?bss/ { b += $2 }
    END { printf "   %-14s %8d %8d %8d %8d\n", m, t, r, d, b }'
done | tee /dev/stderr 2>/dev/null | awk '{ t += $2; r += $3; d += $4; b += $5; print }
  END { printf "   %-14s %8d %8d %8d %8d   (flash: %d bytes = %.1f KB)\n", "total", t, r, d, b, t + r + d, (t + r + d) / 1024 }'
[ $# -gt 0 ] || exit 0
cat "$dir"/*.ci 2>/dev/null | awk -v helper="$helper" -v entries="$*" '
  /^node:/ {
    match($0, /title: "[^"]*"/); n = substr($0, RSTART + 8, RLENGTH - 9)
    if (match($0, /\\n[0-9]+ bytes/)) { s = substr($0, RSTART + 2, RLENGTH - 2); sub(/ bytes/, "", s); own[n] = s + 0; known[n] = 1 }
    if ($0 ~ /dynamic/) dyn[n] = 1
  }
  /^edge:/ {
    match($0, /sourcename: "[^"]*"/); a = substr($0, RSTART + 13, RLENGTH - 14)
    match($0, /targetname: "[^"]*"/); b = substr($0, RSTART + 13, RLENGTH - 14)
    if (!((a, b) in e)) { e[a, b] = 1; nc[a]++; callee[a, nc[a]] = b }
  }
  function depth(f,    i, d, best, c) {
    if (f in memo) return memo[f]
    if (f in active) { note = note " recursion(" f ")"; return 0 }
    if (!(f in known)) { if (f ~ /indirect/) note = note " indirect-call"; return helper }
    active[f] = 1; best = 0; via[f] = ""
    for (i = 1; i <= nc[f]; i++) { c = callee[f, i]; d = depth(c); if (d > best) { best = d; via[f] = c } }
    delete active[f]
    if (f in dyn) note = note " dynamic(" f ")"
    memo[f] = own[f] + best
    return memo[f]
  }
  END {
    n = split(entries, en, " ")
    for (i = 1; i <= n; i++) {
      f = en[i]
      if (!(f in known)) { printf "   stack %-22s (not in this build)\n", f; continue }
      note = ""; d = depth(f); chain = f " " own[f]; g = f
      while (via[g] != "") { g = via[g]; chain = chain " > " g " " ((g in known) ? own[g] : helper "?") }
      printf "   stack %-22s %5d bytes  (%s)%s\n", f, d, chain, note
    }
  }'
