#!/usr/bin/env bash
# The README's example prints the lit colour of the sphere's front point;
# compare with the value of the equation worked out by hand (awk, double):
# L = (2,2,2)/sqrt(12), N = V = (0,0,1), N.L = 1/sqrt(3), R.V = 2/3 - 1/sqrt(3).
set -eu
bin=$1
got=$("$bin")
want=$(awk 'BEGIN {
  nl = 1 / sqrt(3); rv = 2 * nl * nl - nl; s = rv ^ 32;
  split("0.8 0.3 0.2", od, " ");
  for (i = 1; i <= 3; i++) v[i] = 0.1 * od[i] + 0.9 * od[i] * nl + 0.6 * s;
  printf "r %.4f g %.4f b %.4f", v[1], v[2], v[3] }')
echo "example: got '$got', equation '$want'"
[ "$got" = "$want" ] || { echo "FAIL: README example disagrees with the equation"; exit 1; }
