#!/usr/bin/env python3
"""compare_replays.py — ICD §7 check: qemu-replay (the firmware built for Cortex-M4F,
run on QEMU mps2-an386) and compass-sim (the same firmware built for the host) must give
the same serial output, exit status and state file for the same inputs.

Agreement is byte-for-byte, except for the build id in $PMCL,INFO (the commit each
build tree was configured at), and except that a sentence may differ in the last printed digit
of a number (float library differences: newlib vs glibc sinf/atan2f may round an
intermediate by one ulp) if it is otherwise identical and its checksum is right. Every
such difference is listed; more than MAX_LSD_FRACTION of the lines fails the test.

Exit status: 0 pass, 1 fail, 77 skipped (no QEMU image: ctest SKIP_RETURN_CODE).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

MAX_LSD_FRACTION = 0.01
NUMBER = re.compile(r"^-?\d+(\.\d+)?$")


def nmea_checksum_ok(line):
    m = re.match(r"^(?:\S+ )?\$([^*]*)\*([0-9A-F]{2})\r?$", line)
    if not m:
        return False
    x = 0
    for ch in m.group(1).encode():
        x ^= ch
    return x == int(m.group(2), 16)


def within_last_digit(a, b):
    """True when a and b differ only in numeric fields, each by at most one unit of its
    last printed decimal, and both carry a valid checksum."""
    if not (nmea_checksum_ok(a) and nmea_checksum_ok(b)):
        return False
    fa = re.split(r"[,*]", a.rsplit("*", 1)[0])
    fb = re.split(r"[,*]", b.rsplit("*", 1)[0])
    if len(fa) != len(fb):
        return False
    for x, y in zip(fa, fb):
        if x == y:
            continue
        if not (NUMBER.match(x) and NUMBER.match(y)):
            return False
        decimals = len(x.split(".")[1]) if "." in x else 0
        if decimals != (len(y.split(".")[1]) if "." in y else 0):
            return False
        if abs(float(x) - float(y)) > 1.5 * 10.0 ** (-decimals):
            return False
    return True


def differs_only_in_build_id(a, b):
    """$PMCL,INFO carries the git commit the build was configured at; two build trees
    configured at different commits differ there and nowhere else."""
    if "$PMCL,INFO," not in a or not (nmea_checksum_ok(a) and nmea_checksum_ok(b)):
        return False
    fa = a.rsplit("*", 1)[0].split(",")
    fb = b.rsplit("*", 1)[0].split(",")
    return len(fa) == len(fb) and len(fa) > 4 and fa[:4] == fb[:4] and fa[5:] == fb[5:]


def run(cmd, cwd, env=None):
    p = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=300)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


class Case:
    def __init__(self, name, args, state=None, files_out=()):
        self.name, self.args, self.state, self.files_out = name, args, state, files_out


def compare_case(opts, case, work):
    """Runs one case through both; returns a list of failure messages."""
    failures = []
    results = {}
    for side in ("host", "qemu"):
        d = os.path.join(work, side)
        os.makedirs(d, exist_ok=True)
        if case.state is not None and case.state.get("fresh"):
            p = os.path.join(d, case.state["file"])
            if os.path.exists(p):
                os.remove(p)
        if side == "host":
            cmd = [opts.compass_sim] + case.args
            env = None
        else:
            cmd = [opts.qemu_replay] + case.args
            env = dict(os.environ, COMPASS_QEMU_ELF=opts.elf)
        rc, out, err = run(cmd, d, env)
        files = {}
        for f in case.files_out:
            p = os.path.join(d, f)
            files[f] = open(p, "rb").read() if os.path.exists(p) else None
        results[side] = (rc, out, err, files)

    (hrc, hout, herr, hfiles), (qrc, qout, qerr, qfiles) = results["host"], results["qemu"]
    if hrc != qrc:
        failures.append(f"exit status: compass-sim {hrc}, qemu-replay {qrc}\n"
                        f"  compass-sim stderr: {herr.strip()[:400]}\n"
                        f"  qemu-replay stderr: {qerr.strip()[:400]}")
    for f in case.files_out:
        if hfiles[f] != qfiles[f]:
            failures.append(f"file {f} differs (host {None if hfiles[f] is None else len(hfiles[f])} "
                            f"bytes, qemu {None if qfiles[f] is None else len(qfiles[f])} bytes)")
    if hout != qout:
        hl = hout.decode(errors="replace").split("\n")
        ql = qout.decode(errors="replace").split("\n")
        if len(hl) != len(ql):
            failures.append(f"stdout: {len(hl)} lines from compass-sim, {len(ql)} from qemu-replay")
        lsd = []
        for i, (a, b) in enumerate(zip(hl, ql)):
            if a == b:
                continue
            if within_last_digit(a, b):
                lsd.append(i + 1)
                continue
            if differs_only_in_build_id(a, b):
                print(f"[{case.name}] note: line {i + 1}: build ids differ (the two build trees "
                      f"were configured at different commits)")
                continue
            failures.append(f"stdout line {i + 1} differs:\n  compass-sim: {a!r}\n  qemu-replay: {b!r}")
            break
        if lsd:
            print(f"[{case.name}] {len(lsd)} line(s) differ in the last printed digit: {lsd[:20]}")
            if len(lsd) > MAX_LSD_FRACTION * max(1, len(hl)):
                failures.append(f"{len(lsd)} last-digit differences in {len(hl)} lines: too many")
    n_lines = hout.count(b"\n")
    print(f"[{case.name}] exit {hrc}/{qrc}, {n_lines} output lines, "
          f"{'identical' if hout == qout else 'compared'}")
    return failures, results


def generate_log(scenario_gen, scenario, work, name):
    """The scenario's log, as name in both sides' directories; False when scenario-gen fails."""
    log = os.path.join(work, "generated.csv")
    rc, _, err = run([scenario_gen, scenario, "--log", log], work)
    if rc != 0:
        print(f"scenario-gen failed ({rc}): {err}")
        return False
    for side in ("host", "qemu"):
        shutil.copy(log, os.path.join(work, side, name))
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--compass-sim", required=True)
    ap.add_argument("--qemu-replay", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--data-dir", required=True, help="tests/qemu (hand-written inputs)")
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--scenario-gen", default="")
    ap.add_argument("--scenario", default="")
    ap.add_argument("--cal-scenario", default="", help="a scenario calibrated by deck_cal.script")
    opts = ap.parse_args()

    if not os.path.isfile(opts.elf):
        print(f"SKIP: no QEMU image at {opts.elf} (cmake --preset qemu && cmake --build --preset qemu)")
        return 77
    # A work directory whose name needs escaping on its way into QEMU (space, comma, %).
    work = os.path.join(opts.work_dir, "run dir, 100%")
    shutil.rmtree(opts.work_dir, ignore_errors=True)
    for side in ("host", "qemu"):
        d = os.path.join(work, side)
        os.makedirs(d)
        for f in ("level_turn.csv", "bad_header.csv", "session.script", "deck_cal.script"):
            shutil.copy(os.path.join(opts.data_dir, f), os.path.join(d, f))

    cases = []
    have_gen = bool(opts.scenario_gen) and os.path.isfile(opts.scenario_gen)
    if have_gen and opts.scenario:
        if not generate_log(opts.scenario_gen, opts.scenario, work, "scenario log.csv"):
            return 1
        cases.append(Case("scenario+script+state+stamp",
                          ["--log", "scenario log.csv", "--script", "session.script",
                           "--state", "gen state.bin", "--stamp"],
                          state={"file": "gen state.bin", "fresh": True},
                          files_out=("gen state.bin",)))
    if have_gen and opts.cal_scenario:
        # The calibration maths on the Cortex-M4 (its own inner loops, linalg_kernels.h)
        # against the host's C, through the headings the saved correction gives. Not the
        # state file: the two C libraries' float functions (atan2f and the like) differ by
        # an ulp here and there, which reaches the last bits of the record's floats.
        if not generate_log(opts.scenario_gen, opts.cal_scenario, work, "deck.csv"):
            return 1
        cases.append(Case("calibration: rolling deck, saved, applied",
                          ["--log", "deck.csv", "--script", "deck_cal.script", "--state", "cal.bin"],
                          state={"file": "cal.bin", "fresh": True}))
    cases += [
        Case("hand log+script+fresh state+stamp",
             ["--log", "level_turn.csv", "--script", "session.script", "--state", "st.bin",
              "--stamp", "--can-out", "can.log"],
             state={"file": "st.bin", "fresh": True}, files_out=("st.bin", "can.log")),
        Case("power cycle: same state, no script",
             ["--log", "level_turn.csv", "--state", "st.bin"], files_out=("st.bin",)),
        Case("no state, no stamp", ["--log", "level_turn.csv", "--script", "session.script"]),
        Case("log without valid header", ["--log", "bad_header.csv"]),
        Case("missing log file", ["--log", "no such file.csv"]),
        Case("unknown flag", ["--log", "level_turn.csv", "--bogus"]),
    ]

    all_failures = []
    for case in cases:
        failures, results = compare_case(opts, case, work)
        all_failures += [f"[{case.name}] {m}" for m in failures]
        # Sanity: the real cases produced output and the error cases were errors.
        rc, out = results["host"][0], results["host"][1]
        if case.name.startswith(("hand", "scenario", "power", "no state", "calibration")) and (rc != 0 or not out):
            all_failures.append(f"[{case.name}] compass-sim itself failed (exit {rc}, {len(out)} bytes)")
        if case.name.startswith("calibration") and not (b"$PMCL,CAL,RESULT,OK" in out and
                                                        b"$PMCL,ACK,CAL,SAVE" in out):
            all_failures.append(f"[{case.name}] compass-sim did not calibrate and save")
        if case.name.startswith(("log without", "missing", "unknown")) and rc == 0:
            all_failures.append(f"[{case.name}] expected a non-zero exit status")
    for m in all_failures:
        print("FAIL " + m)
    print("PASS" if not all_failures else f"{len(all_failures)} failure(s)")
    return 0 if not all_failures else 1


if __name__ == "__main__":
    sys.exit(main())
