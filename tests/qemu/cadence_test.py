#!/usr/bin/env python3
"""Output cadence during a calibration solve, from Cortex-M4 instruction counts under QEMU.

Runs compass-bench.elf (targets/mps2-an386/bench_main.c) with `-icount shift=0` on a
SPACE_ROTATION and a SPACE_POINTS calibration, a 24-position factory calibration
(FACTORY,END) and a PLANE_CIRCLE on a rolling deck at 50 Hz sampling with the highest output
rate (SET,BAUD,115200 then SET,RATE,50: an output epoch on every sample). The image reads
SysTick around every app_poll and around every solve-job step and prints one trace line a
poll ("T <sim µs> <samples> <epoch> <instructions> <step instructions> <emulator>").

The board's schedule is then replayed on those measured durations at 16 MHz (1.0 and 1.5
cycles per instruction): a sample is released at its log time; work without a sample (a
job pass, a command) runs when the CPU is free and only starts before the next sample is
released (the main loop takes the sample first otherwise). An epoch goes out when its
sample's poll has done its samples (the step of the same poll comes after). Checked:

- every output epoch leaves within one sample interval (20 ms) of its sample;
- the longest poll (the watchdog is kicked at the end of every poll) leaves the watchdog's
  0.94 s minimum period a margin of at least 0.8 s;
- the job's worst step is below one sample interval at 1.5 cycles per instruction.

For comparison the same trace is replayed with the whole solve in the CAL,END pass (how
the firmware solved before issue 15: the sum of the steps in one go). Prints the figures
quoted in docs/benchmarks.md. Exit 77 (skip) without qemu-system-arm.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

CLOCK_HZ = 16e6
SAMPLE_US = 20000.0
WATCHDOG_MIN_US = 940000.0
EMULATOR_COLUMN = 5


def run_case(args, name, scenario, session, work):
    keep = os.path.join(work, name)
    if name == "FACTORY":
        subprocess.run([sys.executable, args.factory_test, "--sim", args.compass_sim, "--gen", args.scenario_gen,
                        "--scenario", scenario, "--positions", session, "--keep", keep],
                       check=True, stdout=subprocess.DEVNULL)
        log, src_script = os.path.join(keep, "factory.log.csv"), os.path.join(keep, "factory.script")
    else:
        subprocess.run([sys.executable, args.replay_case, "--sim", args.compass_sim, "--gen", args.scenario_gen,
                        "--scenario", scenario, "--session", session, "--keep", keep],
                       check=True, stdout=subprocess.DEVNULL)
        log, src_script = os.path.join(keep, "log.csv"), os.path.join(keep, "script.txt")
    script = os.path.join(keep, "script50.txt")
    with open(src_script) as src, open(script, "w") as dst:
        first = min(float(l.split()[0]) for l in src if l.strip() and not l.startswith("#"))
        src.seek(0)
        dst.write("%.3f $PMCL,SET,BAUD,115200\n%.3f $PMCL,SET,RATE,50\n" % (first - 0.6, first - 0.55))
        dst.write(src.read())
    env = dict(os.environ, QEMU_BENCH_TRACE="1")
    p = subprocess.run([args.qemu_bench, "--elf", args.elf, "--", "--log", log, "--script", script], capture_output=True, text=True, env=env, timeout=900, cwd=work)
    if p.returncode != 0:
        sys.exit("%s: compass-bench exited %d: %s" % (name, p.returncode, p.stderr[-2000:]))
    polls = []
    for line in p.stderr.splitlines():
        if line.startswith("T "):
            f = [int(x) for x in line.split()[1:]]
            polls.append(f)
    word = "$PMCL,FACTORY,RESULT" if name == "FACTORY" else "$PMCL,CAL,RESULT"
    results = [l for l in p.stdout.splitlines() if l.startswith(word)]
    if len(results) != 1 or ",OK," not in results[0]:
        sys.exit("%s: want one RESULT,OK, got %r" % (name, results))
    acks = [l for l in p.stdout.splitlines() if l.startswith("$PMCL,ACK,SET,RATE,50")]
    if not acks:
        sys.exit("%s: SET,RATE,50 not acknowledged" % name)
    return polls, results[0], [l for l in p.stderr.splitlines() if l.startswith("bench:")]


def blocking(polls):
    """The same trace with the solve in one go: every step's instructions in the pass that
    started the job (the first pass with a step is the one after CAL,END arrives)."""
    out, total, first = [], 0, None
    for p in polls:
        t, took, epoch, insn, step, emu = p
        if step:
            total += step
            if first is None:
                first = len(out)
            insn -= step
        out.append([t, took, epoch, insn, 0, emu])
    if first is not None:
        out[first][3] += total
    return out, total


def schedule(polls, cpi):
    """Lateness of every epoch (µs after its sample) and the longest poll (µs)."""
    us = lambda insn: insn * cpi / CLOCK_HZ * 1e6
    cpu = 0.0
    pending = []
    late, longest = [], 0.0
    for t, took, epoch, insn, step, emu in polls:
        work = insn - emu   # the chip emulators' time is the chips' own on the board
        longest = max(longest, us(work))
        if took == 0:
            pending.append((float(t), us(work)))
            continue
        while pending and max(cpu, pending[0][0]) < t:
            rel, d = pending.pop(0)
            cpu = max(cpu, rel) + d
        start = max(cpu, float(t))
        if epoch:
            late.append(start + us(work - step) - t)
        cpu = start + us(work)
    return late, longest


def jitter(late):
    return max(late) - min(late) if late else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--compass-sim", required=True)
    ap.add_argument("--scenario-gen", required=True)
    ap.add_argument("--replay-case", required=True)
    ap.add_argument("--factory-test", required=True)
    ap.add_argument("--qemu-bench", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--scenarios", required=True)
    ap.add_argument("--only", help="run one case (SPACE_ROTATION, SPACE_POINTS, FACTORY, PLANE_CIRCLE_DECK)")
    args = ap.parse_args()
    if not shutil.which(os.environ.get("QEMU_SYSTEM_ARM", "qemu-system-arm")):
        print("qemu-system-arm not found")
        return 77
    failures = 0
    with tempfile.TemporaryDirectory() as work:
        cases = [("SPACE_ROTATION", os.path.join(args.scenarios, "rotation_eval.scn"), "SPACE_ROTATION:0:2"),
                 ("SPACE_POINTS", os.path.join(args.scenarios, "space12_eval.scn"), "SPACE_POINTS:0:12"),
                 ("FACTORY", os.path.join(args.scenarios, "factory_procedure.scn"), "24"),
                 # A PLANE_CIRCLE on a rolling deck: the 2-D start, the deck fit's
                 # Gauss–Newton halves, its prediction (cal_plane_deck.h).
                 ("PLANE_CIRCLE_DECK", os.path.join(args.scenarios, "plane_deck_roll10.scn"), "PLANE_CIRCLE:0:2")]
        for name, scn, session in cases:
            if args.only and name != args.only:
                continue
            polls, result, bench = run_case(args, name, scn, session, work)
            steps = [p[4] for p in polls if p[4]]
            before, total = blocking(polls)
            print("%s: %s" % (name, result))
            print("  solve job: %d steps, %d instructions in all, worst step %d" % (len(steps), total, max(steps)))
            for cpi in (1.0, 1.5):
                late, longest = schedule(polls, cpi)
                late_b, longest_b = schedule(before, cpi)
                n_late = sum(1 for x in late if x > SAMPLE_US)
                n_late_b = sum(1 for x in late_b if x > SAMPLE_US)
                print("  %.1f cycles/instruction: stepped: %d epochs, %d later than %d ms, worst %.2f ms, "
                      "jitter %.2f ms, longest poll %.2f ms (watchdog margin %.0f ms)"
                      % (cpi, len(late), n_late, SAMPLE_US / 1000, max(late) / 1000, jitter(late) / 1000,
                         longest / 1000, (WATCHDOG_MIN_US - longest) / 1000))
                print("  %.1f cycles/instruction: in one go: %d epochs later than %d ms, worst %.2f ms, "
                      "longest poll %.2f ms" % (cpi, n_late_b, SAMPLE_US / 1000, max(late_b) / 1000,
                                                longest_b / 1000))
                if n_late:
                    print("FAIL %s: %d epochs late by more than one sample interval" % (name, n_late))
                    failures += 1
                if WATCHDOG_MIN_US - longest < 800000.0:
                    print("FAIL %s: watchdog margin below 0.8 s" % name)
                    failures += 1
                if cpi == 1.5 and max(steps) * cpi / CLOCK_HZ * 1e6 >= SAMPLE_US:
                    print("FAIL %s: a step is longer than a sample interval" % name)
                    failures += 1
            # The comparison must show what the job fixes, or the model proves nothing: a
            # solve that blocks for more than two sample intervals (at 1.5 cycles per
            # instruction) in one go must make an epoch late. A shorter one (the moments-only
            # space solves) may fit, and is reported only.
            one_go_us = total * 1.5 / CLOCK_HZ * 1e6
            if one_go_us > 2 * SAMPLE_US and n_late_b == 0:
                print("FAIL %s: the solve in one go (%.1f ms) shows no late epoch: the model cannot tell"
                      % (name, one_go_us / 1000))
                failures += 1
            elif n_late_b == 0:
                print("  in one go it blocks %.1f ms: within the cadence even without the job" % (one_go_us / 1000))
    print("%d failures" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
