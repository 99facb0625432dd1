/*
 * tests/fuzz/fuzz_fix.c - Q16.16 scalar and vector math on arbitrary
 * operands, judged against exact integer arithmetic written here (not the
 * host port's reference: a third witness).
 *
 * Invariants (qlight.h, fix.h, vec.h, pow.h):
 *   mul, div, sqrt: the exact result rounded to nearest, ties away from
 *     zero, saturated by the sign of the exact result (so exactly equal to
 *     the correctly rounded value); b == 0 saturates by the sign of a;
 *   rsqrt: within 1 LSB of 2^24 / sqrt(a), a <= 0 -> QL_FIX_MAX;
 *   add, sub, abs, from_int, round, clamp: exact, saturating;
 *   monotonicity: sqrt non-decreasing, rsqrt non-increasing, spec_pow
 *     non-decreasing in x and non-increasing in n (x in [0, 1]);
 *   spec_pow: x clamped to [0, 1], n to QL_SHININESS_MAX, within 16 LSB of
 *     x^n; dot and cross: the exact sum rounded once, saturating;
 *   normalize: each component within 1 LSB of v/|v|, zero -> zero;
 *   length: within 1 LSB, saturating; reflect of unit vectors within 2 LSB,
 *     and for any inputs the exact 2 (N.L) N - L rounded once, saturating.
 * Each input is a sequence of (op, operands) records.
 */
#include <math.h>
#include <qlight/qlight.h>
#include "fz.h"

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

static int32_t sat64(int64_t v)
{
    return v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : (int32_t)v;
}

static int32_t sat128(i128 v)
{
    return v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : (int32_t)v;
}

/* round(v / 2^16), ties away from zero, on exact 128-bit values. */
static i128 round16(i128 v)
{
    i128 m = v < 0 ? -v : v;
    i128 r = (m + 0x8000) >> 16;
    return v < 0 ? -r : r;
}

static void check_mul(ql_fix a, ql_fix b)
{
    ql_fix got = ql_fix_mul(a, b);
    int32_t want = sat128(round16((i128)a * b));
    FZ_CHECK(got == want, "mul(%d, %d) = %d, want %d", a, b, got, want);
    /* sign: the sign of the exact product (or 0) */
    int64_t p = (int64_t)a * b;
    FZ_CHECK(p >= 0 ? got >= 0 : got <= 0, "mul(%d, %d) = %d has the wrong sign", a, b, got);
}

static void check_div(ql_fix a, ql_fix b)
{
    ql_fix got = ql_fix_div(a, b);
    int32_t want;
    if (b == 0) {
        want = a > 0 ? QL_FIX_MAX : a < 0 ? QL_FIX_MIN : 0;
    } else {
        int64_t num = (int64_t)a * 65536;
        uint64_t un = num < 0 ? (uint64_t)0 - (uint64_t)num : (uint64_t)num;
        uint64_t ub = b < 0 ? (uint64_t)0 - (uint64_t)(int64_t)b : (uint64_t)b;
        uint64_t q = (2 * un + ub) / (2 * ub); /* floor(|n/b| + 1/2): ties away */
        bool neg = (a < 0) != (b < 0);
        want = sat128(neg ? -(i128)q : (i128)q);
    }
    FZ_CHECK(got == want, "div(%d, %d) = %d, want %d", a, b, got, want);
}

static void check_sqrt(ql_fix a)
{
    ql_fix got = ql_fix_sqrt(a);
    if (a <= 0) {
        FZ_CHECK(got == 0, "sqrt(%d) = %d, want 0", a, got);
        return;
    }
    /* got = nearest integer to sqrt(N), N = a 2^16: (2g-1)^2 < 4N < (2g+1)^2 */
    uint64_t N4 = (uint64_t)a << 18;
    uint64_t g = (uint64_t)got;
    FZ_CHECK(got > 0 && (2 * g - 1) * (2 * g - 1) < N4 && N4 < (2 * g + 1) * (2 * g + 1),
             "sqrt(%d) = %d is not the nearest root", a, got);
}

static void check_rsqrt(ql_fix a)
{
    ql_fix got = ql_fix_rsqrt(a);
    if (a <= 0) {
        FZ_CHECK(got == QL_FIX_MAX, "rsqrt(%d) = %d, want QL_FIX_MAX", a, got);
        return;
    }
    /* |g - 2^24/sqrt(a)| <= 1  <=>  (g-1)^2 a <= 2^48 <= (g+1)^2 a */
    FZ_CHECK(got >= 1 && got <= (1 << 24), "rsqrt(%d) = %d out of range", a, got);
    u128 gm = (u128)(uint32_t)(got - 1), gp = (u128)(uint32_t)got + 1;
    u128 t = (u128)1 << 48;
    FZ_CHECK(gm * gm * (uint32_t)a <= t && t <= gp * gp * (uint32_t)a,
             "rsqrt(%d) = %d is more than 1 LSB from %.3f", a, got, 16777216.0 / sqrt((double)a));
}

