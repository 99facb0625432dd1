#!/usr/bin/env bash
# tests/mcu/same_digests.sh LOG...
#
# Every log holds lines "digest NAME 0xHHHHHHHH ..." (or "frame NAME crc
# 0xHHHHHHHH ...") printed by the same program built for one platform
# (host gcc, host clang, Cortex-M0+, Cortex-M4, RV32).  Passes when every
# log has the same set of names and each name the same value in all of
# them: the integer pipeline is bit-identical across platforms.
set -u
[ $# -ge 2 ] || { echo "usage: $0 LOG LOG..." >&2; exit 2; }
ext() { awk '$1 == "digest" {print $2, $3} $1 == "frame" && $3 == "crc" {print $2, $4}' "$1" | sort; }
first=$1; ref=$(ext "$first")
if [ -z "$ref" ]; then echo "same_digests: FAIL no digest in $first"; exit 1; fi
fail=0
for f in "$@"; do
  [ -f "$f" ] || { echo "same_digests: FAIL missing log $f"; fail=1; continue; }
  got=$(ext "$f")
  if [ "$got" != "$ref" ]; then
    echo "same_digests: FAIL $f differs from $first:"
    diff <(echo "$ref") <(echo "$got") | sed 's/^/  /'
    fail=1
  fi
done
n=$(echo "$ref" | wc -l)
[ $fail -eq 0 ] && echo "same_digests: ok, $n digests equal across $# platforms: $*"
exit $fail
