#!/usr/bin/env python3
"""Print the ql_gamma_srgb table (src/pack.c): 257 entries, Q1.15,
entry i = round(32768 * sRGB(i / 256)) with the IEC 61966-2-1 transfer."""
def srgb(x):
    return 12.92 * x if x <= 0.0031308 else 1.055 * x ** (1 / 2.4) - 0.055
vals = [int(round(32768 * srgb(i / 256))) for i in range(257)]
for i in range(0, 257, 10):
    print("    " + ", ".join("%5d" % v for v in vals[i:i + 10]) + ",")
