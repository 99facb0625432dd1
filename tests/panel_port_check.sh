#!/usr/bin/env bash
# tests/panel_port_check.sh DEMO_V1 DEMO_V2 - exit paths and bad input of
# qlight-panel without hardware: --emulate, and the hardware path through
# tests/panel_shim.c (LD_PRELOAD: SPI ioctls on a regular file, and for the
# v1 demo, which links libgpiod dynamically, a fake libgpiod v1 whose chip is
# "fake").  Prints a qtest line.
set -u
BUILD=${BUILD:-build}
CC=${CC:-gcc}
v1=$1; v2=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
spi_so=$tmp/spishim.so; gpio_so=$tmp/gpioshim.so
$CC -std=gnu99 -O1 -shared -fPIC -o "$spi_so" tests/panel_shim.c -ldl &&
  $CC -std=gnu99 -O1 -DSHIM_GPIOD -shared -fPIC -o "$gpio_so" tests/panel_shim.c -ldl ||
  { echo "qtest: 0 passed, 1 failed"; exit 1; }
pass=0; fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; shift; for l in "$@"; do echo "     $l"; done; fail=$((fail + 1)); }
: > "$tmp/spi"
hw=(--spi "$tmp/spi" --gpiochip fake --dc 25 --reset 27 --backlight 18)
# run_hw ARGS...: the v1 demo on the fake chip; sets rc, out, err, trace.
run_hw() {
  rm -f "$tmp/trace"
  SHIM_TRACE=$tmp/trace SHIM_DC=25 LD_PRELOAD=$gpio_so timeout 30 "$v1" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?; out=$(cat "$tmp/out"); err=$(cat "$tmp/err"); trace=$(tr '\n' ' ' < "$tmp/trace" 2>/dev/null)
}
dark_end='set 18 0 cmd 28 cmd 10 release 25 release 27 release 18 close '

# 1. SIGPIPE (the reader of stdout went away) stops the demo like SIGINT.
for demo in "$v1" "$v2"; do
  n="$(basename "$demo"): SIGPIPE on stdout stops cleanly (exit 0, PPM written)"
  rm -f "$tmp/p.ppm"
  timeout 30 "$demo" --emulate "$tmp/p.ppm" --frames 0 2>"$tmp/err" | head -1 >/dev/null
  rc=${PIPESTATUS[0]}
  if [ "$rc" -eq 0 ] && [ -s "$tmp/p.ppm" ]; then ok "$n"; else bad "$n" "exit $rc" "$(cat "$tmp/err")"; fi
done
rm -f "$tmp/trace"
SHIM_TRACE=$tmp/trace SHIM_DC=25 LD_PRELOAD=$gpio_so timeout 30 "$v1" "${hw[@]}" --frames 0 2>"$tmp/err" | head -1 >/dev/null
rc=${PIPESTATUS[0]}; trace=$(tr '\n' ' ' < "$tmp/trace")
n="SIGPIPE on the hardware path: backlight off, DISPOFF, SLPIN, lines released"
if [ "$rc" -eq 0 ] && [[ "$trace" == *"$dark_end" ]]; then ok "$n"; else bad "$n" "exit $rc" "trace ends: ${trace: -120}"; fi

# 2. A failed shutdown is an error.
run_hw "${hw[@]}" --frames 1 --quiet
n="a normal run ends dark (exit 0)"
if [ "$rc" -eq 0 ] && [[ "$trace" == *"$dark_end" ]]; then ok "$n"; else bad "$n" "exit $rc" "$err"; fi
SHIM_FAIL_LINE=18 SHIM_FAIL_VALUE=0 SHIM_FAIL_NTH=2 run_hw "${hw[@]}" --frames 1 --quiet
n="backlight off failing at shutdown: exit 1 with the message"
if [ "$rc" -eq 1 ] && [[ "$err" == *"putting the panel to sleep: setting backlight: Input/output error"* ]]; then ok "$n"
else bad "$n" "exit $rc" "$err"; fi
SHIM_FAIL_CMD=0x10 run_hw "${hw[@]}" --frames 1 --quiet
n="SLPIN failing at shutdown: exit 1 with the message"
if [ "$rc" -eq 1 ] && [[ "$err" == *"putting the panel to sleep: "*"SPI transfer failed: Input/output error"* ]]; then ok "$n"
else bad "$n" "exit $rc" "$err"; fi

