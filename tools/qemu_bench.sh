#!/usr/bin/env bash
# qemu_bench.sh — Cortex-M4 instruction counts of the firmware under QEMU: runs
# compass-bench.elf (targets/mps2-an386/bench_main.c) with -icount shift=0 on one replay
# and prints its per-app_poll statistics (stderr of the image).
#   tools/qemu_bench.sh [--elf ELF] -- compass-sim arguments (--log LOG [--script S] ...)
set -euo pipefail
elf=build/qemu/targets/mps2-an386/compass-bench.elf
if [ "${1:-}" = "--elf" ]; then elf="$2"; shift 2; fi
[ "${1:-}" = "--" ] && shift
cfg="enable=on,target=native,arg=compass-bench"
for a in "$@"; do
    case "$a" in *[!A-Za-z0-9._/:+-]*) echo "qemu_bench.sh: use plain paths ($a)" >&2; exit 64;; esac
    cfg+=",arg=$a"
done
# The per-poll trace lines ("T ...", for tests/qemu/cadence_test.py) only with
# QEMU_BENCH_TRACE=1.
if [ "${QEMU_BENCH_TRACE:-0}" = 1 ]; then
    exec qemu-system-arm -M mps2-an386 -icount shift=0 -nographic -monitor none -serial none \
        -semihosting-config "$cfg" -kernel "$elf" </dev/null
fi
exec qemu-system-arm -M mps2-an386 -icount shift=0 -nographic -monitor none -serial none \
    -semihosting-config "$cfg" -kernel "$elf" </dev/null 2> >(grep -v '^T ' >&2)
