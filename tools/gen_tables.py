#!/usr/bin/env python3
"""Writes src/tables.c: the const tables of the core (run by hand, output committed).

Formulas (tests/test_tables.c recomputes each entry and compares):
  rsqrt seed   R[i] = min(65535, round((1/sqrt(X) - 1) * 65536)),  X = (64 + i) / 256, i = 0..192
  log2         G[j] = round(2^31 * (log2(M) + h^2 / (16 M^2 ln 2))),  M = 1 + j/256, h = 1/256, j = 0..256
  exp2         E[j] = round(2^31 * 2^-t * (1 - h^2 (ln 2)^2 / 16)),   t = j/256, j = 0..256
The h^2 terms move each node by half the chord error of linear interpolation
(log2 is concave, 2^-t convex), which halves the worst interpolation error.
"""
import math, sys

h = 1.0 / 256
rs = [min(65535, round((1 / math.sqrt((64 + i) / 256) - 1) * 65536)) for i in range(193)]
lg = [round(2**31 * (math.log2(1 + j / 256) + h * h / (16 * (1 + j / 256) ** 2 * math.log(2)))) for j in range(257)]
ex = [round(2**31 * 2 ** (-j / 256) * (1 - h * h * math.log(2) ** 2 / 16)) for j in range(257)]

def emit(name, ctype, vals, per):
    out = [f"const {ctype} {name}[{len(vals)}] = {{"]
    for k in range(0, len(vals), per):
        out.append("    " + ", ".join(f"{v}u" for v in vals[k:k + per]) + ",")
    out.append("};")
    return "\n".join(out)

src = f"""/*
 * src/tables.c - const tables of the core, written by tools/gen_tables.py
 * (formulas there; tests/test_tables.c checks every entry against them).
 */
#include "ql_internal.h"

/* Seed of ql__rsqrt_norm: (1/sqrt(X) - 1) in Q0.16 at X = (64 + i) / 256. */
{emit("ql__rsqrt_table", "uint16_t", rs, 10)}

/* log2(1 + j/256) in Q1.31, nodes raised by half the chord error. */
{emit("ql__log2_table", "uint32_t", lg, 6)}

/* 2^(-j/256) in Q1.31, nodes lowered by half the chord error. */
{emit("ql__exp2_table", "uint32_t", ex, 6)}
"""
sys.stdout.write(src)
