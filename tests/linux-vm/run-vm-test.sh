#!/usr/bin/env bash
# The ctest case `linux_vm`: fetch (or reuse) the Debian kernel, build the initramfs with
# the static test binaries, boot it under QEMU (TCG) and take its verdict.
#
#   run-vm-test.sh --cache DIR --work DIR --vm-check BIN --vcan-add BIN [--compass-linux BIN]
# Exit 0 pass, 1 fail, 77 skip (no QEMU, no network/kernel package: said on stderr).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cache="" work="" vm_check="" vcan_add="" compass=""
while [ $# -gt 0 ]; do
  case $1 in
    --cache) cache=$2;; --work) work=$2;; --vm-check) vm_check=$2;; --vcan-add) vcan_add=$2;;
    --compass-linux) compass=$2;;
    *) echo "run-vm-test: unknown argument $1" >&2; exit 2;;
  esac
  shift 2
done
[ -n "$cache" ] && [ -n "$work" ] && [ -n "$vm_check" ] && [ -n "$vcan_add" ] ||
  { echo "run-vm-test: --cache, --work, --vm-check and --vcan-add are required" >&2; exit 2; }
skip() { echo "run-vm-test: SKIP: $*" >&2; exit 77; }

command -v "${COMPASS_VM_QEMU:-qemu-system-x86_64}" >/dev/null ||
  skip "no qemu-system-x86_64 (scripts/setup-debian.sh installs qemu-system-x86)"
command -v busybox >/dev/null || skip "no busybox (scripts/setup-debian.sh installs busybox-static)"
command -v cpio >/dev/null || skip "no cpio (scripts/setup-debian.sh installs it)"

t0=$(date +%s.%N)
rc=0
kdir=$(bash "$here/fetch-kernel.sh" "$cache") || rc=$?
[ "$rc" -eq 0 ] || exit "$rc"   # 77 passes through as a skip, anything else fails
t1=$(date +%s.%N)
echo "run-vm-test: kernel $(cat "$kdir/package" | tr '\n' ' ')($(cat "$kdir/release"))"

mkdir -p "$work"
bins=("$vm_check" "$vcan_add")
require=""
if [ -n "$compass" ]; then
  # /init looks for /bin/compass-linux (the static build may be named compass-linux-static).
  cp "$compass" "$work/compass-linux"
  bins+=("$work/compass-linux")
  require="vmtest.require=compass-linux"
fi
bash "$here/make-initramfs.sh" "$kdir" "$work/initramfs.cpio.gz" "$here/vm-init.sh" "${bins[@]}"
t2=$(date +%s.%N)
rc=0
bash "$here/boot-vm.sh" "$kdir/vmlinuz" "$work/initramfs.cpio.gz" "$work/console.log" "$require" || rc=$?
t3=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" 'BEGIN {
  printf "run-vm-test: kernel fetch %.1f s, initramfs %.1f s, VM boot to result %.1f s, total %.1f s\n",
         b - a, c - b, d - c, d - a }'
exit "$rc"
