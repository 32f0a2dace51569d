#!/usr/bin/env bash
# Boots the test VM once and reads its verdict from the serial console.
#
#   boot-vm.sh KERNEL INITRD LOG [EXTRA_CMDLINE]
# Exit 0 when the console shows "VMTEST-RESULT: PASS", 1 on FAIL, on no result line or on
# the time limit (COMPASS_VM_TIMEOUT seconds, default 300: TCG on a busy 2-core machine).
set -euo pipefail
kernel=${1:?usage: boot-vm.sh KERNEL INITRD LOG [EXTRA_CMDLINE]}
initrd=${2:?}
log=${3:?}
extra=${4:-}
limit=${COMPASS_VM_TIMEOUT:-300}
qemu=${COMPASS_VM_QEMU:-qemu-system-x86_64}
rc=0
# panic=-1 with -no-reboot: a kernel panic ends QEMU at once instead of hanging.
timeout --kill-after=5 "$limit" "$qemu" -accel tcg -m 512 -smp 1 -nographic -no-reboot \
  -nodefaults -serial stdio -display none \
  -kernel "$kernel" -initrd "$initrd" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 $extra" </dev/null >"$log" 2>&1 || rc=$?
tr -d '\r' <"$log" | grep -o 'VMTEST.*' || true
if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then
  echo "boot-vm: no result within ${limit} s (log: $log)" >&2
  exit 1
fi
if tr -d '\r' <"$log" | grep -q 'VMTEST-RESULT: PASS'; then
  exit 0
fi
if ! tr -d '\r' <"$log" | grep -q 'VMTEST-RESULT:'; then
  echo "boot-vm: no result line (qemu exit $rc); last console lines:" >&2
  tail -20 "$log" >&2
fi
exit 1
