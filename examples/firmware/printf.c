/*
 * examples/firmware/printf.c - a small printf for the firmware runtime.
 *
 * Enough of C99 for the examples, the benchmarks and the unit tests'
 * messages (see fw.h).  Floating conversions are optional (FW_PRINTF_NO_FLOAT
 * leaves them out, so the example firmware links no float helper) and are
 * for display: digits are produced by repeated scaling, good to about 16
 * significant digits, not correctly rounded in every last place.
 */
#include "fw.h"

typedef struct {
    char  *buf;      /* NULL: write to the console */
    size_t size, len;
} sink;

static void put(sink *o, char c)
{
    if (o->buf) {
        if (o->len + 1 < o->size)
            o->buf[o->len] = c;
    } else {
        fw_write(&c, 1);
    }
    o->len++;
}

static void pad(sink *o, char c, int n)
{
    while (n-- > 0)
        put(o, c);
}

enum { F_MINUS = 1, F_PLUS = 2, F_SPACE = 4, F_ZERO = 8, F_ALT = 16 };

/* Emit sign/prefix, zero padding, digits and space padding for one field. */
static void field(sink *o, const char *pre, const char *digits, int ndig,
                  int zeros, int width, int flags)
{
    int npre = 0, total;
    while (pre[npre])
        npre++;
    total = npre + zeros + ndig;
    if (!(flags & F_MINUS) && !(flags & F_ZERO))
        pad(o, ' ', width - total);
    while (*pre)
        put(o, *pre++);
    if (!(flags & F_MINUS) && (flags & F_ZERO))
        pad(o, '0', width - total);
    pad(o, '0', zeros);
    while (ndig-- > 0)
        put(o, *digits++);
    if (flags & F_MINUS)
        pad(o, ' ', width - total);
}

static void fmt_int(sink *o, unsigned long long v, int neg, unsigned base, int upper,
                    int width, int prec, int flags)
{
    char tmp[24], pre[4] = { 0 };
    int n = 0, zeros = 0, p = 0;
    const char *dig = upper ? "0123456789ABCDEF" : "0123456789abcdef";
    if (neg)
        pre[p++] = '-';
    else if (flags & F_PLUS)
        pre[p++] = '+';
    else if (flags & F_SPACE)
        pre[p++] = ' ';
    if ((flags & F_ALT) && base == 16 && v) {
        pre[p++] = '0';
        pre[p++] = upper ? 'X' : 'x';
    }
    if (base == 10 && v <= 0xFFFFFFFFu) {
        uint32_t w = (uint32_t)v;   /* 32-bit division where it suffices */
        do { tmp[n++] = dig[w % 10u]; w /= 10u; } while (w);
    } else {
        do { tmp[n++] = dig[v % base]; v /= base; } while (v);
    }
    if ((flags & F_ALT) && base == 8 && tmp[n - 1] != '0')
        tmp[n++] = '0';
    if (prec >= 0) {
        flags &= ~F_ZERO;
        if (prec == 0 && n == 1 && tmp[0] == '0')
            n = 0;
        if (prec > n)
            zeros = prec - n;
    }
    {   /* digits were produced backwards */
        char fwd[24];
        int i;
        for (i = 0; i < n; i++)
            fwd[i] = tmp[n - 1 - i];
        field(o, pre, fwd, n, zeros, width, flags);
    }
}

#ifndef FW_PRINTF_NO_FLOAT
/* Decimal digits of v >= 0 as d.ddd * 10^e10: at most 17 significant. */
static int decompose(double v, char *dig, int ndig, int *e10)
{
    int e = 0, i;
    unsigned long long m;
    if (v == 0) {
        for (i = 0; i < ndig; i++)
            dig[i] = '0';
        *e10 = 0;
        return ndig;
    }
    while (v >= 1e16) { v /= 1e16; e += 16; }
    while (v >= 10.0) { v /= 10.0; e++; }
    while (v < 1e-16) { v *= 1e16; e -= 16; }
    while (v < 1.0) { v *= 10.0; e--; }
    /* v in [1, 10): ndig digits, rounded */
    {
        double s = v;
        for (i = 1; i < ndig; i++)
            s *= 10.0;
        m = (unsigned long long)(s + 0.5);
        {
            unsigned long long lim = 1;
            for (i = 0; i < ndig; i++)
                lim *= 10u;
            if (m >= lim) {     /* 9.99.. rounded up to 10 */
                m /= 10u;
                e++;
            }
        }
    }
    for (i = ndig - 1; i >= 0; i--) {
        dig[i] = (char)('0' + (int)(m % 10u));
        m /= 10u;
    }
    *e10 = e;
    return ndig;
}

