#!/usr/bin/env bash
# The README's rendering example draws a unit sphere seen from distance 3
# with a 45-degree field of view into 240x240: its silhouette is a disc of
# radius 120 * tan(asin(1/3)) / tan(22.5 deg) pixels.  The pixels it lights
# must cover that disc's area within 1.5% (a 32 x 16 tessellation is a
# polygon slightly inside the circle).
set -eu
out=$("$1")
echo "$out"
lit=$(echo "$out" | sed -n 's/.*: \([0-9]*\) pixels lit.*/\1/p')
[ -n "$lit" ] || { echo "FAIL: no pixel count in the output"; exit 1; }
awk -v lit="$lit" 'BEGIN {
  pi = atan2(0, -1); s = 1 / 3; t = s / sqrt(1 - s * s);
  r = 120 * t / (sin(pi / 8) / cos(pi / 8)); want = pi * r * r;
  printf "disc of radius %.2f px: %.0f pixels; lit %d (%.2f%%)\n", r, want, lit, 100 * (lit - want) / want;
  d = (lit - want) / want; if (d < 0) d = -d; exit (d > 0.015) }' || { echo "FAIL: lit area off"; exit 1; }