static void check_monotone(ql_fix a, ql_fix b)
{
    if (a > b) {
        ql_fix t = a;
        a = b;
        b = t;
    }
    FZ_CHECK(ql_fix_sqrt(a) <= ql_fix_sqrt(b), "sqrt not monotone at %d <= %d", a, b);
    if (a > 0)
        FZ_CHECK(ql_fix_rsqrt(a) >= ql_fix_rsqrt(b), "rsqrt not monotone at %d <= %d", a, b);
}

static void check_small(ql_fix a, ql_fix b, ql_fix c)
{
    FZ_CHECK(ql_fix_add(a, b) == sat64((int64_t)a + b), "add(%d, %d)", a, b);
    FZ_CHECK(ql_fix_sub(a, b) == sat64((int64_t)a - b), "sub(%d, %d)", a, b);
    int64_t aa = a < 0 ? -(int64_t)a : a;
    FZ_CHECK(ql_fix_abs(a) == sat64(aa), "abs(%d)", a);
    FZ_CHECK(ql_fix_from_int(a) == sat64((int64_t)a * 65536), "from_int(%d)", a);
    int64_t r = (aa + 0x8000) >> 16;
    FZ_CHECK(ql_fix_round(a) == (a < 0 ? -r : r), "round(%d) = %d", a, ql_fix_round(a));
    ql_fix lo = b < c ? b : c, hi = b < c ? c : b;
    ql_fix cl = ql_fix_clamp(a, lo, hi);
    FZ_CHECK(cl == (a < lo ? lo : a > hi ? hi : a), "clamp(%d, %d, %d) = %d", a, lo, hi, cl);
}

static void check_pow(ql_fix x, unsigned n, ql_fix x2, unsigned n2)
{
    ql_fix got = ql_spec_pow(x, n);
    ql_fix xc = x < 0 ? 0 : x > QL_FIX_ONE ? QL_FIX_ONE : x;
    unsigned nc = n > QL_SHININESS_MAX ? QL_SHININESS_MAX : n;
    FZ_CHECK(got == ql_spec_pow(xc, nc), "pow(%d, %u) != pow(%d, %u): clamping", x, n, xc, nc);
    double want = 65536.0 * pow(xc / 65536.0, (double)nc);
    FZ_CHECK(fabs(got - want) <= 16.0, "pow(%d, %u) = %d, exact %.3f: more than 16 LSB", x, n, got, want);
    FZ_CHECK(got >= 0 && got <= QL_FIX_ONE, "pow(%d, %u) = %d outside [0, 1]", x, n, got);
    /* monotone in x (n fixed) and in n (x fixed) */
    ql_fix x2c = x2 < 0 ? 0 : x2 > QL_FIX_ONE ? QL_FIX_ONE : x2;
    ql_fix g2 = ql_spec_pow(x2c, nc);
    FZ_CHECK(xc <= x2c ? got <= g2 : got >= g2, "pow not monotone in x: pow(%d, %u) = %d, pow(%d) = %d",
             xc, nc, got, x2c, g2);
    unsigned n2c = n2 % 256u;
    ql_fix g3 = ql_spec_pow(xc, n2c);
    FZ_CHECK(nc <= n2c ? got >= g3 : got <= g3, "pow not monotone in n: pow(%d, %u) = %d, n = %u: %d",
             xc, nc, got, n2c, g3);
}

static i128 dot128(ql_vec3 a, ql_vec3 b)
{
    return (i128)a.x * b.x + (i128)a.y * b.y + (i128)a.z * b.z;
}

static void check_vec(ql_vec3 a, ql_vec3 b)
{
    ql_fix d = ql_vec3_dot(a, b);
    FZ_CHECK(d == sat128(round16(dot128(a, b))), "dot: %d", d);
    ql_vec3 c = ql_vec3_cross(a, b);
    FZ_CHECK(c.x == sat128(round16((i128)a.y * b.z - (i128)a.z * b.y)), "cross.x");
    FZ_CHECK(c.y == sat128(round16((i128)a.z * b.x - (i128)a.x * b.z)), "cross.y");
    FZ_CHECK(c.z == sat128(round16((i128)a.x * b.y - (i128)a.y * b.x)), "cross.z");
    ql_vec3 s = ql_vec3_add(a, b), t = ql_vec3_sub(a, b);
    FZ_CHECK(s.x == sat64((int64_t)a.x + b.x) && s.y == sat64((int64_t)a.y + b.y) &&
                 s.z == sat64((int64_t)a.z + b.z), "vec add");
    FZ_CHECK(t.x == sat64((int64_t)a.x - b.x) && t.y == sat64((int64_t)a.y - b.y) &&
                 t.z == sat64((int64_t)a.z - b.z), "vec sub");
    ql_vec3 sc = ql_vec3_scale(a, b.x);
    FZ_CHECK(sc.x == sat128(round16((i128)a.x * b.x)) && sc.y == sat128(round16((i128)a.y * b.x)) &&
                 sc.z == sat128(round16((i128)a.z * b.x)), "vec scale");
}

