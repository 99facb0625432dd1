#!/usr/bin/env bash
# config.h's contract: options are 0/1 behind #ifndef, an impossible value is
# an #error, QL_CONFIG_USER_FILE is read first, and a misspelt option name
# trips -Wundef where the library tests it.
set -u
cc=${CC:-cc}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0; passed=0; failed=0
check() { if "$@"; then echo "ok   $name"; passed=$((passed + 1)); else echo "FAIL $name"; fail=1; failed=$((failed + 1)); fi; }

cat > "$dir/probe.c" <<'C'
#include <qlight/config.h>
#if QL_CONFIG_WIDE_MUL != EXPECT_WIDE || QL_CONFIG_RASTER_ASM != EXPECT_ASM
#error "option not as expected"
#endif
int probe(void);
int probe(void) { return QL_CONFIG_WIDE_MUL; }
C
printf '#define QL_CONFIG_WIDE_MUL 0\n#define QL_CONFIG_RASTER_ASM 0\n' > "$dir/user.h"

name="config: defaults on this host (wide multiply 1, raster assembly 1)"
check $cc -std=c99 -Wundef -Werror -Iinclude -DEXPECT_WIDE=1 -DEXPECT_ASM=1 -c "$dir/probe.c" -o "$dir/p.o"
name="config: -DQL_CONFIG_WIDE_MUL=0 takes effect"
check $cc -std=c99 -Wundef -Werror -Iinclude -DQL_CONFIG_WIDE_MUL=0 -DEXPECT_WIDE=0 -DEXPECT_ASM=1 -c "$dir/probe.c" -o "$dir/p.o"
name="config: QL_CONFIG_USER_FILE is read before the defaults"
check $cc -std=c99 -Wundef -Werror -Iinclude "-DQL_CONFIG_USER_FILE=\"$dir/user.h\"" -DEXPECT_WIDE=0 -DEXPECT_ASM=0 -c "$dir/probe.c" -o "$dir/p.o"
for opt in QL_CONFIG_WIDE_MUL QL_CONFIG_RASTER_ASM; do
  name="config: $opt=2 is refused with an #error"
  out=$($cc -std=c99 -Iinclude -D$opt=2 -DEXPECT_WIDE=2 -DEXPECT_ASM=2 -c "$dir/probe.c" -o "$dir/p.o" 2>&1)
  check grep -q "$opt must be 0 or 1" <<<"$out"
done
name="config: a misspelt option in an #if is caught by -Wundef"
printf '#include <qlight/config.h>\n#if QL_CONFIG_WIDE_MULL\n#endif\n' > "$dir/typo.c"
check bash -c "! $cc -std=c99 -Wundef -Werror -Iinclude -c '$dir/typo.c' -o '$dir/t.o' 2>/dev/null"
echo "qtest: $passed passed, $failed failed"
exit $fail