# 3. Numbers are decimal.
run_hw --spi "$tmp/spi" --gpiochip fake --dc 025 --frames 1 --quiet
n="--dc 025 is line 25"
if [ "$rc" -eq 0 ] && [[ "$trace" == *"release 25 close"* ]]; then ok "$n"; else bad "$n" "exit $rc" "$err" "$trace"; fi
for demo in "$v1" "$v2"; do
  b=$(basename "$demo")
  out=$("$demo" --emulate "$tmp/p.ppm" --frames 010 --speed 032000000 2>&1); rc=$?
  n="$b: --frames 010 renders 10 frames, --speed 032000000 is 32 MHz"
  if [ "$rc" -eq 0 ] && [[ "$out" == *" 10 frames in "* ]] && [[ "$out" == *" 32000000 Hz mode 0"* ]]; then ok "$n"
  else bad "$n" "exit $rc" "$out"; fi
  for arg in "--frames 0x10" "--dc 0x19" "--rotation +1" "--band-lines 1e1" "--frames ' 5'" "--frames -0"; do
    eval "set -- $arg"
    out=$(timeout 10 "$demo" --emulate "$tmp/p.ppm" --frames 1 "$@" 2>&1); rc=$?
    n="$b: $arg refused (exit 2, 'decimal')"
    if [ "$rc" -eq 2 ] && [[ "$out" == *"$1 $2: want a decimal number"* ]]; then ok "$n"; else bad "$n" "exit $rc" "$(echo "$out" | head -2)"; fi
  done
done

# 4. An unknown scene is bad usage, found before any device is opened.
for demo in "$v1" "$v2"; do
  out=$("$demo" --scene nope --spi "$tmp/missing" --dc 1 2>&1); rc=$?
  n="$(basename "$demo"): --scene nope: exit 2 before opening the SPI device"
  if [ "$rc" -eq 2 ] && [[ "$out" == *"unknown scene 'nope'"* ]] && [[ "$out" != *missing* ]]; then ok "$n"
  else bad "$n" "exit $rc" "$(echo "$out" | head -2)"; fi
done

# 5. A chip name with '/' is a path (v1 and v2 alike).
: > "$tmp/notchip"
for demo in "$v1" "$v2"; do
  b=$(basename "$demo")
  out=$(LD_PRELOAD=$spi_so "$demo" --spi "$tmp/spi" --gpiochip "$tmp/notchip" --dc 1 2>&1); rc=$?
  n="$b: --gpiochip FILE that is no chip: says so, not ENOENT"
  if [ "$rc" -eq 1 ] && [[ "$out" == *"$tmp/notchip is not a GPIO chip"* ]] && [[ "$out" != *"No such file"* ]]; then ok "$n"
  else bad "$n" "exit $rc" "$out"; fi
  out=$(LD_PRELOAD=$spi_so "$demo" --spi "$tmp/spi" --gpiochip "$tmp/nochip" --dc 1 2>&1); rc=$?
  n="$b: --gpiochip MISSING-PATH: missing"
  if [ "$rc" -eq 1 ] && [[ "$out" == *"no GPIO chip '$tmp/nochip' ($tmp/nochip missing)"* ]]; then ok "$n"
  else bad "$n" "exit $rc" "$out"; fi
done

# 7. The whole SPI path in transfer errors.
long=$tmp/a-directory-with-a-rather-long-name/and-another-one-below-it
mkdir -p "$long"; : > "$long/spidev-file"
SHIM_FAIL_MSG=3 run_hw --spi "$long/spidev-file" --gpiochip fake --dc 25 --frames 1 --quiet
n="a transfer error names the whole SPI path (${#long} + 12 characters)"
if [ "$rc" -eq 1 ] && [[ "$err" == *"$long/spidev-file: SPI transfer failed: Input/output error"* ]]; then ok "$n"
else bad "$n" "exit $rc" "$err"; fi

