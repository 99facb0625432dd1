#!/usr/bin/env bash
# tests/linux-vm/run.sh [OUT] - the real-kernel test of the Linux panel port.
#
# Boots the kernel of Debian's current linux-image-amd64 (its ABI resolved
# now with apt-cache, not the host's uname -r) under qemu TCG with a busybox
# initramfs holding: configfs.ko from that kernel, gpio-sim.ko built out of
# tree from Debian's linux-source-6.1 against linux-headers-<ABI> (Debian 12
# kernels do not build gpio-sim), spisim.ko (tests/linux-vm/spisim.c, a
# recording SPI controller the kernel's own spidev binds to), the static
# demos $OUT/qlight-panel-v1 / -v2 (libgpiod 1.6.3 / 2.2.1) and
# $OUT/vmcheck, which runs them and checks the recording (see vmcheck.c).
# Downloads and builds are cached in OUT (default build/linux-vm).
#
# Prints the VM's check lines, then "linux-vm: PASS|FAIL ...", "P passed,
# F failed" and last "qtest: P passed, F failed"; exits non-zero on failure.
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=${1:-build/linux-vm}
mkdir -p "$OUT"; OUT=$(cd "$OUT" && pwd)
BUFSIZ=${QLVM_BUFSIZ:-4093}   # odd on purpose: the port must read it, not assume 4096
t0=$(date +%s)
die() { echo "linux-vm: FAIL: $*"; echo "0 passed, 1 failed"; echo "qtest: 0 passed, 1 failed"; exit 1; }
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo

ABI=$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/.*Depends: linux-image-\([0-9].*-amd64\)$/\1/p' | head -n 1)
[ -n "$ABI" ] || die "cannot resolve the kernel ABI of linux-image-amd64 (apt-get update?)"
echo "linux-vm: kernel ABI $ABI (host runs $(uname -r))"

for f in qlight-panel-v1 qlight-panel-v2 vmcheck; do
  [ -x "$OUT/$f" ] || die "$OUT/$f missing (make linux-vm-bins)"
done

# Headers for the module build.
if [ ! -e "/lib/modules/$ABI/build/Makefile" ]; then
  echo "linux-vm: installing linux-headers-$ABI"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "linux-headers-$ABI" >/dev/null \
    || die "cannot install linux-headers-$ABI"
fi

# The kernel image and its modules.
K=$OUT/kernel-$ABI
if [ ! -f "$K/.complete" ]; then
  rm -rf "$K" "$OUT/dl"; mkdir -p "$OUT/dl"
  (cd "$OUT/dl" && apt-get download -q "linux-image-$ABI" >/dev/null 2>&1) || die "apt-get download linux-image-$ABI failed"
  dpkg -x "$OUT"/dl/linux-image-"$ABI"_*.deb "$K" || die "dpkg -x of the kernel failed"
  rm -rf "$OUT/dl"; touch "$K/.complete"
fi
VMLINUZ=$K/boot/vmlinuz-$ABI
CONFIGFS=$(find "$K/lib/modules/$ABI" -name 'configfs.ko*' | head -n 1)
[ -f "$VMLINUZ" ] && [ -n "$CONFIGFS" ] || die "kernel or configfs.ko missing in $K"

# gpio-sim sources from linux-source-6.1 (tools/deps.sh vm installs it).
SRC_TAR=/usr/src/linux-source-6.1.tar.xz
S=$OUT/gpio-sim-src
if [ ! -f "$S/.complete" ]; then
  [ -f "$SRC_TAR" ] || die "$SRC_TAR missing (tools/deps.sh vm installs linux-source-6.1)"
  rm -rf "$S"; mkdir -p "$S"
  echo "linux-vm: extracting gpio-sim from $SRC_TAR"
  xz -dc -T0 "$SRC_TAR" | tar -x -C "$S" --strip-components=1 \
    linux-source-6.1/drivers/gpio/gpio-sim.c linux-source-6.1/drivers/gpio/gpiolib.h \
    linux-source-6.1/kernel/irq/irq_sim.c || die "cannot extract gpio-sim sources"
  touch "$S/.complete"
fi

# Modules: gpio-sim (6.1 does not export irq_to_desc, so irq_sim.c uses the
# exported generic_handle_irq_safe instead) and spisim.
M=$OUT/mod-$ABI
mkdir -p "$M"
cp -p "$S/drivers/gpio/gpio-sim.c" "$M/gpio-sim-core.c.new"
cp -p "$S/drivers/gpio/gpiolib.h" "$M/gpiolib.h.new"
sed 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq_safe(irqnum);/' "$S/kernel/irq/irq_sim.c" > "$M/irq_sim.c.new"
grep -q 'generic_handle_irq_safe(irqnum)' "$M/irq_sim.c.new" || die "irq_sim.c patch did not apply"
cp "$HERE/spisim.c" "$M/spisim.c.new"; cp "$HERE/Kbuild" "$M/Kbuild.new"
for f in gpio-sim-core.c gpiolib.h irq_sim.c spisim.c Kbuild; do
  if cmp -s "$M/$f.new" "$M/$f"; then rm "$M/$f.new"; else mv "$M/$f.new" "$M/$f"; fi
