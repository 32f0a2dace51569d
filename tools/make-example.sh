#!/usr/bin/env bash
# Regenerates examples/ from host-sim/scenarios/example_seed12.scn (deterministic: seeded).
set -euo pipefail
cd "$(dirname "$0")/.."
gen=build/host/host-sim/scenario-gen/scenario-gen
out=examples
"$gen" host-sim/scenarios/example_seed12.scn --log $out/example_seed12.log.csv \
    --truth $out/example_seed12.truth.csv --holds $out/example_seed12.holds.csv
python3 tools/cal_script_from_holds.py $out/example_seed12.holds.csv --mode SPACE_POINTS --points 12 \
    > $out/example_seed12.cal-script.txt
