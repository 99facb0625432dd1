#!/usr/bin/env bash
# tests/panel_demo_check.sh DEMO [DEMO...] - run `qlight-panel --emulate` for
# every panel and rotation and check, with build/tests/panel_glass_cmp, that
# the emulated glass equals the rendered picture turned by the rotation.
# Prints a qtest line (one check per demo, panel and rotation).
set -u
BUILD=${BUILD:-build}
make --no-print-directory -s "$BUILD/tests/panel_glass_cmp" || { echo "qtest: 0 passed, 1 failed"; exit 1; }
cmp=$BUILD/tests/panel_glass_cmp
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
for demo in "$@"; do
  for spec in st7789-240x240:240:240 st7789-240x320:240:320 st7789-135x240:135:240 ili9341:240:320; do
    IFS=: read -r panel gw gh <<< "$spec"
    for rot in 0 1 2 3; do
      if [ $((rot % 2)) -eq 1 ]; then w=$gh; h=$gw; else w=$gw; h=$gh; fi
      out=$("$demo" --emulate "$tmp/g.ppm" --dump-frame "$tmp/f.bin" --panel "$panel" --rotation "$rot" \
            --frames 1 --band-lines 7 2>&1)
      rc=$?
      if [ $rc -eq 0 ] && echo "$out" | grep -q '(0 pixels never written, 0 protocol violations)' \
         && "$cmp" "$tmp/f.bin" "$tmp/g.ppm" "$w" "$h" "$rot"; then
        echo "ok   $(basename "$demo") --emulate $panel rotation $rot: glass = picture turned"; pass=$((pass + 1))
      else
        echo "FAIL $(basename "$demo") --emulate $panel rotation $rot (exit $rc)"; echo "$out" | tail -3; fail=$((fail + 1))
      fi
    done
  done
done
echo "qtest: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
