#!/usr/bin/env python3
"""The same replay through compass-linux on a pseudo-terminal and through compass-sim.

compass-linux runs `--replay LOG --serial <pty slave>` (paced by its clock, --replay-speed
X); this test is the terminal on the pty master. It sends a command script: the example's
SPACE_POINTS calibration (START, 12 POINTs, END, SAVE) followed by declination, output,
rate and INFO commands, each one right after a given number of $HCHDG sentences has
arrived. compass-sim gets the same commands as a --script whose times are found from its
own --stamp output (just after the sample that produced that $HCHDG), so both devices see
every command between the same two samples. The two serial streams must be the same
sentences, byte for byte; each sentence's checksum is checked independently, the
calibration must have succeeded and been saved, and compass-linux's parameter file, read by
compass-sim as its --state, must boot with that calibration.

Exit 0 pass, 1 fail, 77 skip (no pseudo-terminals here).
"""
import argparse
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time
from functools import reduce

# (HDG sentences received before sending, command). The calibration follows the example's
# cal-script (examples/example_seed12.cal-script.txt): one POINT in each hold of the log.
PLAN = [(1, "$PMCL,CAL,START,SPACE_POINTS")]
PLAN += [(6 + 45 * i, "$PMCL,CAL,POINT") for i in range(12)]
PLAN += [(513, "$PMCL,CAL,END"), (514, "$PMCL,CAL,SAVE"), (520, "$PMCL,SET,DECL,-3.8"),
         (530, "$PMCL,SET,OUTPUT,HDG,HDT,HDM,XDR,HPR,RAW"), (540, "$PMCL,GET,CAL"),
         (550, "$PMCL,SET,RATE,5"), (560, "$PMCL,INFO"), (565, "$PMCL,SET,MOUNT,+Y,-X")]
LOG_END_S = 160.0


def checksum_ok(line):
    if not line.startswith("$") or "*" not in line:
        return False
    body, cs = line[1:].rsplit("*", 1)
    return len(cs) == 2 and reduce(lambda a, c: a ^ ord(c), body, 0) == int(cs, 16)


def truncate_log(src, dst):
    with open(src) as f, open(dst, "w") as g:
        for line in f:
            if line[:1].isdigit() and float(line.split(",", 1)[0]) > LOG_END_S:
                break
            g.write(line)


def sim_times(sim, log, work):
    """Script times for PLAN: each command just after the sample that produced its HDG."""
    times = []
    script = os.path.join(work, "sim.script")
    for k, (count, cmd) in enumerate(PLAN):
        with open(script, "w") as f:
            for t, (_, c) in zip(times, PLAN):
                f.write(f"{t:.6f} {c}\n")
        out = subprocess.run([sim, "--log", log, "--script", script, "--stamp"], capture_output=True,
                             text=True, check=True).stdout.splitlines()
        hdg = [ln for ln in out if ln.split(" ", 1)[-1].startswith("$HCHDG")]
        if len(hdg) < count:
            raise SystemExit(f"FAIL: the log gives only {len(hdg)} HDG sentences, plan needs {count}")
        times.append(float(hdg[count - 1].split(" ", 1)[0]) + 0.001)
    with open(script, "w") as f:
        for t, (_, c) in zip(times, PLAN):
            f.write(f"{t:.6f} {c}\n")
    return script


