#!/usr/bin/env bash
# qlight.h: "qlight never allocates and keeps no mutable state ... its tables
# are const".  Every object of the library has empty .data and .bss (any
# non-const static would land there), and nothing references malloc/free.
set -u
lib=${1:-build/libqlight.a}
[ -f "$lib" ] || { echo "FAIL: no $lib"; exit 1; }
bad=$(size -A "$lib" | awk '/^[^ ]+\.o|^[a-z_]+\.o/ {obj = $1} /^\.(data|bss)/ && $2 > 0 {print obj ": " $1 " " $2 " bytes"}')
alloc=$(nm -u "$lib" | grep -E '\b(malloc|calloc|realloc|free)\b' || true)
if [ -n "$bad" ] || [ -n "$alloc" ]; then
  echo "FAIL: mutable state or allocation in the library:"; echo "$bad"; echo "$alloc"; exit 1
fi
echo "no-state: every object of $lib has empty .data and .bss and no allocator reference"