# 8. Incomplete output is an error, and outputs are checked before starting.
for demo in "$v1" "$v2"; do
  b=$(basename "$demo")
  rm -f "$tmp/p.ppm" "$tmp/f.bin" "$tmp/l.bin"
  out=$(SHIM_RAISE_INT=1 LD_PRELOAD=$spi_so "$demo" --emulate "$tmp/p.ppm" --dump-frame "$tmp/f.bin" \
        --dump-last "$tmp/l.bin" --frames 5 2>&1); rc=$?
  n="$b: SIGINT before the first frame: exit 1, no half PPM or dumps, says so"
  if [ "$rc" -eq 1 ] && [ ! -e "$tmp/p.ppm" ] && [ ! -e "$tmp/f.bin" ] && [ ! -e "$tmp/l.bin" ] \
     && [[ "$out" == *"stopped by SIGINT before the first frame was complete: $tmp/p.ppm, $tmp/f.bin and $tmp/l.bin not written"* ]]; then ok "$n"
  else bad "$n" "exit $rc" "$out"; fi
  if [ -w /dev/full ]; then
    "$demo" --emulate "$tmp/p.ppm" --frames 1 >/dev/full 2>"$tmp/err"; rc=$?
    n="$b: stdout on /dev/full: exit 1 with the message"
    if [ "$rc" -eq 1 ] && grep -q "writing to stdout: No space left on device" "$tmp/err"; then ok "$n"; else bad "$n" "exit $rc" "$(cat "$tmp/err")"; fi
  fi
  for o in --emulate --dump-frame --dump-last; do
    out=$(timeout 10 "$demo" --emulate "$tmp/p.ppm" $o "$tmp/nodir/x" --frames 100000 2>&1); rc=$?
    n="$b: $o in a missing directory: exit 1 before rendering"
    if [ "$rc" -eq 1 ] && [ "$out" = "qlight-panel: cannot create $tmp/nodir/x: No such file or directory" ]; then ok "$n"
    else bad "$n" "exit $rc" "$out"; fi
  done
  out=$("$demo" --spi "$tmp/missing" --dc 1 --dump-last "$tmp/nodir/x" 2>&1); rc=$?
  n="$b: hardware path: the dump file is checked before the SPI device is opened"
  if [ "$rc" -eq 1 ] && [ "$out" = "qlight-panel: cannot create $tmp/nodir/x: No such file or directory" ]; then ok "$n"
  else bad "$n" "exit $rc" "$out"; fi
done

# Outputs created by the check are removed again when setup fails, and a
# file size limit is an error, not a kill (SIGXFSZ ignored).
for demo in "$v1" "$v2"; do
  b=$(basename "$demo")
  rm -f "$tmp/d.bin" "$tmp/l.bin"
  out=$("$demo" --spi "$tmp/missing" --dc 1 --dump-frame "$tmp/d.bin" --dump-last "$tmp/l.bin" 2>&1); rc=$?
  n="$b: the SPI device cannot be opened: exit 1, the dump files it created removed"
  if [ "$rc" -eq 1 ] && [ ! -e "$tmp/d.bin" ] && [ ! -e "$tmp/l.bin" ]; then ok "$n"
  else bad "$n" "exit $rc" "$out" "$(ls -l "$tmp/d.bin" "$tmp/l.bin" 2>&1)"; fi
  rm -f "$tmp/g.ppm"
  out=$(ulimit -f 10; exec "$demo" --emulate "$tmp/g.ppm" --frames 1 --quiet 2>&1); rc=$?
  n="$b: --emulate under ulimit -f 10: exit 1 with the reason, not killed by SIGXFSZ"
  if [ "$rc" -eq 1 ] && [[ "$out" == *"File too large"* ]]; then ok "$n"; else bad "$n" "exit $rc" "$out"; fi
done

# Minor: a character device or file that is not spidev.
for demo in "$v1" "$v2"; do
  b=$(basename "$demo")
  out=$("$demo" --spi /dev/null --dc 1 2>&1); rc=$?
  n="$b: --spi /dev/null: not a spidev device"
  if [ "$rc" -eq 1 ] && [[ "$out" == *"/dev/null is not a spidev device"* ]]; then ok "$n"; else bad "$n" "exit $rc" "$out"; fi
  out=$("$demo" --spi "$tmp/spi" --dc 1 2>&1); rc=$?
  n="$b: --spi REGULAR-FILE: not a spidev device"
  if [ "$rc" -eq 1 ] && [[ "$out" == *"$tmp/spi is not a spidev device"* ]]; then ok "$n"; else bad "$n" "exit $rc" "$out"; fi
done

echo "qtest: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