static void fmt_float(sink *o, double v, char conv, int width, int prec, int flags)
{
    char pre[2] = { 0 }, out[64];
    int n = 0, upper = conv == 'E' || conv == 'G' || conv == 'F';
    int neg = v < 0 || (v == 0 && 1 / v < 0);
    if (neg)
        v = -v;
    if (neg)
        pre[0] = '-';
    else if (flags & F_PLUS)
        pre[0] = '+';
    else if (flags & F_SPACE)
        pre[0] = ' ';
    if (prec < 0)
        prec = 6;
    if (v != v || v > 1.7976931348623157e308) {
        const char *s = v != v ? (upper ? "NAN" : "nan") : (upper ? "INF" : "inf");
        field(o, pre, s, 3, 0, width, flags & ~F_ZERO);
        return;
    }
    if (conv == 'g' || conv == 'G') {
        char d[17];
        int e, p = prec == 0 ? 1 : prec;
        if (p > 17)
            p = 17;
        decompose(v, d, p, &e);
        if (e < -4 || e >= p) {
            conv = upper ? 'E' : 'e';
            prec = p - 1;
        } else {
            conv = 'f';
            prec = p - 1 - e;
        }
        if (!(flags & F_ALT)) {     /* %g drops trailing zeros */
            int keep = p;
            while (keep > 1 && d[keep - 1] == '0')
                keep--;
            prec -= p - keep;
            if (prec < 0)
                prec = 0;
        }
    }
    if (prec > 40)
        prec = 40;
    if (conv == 'e' || conv == 'E') {
        char d[17];
        int e, i, nd = prec + 1 > 17 ? 17 : prec + 1, ae;
        decompose(v, d, nd, &e);
        out[n++] = d[0];
        if (prec > 0 || (flags & F_ALT))
            out[n++] = '.';
        for (i = 1; i <= prec; i++)
            out[n++] = i < nd ? d[i] : '0';
        out[n++] = upper ? 'E' : 'e';
        out[n++] = e < 0 ? '-' : '+';
        ae = e < 0 ? -e : e;
        if (ae >= 100)
            out[n++] = (char)('0' + ae / 100);
        out[n++] = (char)('0' + ae / 10 % 10);
        out[n++] = (char)('0' + ae % 10);
    } else {
        /* fixed: v * 10^prec as an integer when it fits, else exponent form */
        double scaled = v;
        unsigned long long m, ip, p10 = 1;
        char tmp[24];
        int i, k = 0;
        if (prec > 18)
            prec = 18;
        for (i = 0; i < prec; i++) {
            scaled *= 10.0;
            p10 *= 10u;
        }
        if (scaled >= 1.8e19) {
            fmt_float(o, neg ? -v : v, upper ? 'E' : 'e', width, prec, flags);
            return;
        }
        m = (unsigned long long)(scaled + 0.5);
        ip = m / p10;
        m -= ip * p10;
        do { tmp[k++] = (char)('0' + (int)(ip % 10u)); ip /= 10u; } while (ip);
        while (k)
            out[n++] = tmp[--k];
        if (prec > 0 || (flags & F_ALT))
            out[n++] = '.';
        for (i = prec - 1; i >= 0; i--) {
            out[n + i] = (char)('0' + (int)(m % 10u));
            m /= 10u;
        }
        n += prec;
    }
    field(o, pre, out, n, 0, width, flags);
}
#endif

