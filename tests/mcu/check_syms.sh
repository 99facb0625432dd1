#!/usr/bin/env bash
# tests/mcu/check_syms.sh NM ARCHIVE-OR-OBJECT...
#
# The library for armv6-m must pull in no libc function beyond the four a
# compiler emits for struct copies, no floating-point helper and no 64-bit
# helper.  Lists every symbol the given objects leave undefined (defined by
# none of them) and fails on any that is not on the allow list below.
# Prints what it found, so a failure says which symbol and which object.
set -u
[ $# -ge 2 ] || { echo "usage: $0 NM FILE..." >&2; exit 2; }
nm=$1; shift

# Allowed: memory functions (and their AEABI forms), 32-bit division,
# Thumb-1 switch tables, count-leading-zeros.  Nothing else.
allow='^(memcpy|memset|memmove|memcmp'
allow+='|__aeabi_memcpy[48]?|__aeabi_memmove[48]?|__aeabi_memset[48]?|__aeabi_memclr[48]?'
allow+='|__aeabi_uidiv|__aeabi_uidivmod|__aeabi_idiv|__aeabi_idivmod'
allow+='|__gnu_thumb1_case_(sqi|uqi|shi|uhi|si)'
allow+='|__clzsi2)$'

defined=$(mktemp); undef=$(mktemp)
trap 'rm -f "$defined" "$undef"' EXIT
for f in "$@"; do
  [ -f "$f" ] || { echo "check_syms: no such file: $f"; exit 2; }
  "$nm" --defined-only "$f" 2>/dev/null | awk 'NF >= 3 && $2 ~ /[TDBRCWVtdbr]/ {print $3}' >> "$defined"
  # "object: symbol" for each undefined reference
  "$nm" -A -u "$f" 2>/dev/null | awk '{print $NF "\t" $1}' >> "$undef"
done
sort -u -o "$defined" "$defined"
bad=0; seen=""
while IFS=$'\t' read -r sym where; do
  grep -qxF "$sym" "$defined" && continue
  if [[ $sym =~ $allow ]]; then
    case " $seen " in *" $sym "*) ;; *) seen+=" $sym" ;; esac
  else
    echo "check_syms: FORBIDDEN $sym (referenced by ${where%:})"
    bad=1
  fi
done < <(sort -u "$undef")
echo "check_syms: $* -> allowed undefined:${seen:- none}"
if [ $bad -ne 0 ]; then
  echo "check_syms: FAIL (not freestanding-clean for armv6-m)"
  exit 1
fi
echo "check_syms: ok (no libc call beyond mem*, no float or 64-bit helper)"
