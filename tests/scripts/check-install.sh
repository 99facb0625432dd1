#!/usr/bin/env bash
# make install into a scratch DESTDIR, then build the README example against
# the installed tree through the generated qlight.pc.
set -eu
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
make --no-print-directory -s install DESTDIR="$dest" PREFIX=/usr >/dev/null
pc="$dest/usr/lib/pkgconfig/qlight.pc"
[ -f "$pc" ] || { echo "FAIL: no $pc"; exit 1; }
for h in qlight fix vec pow light config trig mat mesh raster frame draw panel; do
  [ -f "$dest/usr/include/qlight/$h.h" ] || { echo "FAIL: $h.h not installed"; exit 1; }
done
ver=$(PKG_CONFIG_SYSROOT_DIR="$dest" PKG_CONFIG_LIBDIR="$dest/usr/lib/pkgconfig" pkg-config --modversion qlight)
flags=$(PKG_CONFIG_SYSROOT_DIR="$dest" PKG_CONFIG_LIBDIR="$dest/usr/lib/pkgconfig" pkg-config --cflags --libs qlight)
echo "installed qlight $ver; pkg-config: $flags"
cc -std=c99 examples/minimal/shade.c $flags -o "$dest/shade"
"$dest/shade"
