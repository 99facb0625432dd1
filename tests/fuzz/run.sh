#!/usr/bin/env bash
# tests/fuzz/run.sh SECONDS JOBS BINDIR TARGET... - run libFuzzer targets.
#
# Each TARGET runs for SECONDS (-max_total_time), JOBS at a time, on a
# working corpus under build/ seeded from tests/fuzz/corpus/TARGET (the
# committed seeds are never written to).  A run that crashes, leaks, hangs
# past the per-input timeout or breaks an invariant (abort) fails; its input
# is kept as build/fuzz/artifacts/TARGET-crash-* and the command that
# reproduces it is printed.  At the end one line per target gives the
# executions, exec/s, coverage (libFuzzer's "cov" edges and "ft" features)
# and corpus size, taken from -print_final_stats=1 and the last status line.
# FUZZ_TOTALS=FILE appends "P F" (one test per target) for CI.
# Environment: FUZZ_NICE (default 0) runs the fuzzers under nice -n.
set -u
if [ $# -lt 3 ]; then
  echo "usage: $0 SECONDS JOBS BINDIR TARGET..." >&2
  exit 2
fi
secs=$1 jobs=$2 bindir=$3
shift 3
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$root/build/fuzz
mkdir -p "$work/logs" "$work/corpus" "$work/artifacts"
nice_n=${FUZZ_NICE:-0}

if [ $# -eq 0 ]; then
  echo "fuzz: no targets" >&2
  exit 2
fi

# Per-target options: input size limit and per-input timeout (seconds).
opts_for() {
  case $1 in
    fuzz_obj) echo "-max_len=8192 -timeout=10" ;;
    fuzz_panel) echo "-max_len=2048 -timeout=20" ;;
    *) echo "-max_len=1024 -timeout=10" ;;
  esac
}

run_one() {
  local t=$1 bin=$bindir/$1 log=$work/logs/$1.log
  local corpus=$work/corpus/$t seeds=$root/tests/fuzz/corpus/$t
  mkdir -p "$corpus"
  local dict=()
  [ -f "$root/tests/fuzz/dict/$t.dict" ] && dict=(-dict="$root/tests/fuzz/dict/$t.dict")
  local dirs=("$corpus")
  [ -d "$seeds" ] && dirs+=("$seeds")
  local start=$(date +%s)
  # -rss_limit_mb: the targets allocate little; 1 GB catches a runaway.
  # shellcheck disable=SC2046
  nice -n "$nice_n" "$bin" -max_total_time="$secs" -print_final_stats=1 \
    -rss_limit_mb=1024 $(opts_for "$t") "${dict[@]}" -artifact_prefix="$work/artifacts/$t-" \
    "${dirs[@]}" > "$log" 2>&1
  local rc=$?
  echo "$rc $(( $(date +%s) - start ))" > "$log.rc"
}

pids=()
running=0
for t in "$@"; do
  if [ ! -x "$bindir/$t" ]; then
    echo "fuzz: $bindir/$t missing" > "$work/logs/$t.log"
    echo "127 0" > "$work/logs/$t.log.rc"
    continue
  fi
  echo "fuzz: $t for ${secs}s"
  run_one "$t" &
  pids+=($!)
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

pass=0 fail=0
printf '\n%-16s %12s %9s %7s %7s %7s %6s  %s\n' target executions exec/s cov ft corpus secs result
for t in "$@"; do
  log=$work/logs/$t.log
  read -r rc took < "$log.rc"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  eps=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  status=$(grep -E '^#[0-9]+.*cov: [0-9]+' "$log" | tail -n 1)
  cov=$(echo "$status" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')
  ft=$(echo "$status" | sed -n 's/.*ft: \([0-9]*\).*/\1/p')
  corp=$(echo "$status" | sed -n 's/.*corp: \([0-9]*\).*/\1/p')
  if [ "$rc" -eq 0 ] && [ -n "$execs" ]; then
    res=ok; pass=$((pass + 1))
  else
    res="FAIL (exit $rc)"; fail=$((fail + 1))
  fi
  printf '%-16s %12s %9s %7s %7s %7s %6s  %s\n' "$t" "${execs:-?}" "${eps:-?}" "${cov:-?}" \
    "${ft:-?}" "${corp:-?}" "$took" "$res"
done
for t in "$@"; do
  log=$work/logs/$t.log
  read -r rc took < "$log.rc"
  if [ "$rc" -ne 0 ]; then
    echo
    echo "==== $t failed (exit $rc); log $log, last lines:"
    grep -v -E '^#[0-9]+' "$log" | tail -n 40
    art=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    [ -n "$art" ] && echo "reproduce: $bindir/$t $art"
  fi
done
echo
echo "$pass passed, $fail failed"
[ -n "${FUZZ_TOTALS:-}" ] && echo "$pass $fail" >> "$FUZZ_TOTALS"
[ "$fail" -eq 0 ]
