#!/usr/bin/env bash
# tests/test_ppm.sh [SIM] - the simulator's files as netpbm reads them, and
# its command-line errors.
#
# Every PPM the simulator writes (each format, dither, the double reference,
# the --diff heat map, turntable frames) must be read by netpbm: `pamfile`
# must report "PPM raw, W by H  maxval 255" and `ppmtoppm` must read the
# whole raster.  Bad command lines must exit with status 2 and a message that
# names the flag and the accepted values; an unwritable output exits 1.
# Prints "qtest: P passed, F failed" like the C tests.
set -u
SIM=${1:-build/qlight-sim}
pass=0; fail=0
tmp=$(mktemp -d /tmp/qlight-test-ppm-sh.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

ok()  { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }

for tool in pamfile ppmtoppm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "FAIL netpbm's $tool is not installed (tools/deps.sh test)"
    echo "qtest: 0 passed, 1 failed"; exit 1
  fi
done
if [ ! -x "$SIM" ]; then
  echo "FAIL $SIM not built"; echo "qtest: 0 passed, 1 failed"; exit 1
fi

# netpbm reads FILE as a W x H P6 image with maxval 255
check_ppm() {  # name file W H
  local info
  info=$(pamfile "$2" 2>&1)
  if [ "$info" != "$2:	PPM raw, $3 by $4  maxval 255" ]; then
    bad "$1: pamfile says '$info'"; return
  fi
  if ! ppmtoppm < "$2" > /dev/null 2> "$tmp/err"; then
    bad "$1: ppmtoppm cannot read the raster: $(cat "$tmp/err")"; return
  fi
  ok "$1: pamfile: PPM raw, $3 by $4  maxval 255; ppmtoppm reads the raster"
}

render() {  # name W H args...
  local name=$1 w=$2 h=$3; shift 3
  if ! "$SIM" "$@" > "$tmp/out" 2>&1; then
    bad "$name: $SIM $* failed: $(cat "$tmp/out")"; return 1
  fi
  return 0
}

render "rgb888 sphere" 64 48 --scene sphere --size 64x48 -o "$tmp/a.ppm" &&
  check_ppm "rgb888 sphere" "$tmp/a.ppm" 64 48
render "rgb565 dither torus" 40 30 --scene torus --size 40x30 --format rgb565 --dither --band-lines 7 -o "$tmp/b.ppm" &&
  check_ppm "rgb565 dither torus" "$tmp/b.ppm" 40 30
render "gray8 cube" 33 17 --scene cube --size 33x17 --format gray8 --shading gouraud -o "$tmp/c.ppm" &&
  check_ppm "gray8 cube" "$tmp/c.ppm" 33 17
render "teapot reference" 48 36 --scene teapot --size 48x36 --reference --specular blinn -o "$tmp/d.ppm" &&
  check_ppm "teapot reference" "$tmp/d.ppm" 48 36
if render "teapot prepared" 48 36 --scene teapot --size 48x36 --prepared -o "$tmp/p.ppm" &&
   check_ppm "teapot prepared" "$tmp/p.ppm" 48 36; then
  if grep -q ' prepared in ' "$tmp/out"; then ok "--prepared is reported in the summary line"
  else bad "--prepared: the summary line does not say prepared: $(cat "$tmp/out")"; fi
fi
if render "diff heat map" 50 50 --scene sphere --size 50x50 --diff "$tmp/heat.ppm" -o "$tmp/e.ppm"; then
  check_ppm "diff: image" "$tmp/e.ppm" 50 50
  check_ppm "diff: heat map" "$tmp/heat.ppm" 50 50
  if grep -Eq 'max [0-9]+, mean [0-9.]+, PSNR [0-9.inf]+ dB' "$tmp/out"; then
    ok "diff prints max, mean and PSNR: $(grep -o 'max .*' "$tmp/out" | head -n 1)"
  else
    bad "diff output lacks max/mean/PSNR: $(cat "$tmp/out")"
  fi
fi
if render "turntable" 20 20 --scene torus --size 20x20 --frames 3 -o "$tmp/spin-%02d.ppm"; then
  for k in 00 01 02; do check_ppm "turntable frame $k" "$tmp/spin-$k.ppm" 20 20; done
  if cmp -s "$tmp/spin-00.ppm" "$tmp/spin-01.ppm"; then bad "turntable: frames 0 and 1 are identical"
  else ok "turntable: frames differ"; fi
fi
# an image on stdout carries nothing else: the status lines go to stderr
stdout_image() {  # name W H COMMENT args...  (COMMENT: the header's comment line)
  local name=$1 w=$2 h=$3 comment=$4; shift 4
  if ! "$SIM" "$@" > "$tmp/stdout.ppm" 2> "$tmp/stderr"; then
    bad "$name: $SIM $* failed: $(cat "$tmp/stderr")"; return 1
  fi
  check_ppm "$name: stdout" "$tmp/stdout.ppm" "$w" "$h"
  local size want=$(( $(printf 'P6\n# %s\n%d %d\n255\n' "$comment" "$w" "$h" | wc -c) + w * h * 3 ))
  size=$(wc -c < "$tmp/stdout.ppm")
  if [ "$size" -eq "$want" ]; then ok "$name: stdout holds the image only ($size bytes)"
  else bad "$name: stdout holds $size bytes, the image $want: $(grep -a wrote "$tmp/stdout.ppm")"; fi
}
stdout_image "-o -" 16 12 qlight-sim --scene cube --size 16x12 -o -
if stdout_image "--diff -" 16 12 "qlight-sim |fixed - reference|" --scene sphere --size 16x12 \
     --diff - -o "$tmp/dimg.ppm"; then
  check_ppm "--diff -: image" "$tmp/dimg.ppm" 16 12
  if grep -q 'PSNR' "$tmp/stderr"; then ok "--diff -: statistics on stderr"
  else bad "--diff -: no statistics on stderr: $(cat "$tmp/stderr")"; fi
fi

# an OBJ file (quads, CRLF line ends, no normals) drawn in the teapot's frame
printf 'v -1 -1 -1\r\nv 1 -1 -1\r\nv 1 1 -1\r\nv -1 1 -1\r\nv -1 -1 1\r\nv 1 -1 1\r\nv 1 1 1\r\nv -1 1 1\r\nf 1 4 3 2\r\nf 5 6 7 8\r\nf 1 2 6 5\r\nf 3 4 8 7\r\nf 2 3 7 6\r\nf 1 5 8 4\r\n' > "$tmp/cube.obj"
render "obj cube" 40 30 --obj "$tmp/cube.obj" --size 40x30 --shading flat -o "$tmp/o.ppm" &&
  check_ppm "obj cube" "$tmp/o.ppm" 40 30
printf 'v 0 0 0\nv 1 0 0\nf 1 2 3\n' > "$tmp/bad.obj"

# band height must not change a pixel
if render "bands 1" 30 20 --scene teapot --size 30x20 --band-lines 1 -o "$tmp/b1.ppm" &&
   render "bands 64" 30 20 --scene teapot --size 30x20 --band-lines 64 -o "$tmp/b64.ppm"; then
  if cmp -s "$tmp/b1.ppm" "$tmp/b64.ppm"; then ok "--band-lines 1 and 64 give the same file"
  else bad "--band-lines 1 and 64 differ"; fi
fi

# ---- errors: exit status and message text
expect_err() {  # status "text" args...
  local want=$1 text=$2 rc args; shift 2
  args="$*"; [ ${#args} -le 200 ] || args="${args:0:200}..."
  "$SIM" "$@" > "$tmp/out" 2>&1; rc=$?
  if [ "$rc" -ne "$want" ]; then
    bad "'$args': exit $rc, want $want ($(head -c 300 "$tmp/out"))"
  elif ! grep -qF -- "$text" "$tmp/out"; then
    bad "'$args': message '$(head -c 300 "$tmp/out")' lacks '$text'"
  else
    ok "'$args' -> exit $want: $(head -n 1 "$tmp/out" | head -c 300)"
  fi
}
expect_err 2 "--shading: unknown value 'glossy' (accepted: flat, gouraud, phong)" --shading glossy
expect_err 2 "--format: unknown value 'bgr' (accepted: rgb565, rgb888, gray8)" --format bgr
expect_err 2 "--specular: unknown value 'cook' (accepted: phong, blinn)" --specular cook
expect_err 2 "--scene: unknown scene 'moon' (accepted: sphere, teapot, torus, cube)" --scene moon
expect_err 2 "--size: '320' is not WxH (e.g. 320x240)" --size 320
expect_err 2 "--size: '10x10x10' is not WxH (e.g. 320x240)" --size 10x10x10
expect_err 2 "--size: '10x' is not WxH (e.g. 320x240)" --size 10x
expect_err 2 "--size: ' 5x+5' is not WxH (e.g. 320x240)" --size ' 5x+5'
expect_err 2 "--size: '5x 5' is not WxH (e.g. 320x240)" --size '5x 5'
expect_err 2 "--size: '-5x5' is not WxH (e.g. 320x240)" --size '-5x5'
expect_err 2 "--size: '99999999999999999999x1' is out of range (width and height 1..4096)" --size 99999999999999999999x1
expect_err 2 "--size: 0x10 is out of range (width and height 1..4096)" --size 0x10
expect_err 2 "--band-lines: '0' is not a whole number in 1..32767" --band-lines 0
expect_err 2 "--frames: 'many' is not a whole number in 1..100000" --frames many
expect_err 2 "--frames 4: -o must be a pattern with one frame number conversion" --frames 4 -o "$tmp/x.ppm"
expect_err 2 "--frames 2: -o: the frame number's field width is too large (at most 99)" --frames 2 -o "$tmp/q%99999999999d.ppm"
expect_err 2 "--frames 2: --diff: the frame number's field width is too large" --frames 2 -o "$tmp/q%d.ppm" --diff "$tmp/d%0100d.ppm"
long=$(head -c 4100 /dev/zero | tr '\0' a)
expect_err 2 "-o: path too long (4105 bytes; at most 4095)" --size 8x8 -o "/tmp/$long"
expect_err 2 "--diff: path too long" --size 8x8 --diff "/tmp/$long" -o "$tmp/x.ppm"
expect_err 2 "-o: path too long: the name of frame 2 does not fit 4095 bytes" --frames 3 --size 8x8 -o "/${long:0:4000}%099d"
if ls "$tmp" | grep -q '^q'; then bad "a rejected frame pattern wrote files: $(ls "$tmp")"
else ok "rejected frame patterns and long paths write no file"; fi
expect_err 2 "--size needs a value" --size
expect_err 2 "-o - and --diff -: only one image can go to stdout" -o - --diff -
expect_err 2 "unknown option '--bogus'" --bogus
expect_err 2 "unexpected argument 'teapot'" teapot
expect_err 1 "cannot create: No such file or directory" --size 8x8 -o /nonexistent-dir/x/y.ppm
# a bad --diff or -o fails before anything is rendered, written or reported
expect_err 1 "--diff '': cannot create: empty file name" --size 8x8 --diff '' -o "$tmp/n1.ppm"
expect_err 1 "$tmp: cannot create: Is a directory" --size 8x8 --diff "$tmp" -o "$tmp/n2.ppm"
expect_err 1 "$tmp: cannot create: Is a directory" --size 8x8 -o "$tmp"
if [ -e "$tmp/n1.ppm" ] || [ -e "$tmp/n2.ppm" ] || grep -q wrote "$tmp/out"; then
  bad "a bad --diff still wrote the image: $(ls "$tmp"/n?.ppm 2>&1)"
else ok "a bad --diff writes and reports nothing"; fi
expect_err 1 "$tmp: read error: Is a directory" --obj "$tmp"
# a long path is shortened in the message, the reason survives
d200=$(head -c 200 /dev/zero | tr '\0' d)
longdir=$tmp/$d200/$d200/$d200
expect_err 1 "/none.obj: cannot open: No such file or directory" --obj "$longdir/none.obj"
# a write cut short (file size limit: EFBIG, not SIGXFSZ) leaves no partial file
(ulimit -f 1; exec "$SIM" --size 100x100 -o "$tmp/limit.ppm") > "$tmp/out" 2>&1; rc=$?
if [ "$rc" -eq 1 ] && grep -qF "$tmp/limit.ppm: write failed: File too large (incomplete file removed)" "$tmp/out" &&
   [ ! -e "$tmp/limit.ppm" ]; then ok "ulimit -f 1: exit 1, $(cat "$tmp/out"), no file left"
else bad "ulimit -f 1: exit $rc, '$(cat "$tmp/out")', file: $(ls -l "$tmp/limit.ppm" 2>&1)"; fi
(ulimit -f 1; exec "$SIM" --size 8x8 -o "$tmp/small.ppm" --diff "$tmp/limit.ppm") > "$tmp/out" 2>&1; rc=$?
if [ "$rc" -eq 0 ] && [ -s "$tmp/small.ppm" ]; then ok "ulimit -f 1: an 8x8 image still fits"
else bad "ulimit -f 1, 8x8: exit $rc, '$(cat "$tmp/out")'"; fi
# through a symbolic link or a second hard link the name is not removed (that
# would leave the truncated data behind the other name); the message says so
echo precious > "$tmp/target.ppm"; ln -s target.ppm "$tmp/sym.ppm"
(ulimit -f 1; exec "$SIM" --size 100x100 -o "$tmp/sym.ppm") > "$tmp/out" 2>&1; rc=$?
if [ "$rc" -eq 1 ] && [ -L "$tmp/sym.ppm" ] && ! grep -q "removed" "$tmp/out"; then
  ok "ulimit -f 1 through a symlink: exit 1, the link kept: $(cat "$tmp/out")"
else bad "symlink: exit $rc, '$(cat "$tmp/out")', $(ls -l "$tmp/sym.ppm" 2>&1)"; fi
echo precious > "$tmp/hard1.ppm"; ln "$tmp/hard1.ppm" "$tmp/hard2.ppm"
(ulimit -f 1; exec "$SIM" --size 100x100 -o "$tmp/hard1.ppm") > "$tmp/out" 2>&1; rc=$?
if [ "$rc" -eq 1 ] && [ -e "$tmp/hard1.ppm" ] && ! grep -q "removed" "$tmp/out"; then
  ok "ulimit -f 1 with a second hard link: exit 1, the name kept"
else bad "hard link: exit $rc, '$(cat "$tmp/out")'"; fi
expect_err 1 "/dev/full: write failed: No space left on device" --size 8x8 -o /dev/full
if [ -c /dev/full ]; then ok "/dev/full is still there"; else bad "/dev/full was removed"; fi
expect_err 1 "$tmp/none.obj" --obj "$tmp/none.obj"
expect_err 1 "$tmp/bad.obj:3: face index 3 out of range" --obj "$tmp/bad.obj"
"$SIM" --help > "$tmp/out" 2>&1 && grep -q -- "--band-lines N" "$tmp/out" && ok "--help lists the options" || bad "--help"

echo "qtest: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
