#!/usr/bin/env python3
"""compass-sim on real recordings (BROAD dataset, CC BY 4.0, data/real/).

- broad_01 (undisturbed slow rotation): the factory-only heading against the optical truth.
- broad_32 (magnet attached 37.8-95.5 s): a SPACE_ROTATION calibration during the magnet
  phase, saved to --state, then a second (power-cycled) run over the same phase must be
  much closer to the truth than the uncalibrated one.

The recording has no gyro-free still phases during the motion and fast hand motion
tilts the accelerometer by its linear acceleration, so absolute errors here are degrees,
not tenths (docs/benchmarks.md); the limits are regression limits set from measurements
with margin, and the improvement is the point.

    real_broad_test.py SIM DATA_DIR TOOLS_DIR
"""
import os
import subprocess
import sys
import tempfile


def compare(tools, out, truth, *extra):
    r = subprocess.run([sys.executable, os.path.join(tools, "broad_compare.py"), out, truth, *extra],
                       capture_output=True, text=True)
    print(r.stdout.strip())
    line = r.stdout.strip().splitlines()[-1]
    median = float(line.split("median ")[1].split(" deg")[0])
    return r.returncode, median


def main():
    sim, data, tools = sys.argv[1:4]
    tmp = tempfile.mkdtemp()
    fails = 0

    out01 = os.path.join(tmp, "b01.txt")
    with open(out01, "w") as f:
        subprocess.run([sim, "--log", os.path.join(data, "broad_01.log.csv"), "--stamp"], stdout=f, check=True)
    rc, _ = compare(tools, out01, os.path.join(data, "broad_01.truth.csv"), "--label", "broad_01 factory only: ",
                    "--max-median", "3.0", "--max-p95", "15.0")
    fails += rc != 0

    log = os.path.join(data, "broad_32.log.csv")
    truth = os.path.join(data, "broad_32.truth.csv")
    state = os.path.join(tmp, "state.bin")
    script = os.path.join(tmp, "cal.txt")
    open(script, "w").write("41 $PMCL,CAL,START,SPACE_ROTATION\n93 $PMCL,CAL,END\n93.1 $PMCL,CAL,SAVE\n")
    r = subprocess.run([sim, "--log", log, "--script", script, "--state", state], capture_output=True, text=True,
                       check=True)
    result = [l for l in r.stdout.splitlines() if "CAL,RESULT" in l]
    print("broad_32 calibration:", result)
    if not result or ",OK," not in result[0] or "$PMCL,ACK,CAL,SAVE" not in r.stdout:
        print("FAIL: SPACE_ROTATION on the magnet phase did not give a saved OK result")
        fails += 1
    before, after = os.path.join(tmp, "before.txt"), os.path.join(tmp, "after.txt")
    with open(before, "w") as f:
        subprocess.run([sim, "--log", log, "--stamp"], stdout=f, check=True)
    with open(after, "w") as f:
        subprocess.run([sim, "--log", log, "--stamp", "--state", state], stdout=f, check=True)
    _, m_before = compare(tools, before, truth, "--from", "42", "--until", "94", "--label", "broad_32 magnet, uncalibrated: ")
    _, m_after = compare(tools, after, truth, "--from", "42", "--until", "94", "--label", "broad_32 magnet, calibrated: ")
    if not (m_after < 0.5 * m_before):
        print(f"FAIL: calibration did not halve the median error ({m_before:.1f} -> {m_after:.1f} deg)")
        fails += 1
    print("ok" if not fails else f"FAILED ({fails})")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
