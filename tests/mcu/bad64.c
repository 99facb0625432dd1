/*
 * tests/mcu/bad64.c - a deliberately bad "library" object: a 64-bit product
 * (__aeabi_lmul on armv6-m), a 64-bit shift by a variable amount and a libc
 * call.  `make test` runs tests/mcu/check_syms.sh on it and expects failure,
 * proving the symbol check can fail.
 */
#include <stdint.h>
#include <stddef.h>

size_t strlen(const char *s);
int64_t bad64_mul(int64_t a, int64_t b);
uint64_t bad64_shift(uint64_t a, unsigned s);
size_t bad64_len(const char *s);

int64_t bad64_mul(int64_t a, int64_t b) { return a * b; }
uint64_t bad64_shift(uint64_t a, unsigned s) { return a << (s & 63u); }
size_t bad64_len(const char *s) { return strlen(s); }