done
echo "linux-vm: building gpio-sim.ko and spisim.ko against linux-headers-$ABI"
make -s -C "/lib/modules/$ABI/build" M="$M" modules >"$M/build.log" 2>&1 || { cat "$M/build.log"; die "module build failed"; }

# The initramfs.
I=$OUT/initramfs
rm -rf "$I"; mkdir -p "$I"/{bin,proc,sys,dev,tmp,etc,lib/modules}
cp /bin/busybox "$I/bin/" || die "busybox missing (tools/deps.sh vm)"
for a in sh mount mkdir echo cat ls poweroff insmod grep dmesg sed head sleep; do ln -s busybox "$I/bin/$a"; done
case "$CONFIGFS" in *.xz) xz -dc "$CONFIGFS" > "$I/lib/modules/configfs.ko" ;; *) cp "$CONFIGFS" "$I/lib/modules/configfs.ko" ;; esac
cp "$M/gpio-sim.ko" "$M/spisim.ko" "$I/lib/modules/"
cp "$OUT/qlight-panel-v1" "$OUT/qlight-panel-v2" "$OUT/vmcheck" "$I/bin/"
cp "$HERE/init" "$I/init"; chmod +x "$I/init"
printf 'root:x:0:\nspi:x:123:\ngpio:x:124:\n' > "$I/etc/group"
(cd "$I" && find . | busybox cpio -o -H newc 2>/dev/null | gzip -1 > "$OUT/initramfs.gz") || die "cpio failed"

ACCEL=tcg
# One virtual CPU (QLVM_SMP to change it): with two, a clean-clone CI run on
# a 2-core host once hung in the guest (CPU 0's timer wakeups stopped, RCU
# stall, init soft-locked on CPU 1 until the 240 s timeout); one CPU passed
# every run, under two host busy loops too (18-19 s).
echo "linux-vm: booting (qemu $ACCEL, spidev.bufsiz=$BUFSIZ)"
tb=$(date +%s)
timeout 240 qemu-system-x86_64 -M q35 -accel $ACCEL -cpu max -smp ${QLVM_SMP:-1} -m 768 -nographic -no-reboot \
  -kernel "$VMLINUZ" -initrd "$OUT/initramfs.gz" \
  -append "console=ttyS0 quiet loglevel=4 panic=-1 rdinit=/init spidev.bufsiz=$BUFSIZ" > "$OUT/vm.log" 2>&1
qrc=$?
te=$(date +%s)
tr -d '\r' < "$OUT/vm.log" > "$OUT/vm.txt"
# The VM's check lines.
sed -n '/^vmcheck:/,/^QLVM done/p' "$OUT/vm.txt" | grep -v '^QLVM done'
line=$(grep -E '^qtest: [0-9]+ passed, [0-9]+ failed$' "$OUT/vm.txt" | tail -n 1)
p=0; f=0
if [ -n "$line" ]; then p=$(echo "$line" | awk '{print $2}'); f=$(echo "$line" | awk '{print $4}'); fi
grep -q '^QLVM done' "$OUT/vm.txt" || { echo "FAIL the VM did not finish (qemu exit $qrc); log: $OUT/vm.log"; tail -n 30 "$OUT/vm.txt"; f=$((f + 1)); }
grep -q '^QLVM FAIL' "$OUT/vm.txt" && { grep '^QLVM FAIL' "$OUT/vm.txt"; f=$((f + 1)); }
[ -n "$line" ] || { echo "FAIL no result from vmcheck"; f=$((f + 1)); }
if grep -q '^QLVM KERNEL_WARN: none' "$OUT/vm.txt"; then
  echo "ok   no kernel WARNING/BUG/Oops in dmesg"; p=$((p + 1))
else
  echo "FAIL kernel warnings in dmesg:"; sed -n '/^QLVM KERNEL_WARN/,/^QLVM done/p' "$OUT/vm.txt" | head -n 20; f=$((f + 1))
fi
echo "linux-vm: $( [ "$f" -eq 0 ] && echo PASS || echo FAIL ) ($ABI; VM $((te - tb)) s, total $((te - t0)) s; log $OUT/vm.log)"
# Both spellings of the count: .ci/run reads "N passed, N failed",
# tests/run.sh the qtest line (which comes last).
echo "$p passed, $f failed"
echo "qtest: $p passed, $f failed"
[ "$f" -eq 0 ]
