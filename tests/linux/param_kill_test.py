#!/usr/bin/env python3
"""compass-linux's parameter file under kill -9.

compass-linux replays a log with its serial port on stdin/stdout and is sent configuration
saves one after the other (SET,RATE,<r> then SAVE, the next pair as soon as the SAVE is
acknowledged, r cycling through several rates), and killed with SIGKILL at a random moment.
After every kill the file must be a complete flash image whose configuration record is the
last one acknowledged or the one in flight at the kill, never a mix, never corrupt. The file is judged by compass-sim (its --state is the same
16 KiB image): its boot sentence reports the record's status through the firmware's own
loaders and CRCs, and GET,RATE says which record it is.

Exit 0 pass, 1 fail, 77 skip (cannot run here).
"""
import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

RATES = [1, 2, 4, 5, 8]
IMAGE_BYTES = 16384


def judge(sim, log, path, workdir):
    """(boot CFG status, stored rate) of a parameter image, read by compass-sim."""
    copy = os.path.join(workdir, "judge.bin")
    shutil.copyfile(path, copy)
    script = os.path.join(workdir, "judge.script")
    with open(script, "w") as f:
        f.write("100.05 $PMCL,GET,RATE\n")
    out = subprocess.run([sim, "--log", log, "--script", script, "--state", copy],
                         capture_output=True, text=True, timeout=60).stdout
    boot = re.search(r"\$PMCL,BOOT,[^,]*,CFG,([A-Z_]+),", out)
    rate = re.search(r"\$PMCL,ACK,GET,RATE,(\d+)\*", out)
    return (boot.group(1) if boot else None, int(rate.group(1)) if rate else None)


def one_run(args, params, log, rng):
    proc = subprocess.Popen([args.linux, "--replay", log, "--serial", "-", "--params", params],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    acked = []  # rates whose SAVE was acknowledged, in order
    sent = []   # rates in the order their SAVE was sent
    answered = threading.Event()
    state = {"rate": None}

    def reader():
        for raw in proc.stdout:
            line = raw.decode("ascii", "replace")
            m = re.match(r"\$PMCL,ACK,SET,RATE,(\d+)", line)
            if m:
                state["rate"] = int(m.group(1))
            elif line.startswith("$PMCL,ACK,SAVE"):
                acked.append(state["rate"])
                answered.set()
            elif line.startswith("$PMCL,ERR"):
                answered.set()

    t = threading.Thread(target=reader, daemon=True)
    t.start()
    deadline = time.monotonic() + rng.uniform(0.05, 0.8)
    i = rng.randrange(len(RATES))
    try:
        while time.monotonic() < deadline:
            r = RATES[i % len(RATES)]
            i += 1
            answered.clear()
            proc.stdin.write(f"$PMCL,SET,RATE,{r}\r\n$PMCL,SAVE\r\n".encode())
            proc.stdin.flush()
            sent.append(r)
            answered.wait(max(0.0, deadline - time.monotonic()))
    except BrokenPipeError:
        pass
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    t.join(timeout=5)
    return list(acked), sent


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--linux", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=8)
    a = ap.parse_args()
    for exe in (a.linux, a.sim):
        if not os.access(exe, os.X_OK):
            print(f"SKIP: {exe} not built")
            return 77
    rng = random.Random(a.seed)
    work = tempfile.mkdtemp(prefix="param_kill9.")
    try:
        # A short log for the judge runs; the long one keeps compass-linux busy.
        judge_log = os.path.join(work, "judge.csv")
        with open(a.log) as src, open(judge_log, "w") as dst:
            rows = 0
            for line in src:
                dst.write(line)
                if line[:1].isdigit():
                    rows += 1
                    if rows >= 20:
                        break
        params = os.path.join(work, "compass-params.bin")
        failures = []
        stats = {"runs": 0, "acked_saves": 0, "in_flight": 0, "never_saved": 0}
        last_good = None  # rate the file held after the previous run
        for run in range(a.runs):
            acked, sent = one_run(a, params, a.log, rng)
            stats["runs"] += 1
            stats["acked_saves"] += len(acked)
            if not os.path.exists(params):
                if acked or last_good is not None:
                    failures.append(f"run {run}: file missing after acknowledged saves")
                stats["never_saved"] += 1
                continue
            size = os.path.getsize(params)
            if size != IMAGE_BYTES:
                failures.append(f"run {run}: file has {size} bytes")
                continue
            status, rate = judge(a.sim, judge_log, params, work)
            if status != "OK":
                failures.append(f"run {run}: configuration record {status} after kill -9")
                continue
            # Old or new: the last acknowledged record, or the one sent after it (a SAVE in
            # flight at the kill); before any ack, the previous run's record or a new one.
            if acked:
                allowed = {acked[-1]}
                if len(sent) > len(acked):
                    allowed.add(sent[len(acked)])  # the save in flight at the kill
            else:
                allowed = {last_good} | set(sent[:1])
            if rate not in allowed:
                failures.append(f"run {run}: file holds rate {rate}, expected one of {sorted(allowed)} "
                                f"(acked {acked[-3:]}, sent {len(sent)})")
            elif acked and rate != acked[-1]:
                stats["in_flight"] += 1
            last_good = rate
            leftovers = [f for f in os.listdir(work) if f.endswith(".tmp")]
            if leftovers:
                # A kill between creating and renaming the temporary leaves it; it must never
                # be the file that is read, and the next save replaces it.
                stats.setdefault("tmp_left", 0)
                stats["tmp_left"] += 1
        print("stats:", stats)
        if stats["acked_saves"] < a.runs:
            failures.append(f"only {stats['acked_saves']} saves acknowledged in {a.runs} runs: "
                            "the test did not exercise the store")
        for f in failures:
            print("FAIL:", f)
        return 1 if failures else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
