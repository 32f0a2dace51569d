#!/usr/bin/env python3
"""Cortex-M4 instructions of the rolling-deck PLANE_CIRCLE solve over random cases: each
case of tools/prediction_distribution.py's PLANE_DECK mode (same draws for the same seed)
is replayed through compass-bench under QEMU (tools/qemu_bench.sh, -icount shift=0), and
the solve job's steps are summed. Prints one line per case and the distribution.

    qemu_deck_cost.py --sim SIM --gen GEN --elf ELF [--cases N] [--seed S] [--max-dip DEG]

--max-dip: the dip's range, ±70° as prediction_distribution.py's plane modes draw it (the
default); docs/benchmarks.md's round four and five tables drew ±75° (--max-dip 75), harder
cases and not the accuracy tables' ones.
"""
import argparse
import os
import random
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import prediction_distribution as pd  # noqa: E402


def solve_cost(a, case, tmp):
    """(result line, steps, instructions in all) of one case, or None when it did not run."""
    keep = os.path.join(tmp, "keep")
    scn = pd.deck_case_scenario(case, tmp)
    subprocess.run(pd.replay_command(a.sim, a.gen, scn, "PLANE_CIRCLE:0:2", keep, case), capture_output=True,
                   text=True)
    log, script = os.path.join(keep, "log.csv"), os.path.join(keep, "script.txt")
    if not os.path.exists(log):
        return None
    env = dict(os.environ, QEMU_BENCH_TRACE="1")
    p = subprocess.run([os.path.join(HERE, "qemu_bench.sh"), "--elf", a.elf, "--", "--log", log, "--script", script],
                       capture_output=True, text=True, env=env, timeout=900, cwd=tmp)
    steps = [int(l.split()[5]) for l in p.stderr.splitlines() if l.startswith("T ") and int(l.split()[5])]
    result = next((l for l in p.stdout.splitlines() if l.startswith("$PMCL,CAL,RESULT")), "")
    return result, len(steps), sum(steps), max(steps) if steps else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", required=True)
    ap.add_argument("--gen", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--cases", type=int, default=20)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--max-dip", type=float, default=70.0)
    a = ap.parse_args()
    a.sim, a.gen, a.elf = (os.path.abspath(x) for x in (a.sim, a.gen, a.elf))
    rng = random.Random(a.seed)
    totals = []
    for i in range(a.cases):
        case = pd.random_case(rng, False, a.max_dip)
        with tempfile.TemporaryDirectory() as tmp:
            out = solve_cost(a, case, tmp)
        if out is None:
            print("case %3d: no log" % i)
            continue
        result, n, total, worst = out
        ok = ",OK," in result
        print("case %3d: %s, %d steps, %d instructions, worst step %d" % (i, result.split("*")[0], n, total, worst))
        if ok:
            totals.append(total)
    if not totals:
        return 1
    totals.sort()
    q = lambda f: totals[min(len(totals) - 1, int(f * len(totals)))]
    print("%d calibrated: instructions per solve min %d, median %d, 90 %% %d, max %d; %d of %d <= 500 000"
          % (len(totals), totals[0], q(0.5), q(0.9), totals[-1], sum(1 for t in totals if t <= 500000), len(totals)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
