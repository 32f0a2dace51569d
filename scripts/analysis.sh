#!/usr/bin/env bash
# Static analysis of the product code (calib/, firmware/, host-sim/replay/, hal/linux/), every finding
# an error: cppcheck (warning, performance, portability) and clang-tidy with the check set of
# .clang-tidy (the static analyzer, bugprone-*, cert-*; exclusions explained there). Needs
# build/host/compile_commands.json (the host preset, configured by scripts/test-all.sh).
# A finding that is a deliberate exception is suppressed in the source, at its line, with
# the reason (cppcheck-suppress / NOLINT) — none are needed today.
set -euo pipefail
cd "$(dirname "$0")/.."
src=(calib/src firmware/src host-sim/replay hal/linux)
cppcheck -q --enable=warning,performance,portability --std=c11 --error-exitcode=1 --inline-suppr \
  -j"$(nproc 2>/dev/null || echo 2)" -I calib/include -I firmware/include -I hal/include -I host-sim/replay \
  -DCOMPASS_VERSION='"0"' -DCOMPASS_BUILD_ID='"0"' "${src[@]}"
echo "cppcheck: no findings"
files=$(find "${src[@]}" -name '*.c' | sort)
# shellcheck disable=SC2086
if ! printf '%s\n' $files | xargs -n4 -P"$(nproc 2>/dev/null || echo 2)" clang-tidy -p build/host --quiet \
     >build/clang-tidy.log 2>&1; then
  grep -E "warning:|error:" build/clang-tidy.log || tail -20 build/clang-tidy.log
  echo "clang-tidy: findings (build/clang-tidy.log)"
  exit 1
fi
echo "clang-tidy: no findings in $(printf '%s\n' $files | wc -l) files"