def run_linux(exe, log, speed, params):
    try:
        master, slave = os.openpty()
    except OSError as e:
        print(f"SKIP: openpty: {e}")
        sys.exit(77)
    name = os.ttyname(slave)
    # The slave stays open here too: a master whose slave nobody holds reads EIO, which
    # would end the run before compass-linux has opened the port. The run ends when the
    # process exits instead.
    proc = subprocess.Popen([exe, "--replay", log, "--replay-speed", str(speed), "--serial", name,
                             "--params", params], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    buf = b""
    hdg = 0
    plan = list(PLAN)
    lateness = []
    t_end = time.monotonic() + 600
    while time.monotonic() < t_end:
        r, _, _ = select.select([master], [], [], 0.2)
        if not r:
            if proc.poll() is not None:
                break  # exited and everything it wrote has been read
            continue
        chunk = os.read(master, 4096)
        buf += chunk
        # Count complete HDG sentences; send each planned command as soon as its count is
        # reached (before anything else is read).
        while plan:
            done = buf.count(b"$HCHDG")
            if buf.endswith(b"$HCHDG") or b"\n" not in buf[buf.rfind(b"$HCHDG"):]:
                done -= 1 if b"$HCHDG" in buf else 0
            if done < plan[0][0]:
                break
            t0 = time.monotonic()
            os.write(master, (plan.pop(0)[1] + "\r\n").encode())
            lateness.append(time.monotonic() - t0)
    proc.wait(timeout=60)
    os.close(master)
    os.close(slave)
    err = proc.stderr.read().decode()
    return proc.returncode, buf, err, plan


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--linux", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--speed", type=float, default=2.0)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="pty_replay.")
    try:
        log = os.path.join(work, "log.csv")
        truncate_log(a.log, log)
        script = sim_times(a.sim, log, work)
        sim_out = subprocess.run([a.sim, "--log", log, "--script", script], capture_output=True,
                                 check=True).stdout
        fails, summary = compare_run(a, log, sim_out, work, a.speed)
        if fails and a.speed > 1.0:
            # A command has to reach compass-linux within 20 ms / speed of the sentence it
            # answers; on a loaded machine the test itself can be that late. Once, at real
            # time (20 ms), a second mismatch is a failure.
            print(f"at x{a.speed}: {fails[0].splitlines()[0]}; once more at x1")
            fails, summary = compare_run(a, log, sim_out, work, 1.0)
        print(summary)
        for f in fails:
            print("FAIL:", f)
        return 1 if fails else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


def compare_run(a, log, sim_out, work, speed):
    params = os.path.join(work, "compass-params.bin")
    t0 = time.monotonic()
    rc, lin_out, err, unsent = run_linux(a.linux, log, speed, params)
    wall = time.monotonic() - t0
    fails = []
    if rc != 0:
        fails.append(f"compass-linux exit status {rc}: {err.strip()}")
    if unsent:
        fails.append(f"{len(unsent)} commands never sent (too few HDG sentences)")
    # Bytes, not text: CR LF must arrive as sent (no newline translation anywhere).
    sim_lines = sim_out.decode("ascii", "replace").split("\r\n")
    lin_lines = lin_out.decode("ascii", "replace").split("\r\n")
    lin_out = lin_out.decode("ascii", "replace")
    bad = [ln for ln in lin_lines if ln and not checksum_ok(ln)]
    if bad:
        fails.append(f"{len(bad)} sentences with a bad checksum, first {bad[0]!r}")
    for i, (s, l) in enumerate(zip(sim_lines, lin_lines)):
        if s != l:
            ctx = "\n".join(f"    {j + 1}: {sim_lines[j]!r} | {lin_lines[j]!r}" for j in range(max(0, i - 6), i))
            fails.append(f"line {i + 1} differs:\n  compass-sim:   {s!r}\n  compass-linux: {l!r}\n"
                         f"  before it (sim | linux):\n{ctx}")
            break
    if len(sim_lines) != len(lin_lines):
        fails.append(f"{len(sim_lines)} lines from compass-sim, {len(lin_lines)} from compass-linux")
    if "$PMCL,CAL,RESULT,OK" not in lin_out:
        fails.append("no successful calibration in the run")
    if "$PMCL,ACK,CAL,SAVE" not in lin_out:
        fails.append("the calibration was not saved")
    # The parameter file is the device's flash: compass-sim boots from it.
    if os.path.exists(params):
        state = os.path.join(work, "state.bin")
        shutil.copyfile(params, state)
        boot = subprocess.run([a.sim, "--log", log, "--state", state], capture_output=True, text=True,
                              check=True).stdout.splitlines()[0]
        if ",CAL,OK," not in boot:
            fails.append(f"compass-sim booting from the parameter file says {boot!r}")
    else:
        fails.append("compass-linux wrote no parameter file")
    if os.path.exists(params):
        os.unlink(params)
    summary = f"{len(lin_lines) - 1} lines, {len(PLAN)} commands, replay {wall:.1f} s wall at x{speed}"
    return fails, summary


if __name__ == "__main__":
    sys.exit(main())