static void check_norm(ql_vec3 v)
{
    ql_vec3 n = ql_vec3_normalize(v);
    ql_fix len = ql_vec3_length(v);
    if (v.x == 0 && v.y == 0 && v.z == 0) {
        FZ_CHECK(n.x == 0 && n.y == 0 && n.z == 0, "normalize(0) not 0");
        FZ_CHECK(len == 0, "length(0) = %d", len);
        return;
    }
    long double sq = (long double)v.x * v.x + (long double)v.y * v.y + (long double)v.z * v.z;
    long double L = sqrtl(sq);
    long double ex = 65536.0L * v.x / L, ey = 65536.0L * v.y / L, ez = 65536.0L * v.z / L;
    FZ_CHECK(fabsl(n.x - ex) <= 1.0L && fabsl(n.y - ey) <= 1.0L && fabsl(n.z - ez) <= 1.0L,
             "normalize(%d, %d, %d) = (%d, %d, %d), exact (%.3Lf, %.3Lf, %.3Lf)", v.x, v.y, v.z,
             n.x, n.y, n.z, ex, ey, ez);
    if (L >= 2147483647.0L)
        FZ_CHECK(len == QL_FIX_MAX || fabsl(len - L) <= 1.0L, "length saturation: %d vs %.3Lf", len, L);
    else
        FZ_CHECK(fabsl(len - L) <= 1.0L, "length(%d, %d, %d) = %d, exact %.3Lf", v.x, v.y, v.z, len, L);
}

static void check_reflect(ql_vec3 l0, ql_vec3 n0)
{
    /* any input: the exact 2 (N.L) N - L rounded once, saturated by its sign */
    ql_vec3 r0 = ql_vec3_reflect(l0, n0);
    {
        i128 S = dot128(l0, n0);
        const int32_t nn[3] = { n0.x, n0.y, n0.z }, ll[3] = { l0.x, l0.y, l0.z }, rr[3] = { r0.x, r0.y, r0.z };
        for (int i = 0; i < 3; i++) {
            i128 num = 2 * S * nn[i] - (i128)ll[i] * ((i128)1 << 32); /* R_i * 2^32, exact (|num| < 2^98) */
            i128 m = num < 0 ? -num : num;
            i128 q = (m + ((i128)1 << 31)) >> 32;
            int32_t want = sat128(num < 0 ? -q : q);
            FZ_CHECK(rr[i] == want, "reflect((%d,%d,%d), (%d,%d,%d))[%d] = %d, exact rounded %d", l0.x, l0.y,
                     l0.z, n0.x, n0.y, n0.z, i, rr[i], want);
        }
    }
    ql_vec3 l = ql_vec3_normalize(l0), n = ql_vec3_normalize(n0);
    if ((l.x | l.y | l.z) == 0 || (n.x | n.y | n.z) == 0)
        return;
    ql_vec3 r = ql_vec3_reflect(l, n);
    long double d = (long double)dot128(l, n) / 65536.0L; /* N.L in LSB units of Q16 */
    long double ex = 2.0L * d * n.x / 65536.0L - l.x;
    long double ey = 2.0L * d * n.y / 65536.0L - l.y;
    long double ez = 2.0L * d * n.z / 65536.0L - l.z;
    FZ_CHECK(fabsl(r.x - ex) <= 2.0L && fabsl(r.y - ey) <= 2.0L && fabsl(r.z - ez) <= 2.0L,
             "reflect: (%d, %d, %d), exact (%.3Lf, %.3Lf, %.3Lf)", r.x, r.y, r.z, ex, ey, ez);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = { data, size };
    int records = 0;
    do {
        uint8_t op = fz_u8(&in);
        switch (op % 9u) {
        case 0: { ql_fix a = fz_i32(&in), b = fz_i32(&in); check_mul(a, b); break; }
        case 1: { ql_fix a = fz_i32(&in), b = fz_i32(&in); check_div(a, b); break; }
        case 2: { ql_fix a = fz_i32(&in), b = fz_i32(&in); check_sqrt(a); check_rsqrt(a); check_monotone(a, b); break; }
        case 3: { ql_fix a = fz_i32(&in), b = fz_i32(&in), c = fz_i32(&in); check_small(a, b, c); break; }
        case 4: {
            ql_fix x = fz_i32(&in);
            unsigned n = fz_u32raw(&in);
            ql_fix x2 = fz_i32(&in);
            unsigned n2 = fz_u8(&in);
            if (op & 0x10)
                n &= 0x1FFu; /* mostly in or near 0..255 */
            check_pow(x, n, x2, n2);
            break;
        }
        case 5: { ql_vec3 a = fz_vec3(&in, 1, 0), b = fz_vec3(&in, 1, 0); check_vec(a, b); break; }
        case 6: case 7: { ql_vec3 v = fz_vec3(&in, 1, 0); check_norm(v); break; }
        default: { ql_vec3 l = fz_vec3(&in, 1, 0), n = fz_vec3(&in, 1, 0); check_reflect(l, n); break; }
        }
    } while (fz_more(&in) && ++records < 64);
    return 0;
}
