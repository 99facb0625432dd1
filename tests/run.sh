#!/usr/bin/env bash
# tests/run.sh [--label L] CMD... - run test commands and add up their results.
#
# Each CMD is one shell command (quote it).  A command that prints
# "qtest: P passed, F failed" contributes P and F; one that does not counts as
# one test, passed when it exits 0.  A command that prints the line but exits
# non-zero with F = 0 counts one extra failure (it crashed after reporting).
# The last line printed is "N passed, N failed"; the exit status is non-zero
# when anything failed.  RUN_TOTALS=FILE appends "P F" to FILE instead, so a
# caller can run several groups and print one total (see the Makefile).
set -u
pass=0; fail=0
for cmd in "$@"; do
  echo "== $cmd"
  out=$(mktemp)
  start=$(date +%s.%N)
  bash -c "$cmd" 2>&1 | tee "$out"
  rc=${PIPESTATUS[0]}
  secs=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN{printf "%.1f", e-s}')
  line=$(grep -E '^qtest: [0-9]+ passed, [0-9]+ failed$' "$out" | tail -n 1)
  rm -f "$out"
  if [ -n "$line" ]; then
    p=$(echo "$line" | awk '{print $2}'); f=$(echo "$line" | awk '{print $4}')
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; echo "FAIL exit status $rc after reporting"; fi
  else
    if [ "$rc" -eq 0 ]; then p=1; f=0; else p=0; f=1; echo "FAIL exit status $rc"; fi
  fi
  pass=$((pass + p)); fail=$((fail + f))
  echo "-- $p passed, $f failed (${secs}s): $cmd"
done
if [ -n "${RUN_TOTALS:-}" ]; then
  echo "$pass $fail" >> "$RUN_TOTALS"
else
  echo "$pass passed, $fail failed"
fi
[ "$fail" -eq 0 ]