static int format(sink *o, const char *f, va_list ap)
{
    for (; *f; f++) {
        int flags = 0, width = 0, prec = -1, lng = 0;
        char c;
        if (*f != '%') {
            put(o, *f);
            continue;
        }
        for (;;) {
            c = *++f;
            if (c == '-') flags |= F_MINUS;
            else if (c == '+') flags |= F_PLUS;
            else if (c == ' ') flags |= F_SPACE;
            else if (c == '0') flags |= F_ZERO;
            else if (c == '#') flags |= F_ALT;
            else break;
        }
        if (*f == '*') {
            width = va_arg(ap, int);
            if (width < 0) {
                flags |= F_MINUS;
                width = -width;
            }
            f++;
        } else {
            while (*f >= '0' && *f <= '9')
                width = width * 10 + (*f++ - '0');
        }
        if (*f == '.') {
            f++;
            prec = 0;
            if (*f == '*') {
                prec = va_arg(ap, int);
                f++;
            } else {
                while (*f >= '0' && *f <= '9')
                    prec = prec * 10 + (*f++ - '0');
            }
        }
        if (flags & F_MINUS)
            flags &= ~F_ZERO;
        /* length: 1 = long, 2 = long long, 3 = size_t/ptrdiff_t, 4 = intmax, -1/-2 = short/char */
        for (;;) {
            if (*f == 'l') lng = lng == 1 ? 2 : 1;
            else if (*f == 'h') lng = lng == -1 ? -2 : -1;
            else if (*f == 'z' || *f == 't') lng = 3;
            else if (*f == 'j') lng = 4;
            else if (*f == 'L') lng = 5;
            else break;
            f++;
        }
        c = *f;
        switch (c) {
        case 'd':
        case 'i': {
            long long v;
            if (lng == 2 || lng == 4) v = va_arg(ap, long long);
            else if (lng == 1) v = va_arg(ap, long);
            else if (lng == 3) v = (long long)va_arg(ap, ptrdiff_t);
            else v = va_arg(ap, int);
            if (lng == -1) v = (short)v;
            if (lng == -2) v = (signed char)v;
            fmt_int(o, v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v,
                    v < 0, 10, 0, width, prec, flags);
            break;
        }
        case 'u':
        case 'x':
        case 'X':
        case 'o': {
            unsigned long long v;
            if (lng == 2 || lng == 4) v = va_arg(ap, unsigned long long);
            else if (lng == 1) v = va_arg(ap, unsigned long);
            else if (lng == 3) v = va_arg(ap, size_t);
            else v = va_arg(ap, unsigned);
            if (lng == -1) v = (unsigned short)v;
            if (lng == -2) v = (unsigned char)v;
            fmt_int(o, v, 0, c == 'u' ? 10 : c == 'o' ? 8 : 16, c == 'X', width, prec,
                    flags & ~(F_PLUS | F_SPACE));
            break;
        }
        case 'p':
            fmt_int(o, (uintptr_t)va_arg(ap, void *), 0, 16, 0, width, -1, F_ALT);
            break;
        case 'c': {
            char ch = (char)va_arg(ap, int);
            field(o, "", &ch, 1, 0, width, flags & ~F_ZERO);
            break;
        }
        case 's': {
            const char *s = va_arg(ap, const char *);
            int n = 0;
            if (!s)
                s = "(null)";
            while (s[n] && (prec < 0 || n < prec))
                n++;
            field(o, "", s, n, 0, width, flags & ~F_ZERO);
            break;
        }
        case 'f': case 'F': case 'e': case 'E': case 'g': case 'G':
#ifndef FW_PRINTF_NO_FLOAT
            if (lng == 5)
                fmt_float(o, (double)va_arg(ap, long double), c, width, prec, flags);
            else
                fmt_float(o, va_arg(ap, double), c, width, prec, flags);
#else
            if (lng == 5)
                (void)va_arg(ap, long double);
            else
                (void)va_arg(ap, double);
            field(o, "", "?", 1, 0, width, 0);
#endif
            break;
        case '%':
            put(o, '%');
            break;
        case 0:
            return (int)o->len;
        default:
            put(o, '%');
            put(o, c);
            break;
        }
    }
    return (int)o->len;
}

int fw_vprintf(const char *fmt, va_list ap)
{
    sink o = { 0, 0, 0 };
    return format(&o, fmt, ap);
}

int fw_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap)
{
    sink o;
    int n;
    o.buf = buf;
    o.size = size;
    o.len = 0;
    n = format(&o, fmt, ap);
    if (size)
        buf[o.len < size ? o.len : size - 1] = 0;
    return n;
}

int fw_printf(const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = fw_vprintf(fmt, ap);
    va_end(ap);
    return n;
}

int fw_snprintf(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = fw_vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    return n;
}
