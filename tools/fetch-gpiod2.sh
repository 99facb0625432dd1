#!/usr/bin/env bash
# tools/fetch-gpiod2.sh [DEST] - libgpiod v2 (Debian 13 "trixie" libgpiod-dev
# 2.2.1 + libgpiod3) unpacked into a build-local prefix, default
# build/gpiod2, for building and testing the Linux port's libgpiod v2
# backend on Debian 12 (whose own libgpiod-dev is 1.6.3).
#
# The system's apt setup is untouched: apt-get runs with a temporary sources
# list (trixie only) and a temporary lists directory, downloads the two .debs
# with `apt-get download`, and `dpkg -x` unpacks them; nothing is installed.
# The unpacked tree gets a relocated libgpiod.pc, so
#   PKG_CONFIG_PATH=DEST/pkgconfig pkg-config --atleast-version=2.0 libgpiod
# selects it.  Idempotent: a complete DEST (DEST/.complete) is left alone.
set -euo pipefail
DEST=${1:-build/gpiod2}
mkdir -p "$DEST"
DEST=$(cd "$DEST" && pwd)
if [ -f "$DEST/.complete" ] && [ -f "$DEST/pkgconfig/libgpiod.pc" ]; then exit 0; fi

SUITE=${GPIOD2_SUITE:-trixie}
MIRROR=${GPIOD2_MIRROR:-http://deb.debian.org/debian}
KEYRING=/usr/share/keyrings/debian-archive-keyring.gpg
work=$(mktemp -d "${TMPDIR:-/tmp}/qlight-gpiod2.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lists/partial" "$work/parts" "$work/debs" "$work/cache/archives/partial"
echo "deb [signed-by=$KEYRING] $MIRROR $SUITE main" > "$work/sources.list"
APT=(apt-get -q
  -o "Dir::Etc::SourceList=$work/sources.list"
  -o "Dir::Etc::SourceParts=$work/parts"
  -o "Dir::State::Lists=$work/lists"
  -o "Dir::Cache=$work/cache"
  -o "Dir::Cache::pkgcache=" -o "Dir::Cache::srcpkgcache="
  -o "APT::Get::List-Cleanup=0")
echo "fetch-gpiod2: apt-get update ($SUITE, private lists in $work)"
if ! "${APT[@]}" update >"$work/update.log" 2>&1; then
  cat "$work/update.log" >&2
  echo "fetch-gpiod2: cannot read the $SUITE package lists from $MIRROR (network? keyring $KEYRING?)" >&2
  exit 1
fi
(cd "$work/debs" && "${APT[@]}" download libgpiod-dev libgpiod3) >"$work/dl.log" 2>&1 || {
  cat "$work/dl.log" >&2; echo "fetch-gpiod2: apt-get download failed" >&2; exit 1; }
rm -rf "$DEST.new"
mkdir -p "$DEST.new"
for d in "$work"/debs/*.deb; do
  echo "fetch-gpiod2: unpacking $(basename "$d")"
  dpkg -x "$d" "$DEST.new/root"
done
pc=$(find "$DEST.new/root" -name libgpiod.pc | head -n 1)
[ -n "$pc" ] || { echo "fetch-gpiod2: libgpiod.pc not found in the packages" >&2; exit 1; }
mkdir -p "$DEST.new/pkgconfig"
sed "s|^prefix=.*|prefix=$DEST/root/usr|" "$pc" > "$DEST.new/pkgconfig/libgpiod.pc"
ver=$(PKG_CONFIG_PATH="$DEST.new/pkgconfig" pkg-config --modversion libgpiod 2>/dev/null || true)
case "$ver" in
  2.*) ;;
  *) echo "fetch-gpiod2: unpacked libgpiod has version '$ver', want >= 2.0" >&2; exit 1 ;;
esac
# Swap in atomically; the .pc names the final path.
rm -rf "$DEST"
mv "$DEST.new" "$DEST"
echo "$ver" > "$DEST/.complete"
echo "fetch-gpiod2: libgpiod $ver in $DEST (PKG_CONFIG_PATH=$DEST/pkgconfig)"
