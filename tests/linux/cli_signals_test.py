#!/usr/bin/env python3
"""compass-linux's command line, error exits and signals, as docs/linux.md states them.

Exit statuses: 0 --help/--version and a clean stop, 1 a device or file that cannot be opened
(the message names it and gives the errno text), 2 a --replay log without a valid header,
3 an unusable parameter file, 64 a bad command line. SIGTERM and SIGINT stop it with 0, and a
SAVE sent just before the signal is in the parameter file afterwards (judged by compass-sim).

Exit 0 pass, 1 fail.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def run(exe, *args, **kw):
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=30, **kw)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--linux", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--log", required=True)
    a = ap.parse_args()
    fails = []
    work = tempfile.mkdtemp(prefix="linux_cli.")

    def expect(what, res, code, err_has=None):
        if res.returncode != code:
            fails.append(f"{what}: exit {res.returncode}, expected {code}; stderr {res.stderr.strip()!r}")
        elif err_has and not all(s in res.stderr for s in err_has):
            fails.append(f"{what}: stderr {res.stderr.strip()!r} lacks {err_has}")

    try:
        params = os.path.join(work, "p.bin")
        r = run(a.linux, "--help")
        expect("--help", r, 0)
        for opt in ("--serial", "--baud", "--i2c", "--mag-addr", "--acc-addr", "--spi-mag", "--spi-acc",
                    "--gpiochip", "--mag-drdy", "--acc-drdy", "--can", "--params", "--replay", "--rate",
                    "--version"):
            if opt not in r.stdout:
                fails.append(f"--help does not mention {opt}")
        r = run(a.linux, "--version")
        expect("--version", r, 0)
        if not re.match(r"compass-linux \d+\.\d+\.\d+ \(build [0-9a-f]+\+?\)", r.stdout):
            fails.append(f"--version says {r.stdout!r}")
        expect("unknown option", run(a.linux, "--frobnicate"), 64, ["--frobnicate"])
        expect("no sensors", run(a.linux), 64, ["no sensors"])
        expect("missing I2C bus", run(a.linux, "--i2c", "/dev/i2c-77", "--params", params), 1,
               ["/dev/i2c-77", os.strerror(2)])
        expect("missing SPI device", run(a.linux, "--spi-mag", "/dev/spidev9.9", "--spi-acc", "/dev/spidev9.8",
                                        "--params", params), 1, ["/dev/spidev9.9", os.strerror(2)])
        # A file that is not an adapter: the ioctls fail and the message says which.
        expect("not an I2C adapter", run(a.linux, "--i2c", "/dev/null", "--params", params), 1,
               ["/dev/null", "I2C_FUNCS", os.strerror(25)])
        expect("not a spidev device", run(a.linux, "--spi-mag", "/dev/null", "--spi-acc", "/dev/null",
                                         "--params", params), 1, ["/dev/null", "mode 0"])
        expect("missing serial port", run(a.linux, "--replay", a.log, "--serial", "/dev/ttyNOPE3",
                                         "--params", params), 1, ["/dev/ttyNOPE3", os.strerror(2)])
        expect("missing log", run(a.linux, "--replay", os.path.join(work, "none.csv"), "--params", params), 1,
               ["none.csv"])
        bad = os.path.join(work, "bad.csv")
        with open(bad, "w") as f:
            f.write("time,x,y\n1,2,3\n")
        expect("log without header", run(a.linux, "--replay", bad, "--params", params), 2, ["header"])
        expect("parameter directory missing", run(a.linux, "--replay", a.log, "--params",
                                                 os.path.join(work, "no", "dir", "p.bin")), 3, ["no/dir"])
        if os.path.exists(params):
            fails.append("a failed start created the parameter file")

        # Signals: a clean stop, the SAVE just before it on disk.
        for sig, rate in ((signal.SIGTERM, 4), (signal.SIGINT, 2)):
            p = subprocess.Popen([a.linux, "--replay", a.log, "--params", params], stdin=subprocess.PIPE,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            time.sleep(0.3)
            p.stdin.write(f"$PMCL,SET,RATE,{rate}\r\n$PMCL,SAVE\r\n".encode())
            p.stdin.flush()
            time.sleep(0.3)
            t0 = time.monotonic()
            p.send_signal(sig)
            out, err = p.communicate(timeout=10)
            dt = time.monotonic() - t0
            if p.returncode != 0:
                fails.append(f"{sig.name}: exit {p.returncode}")
            if dt > 2.0:
                fails.append(f"{sig.name}: took {dt:.1f} s to stop")
            if b"$PMCL,ACK,SAVE" not in out:
                fails.append(f"{sig.name}: the SAVE was not acknowledged before the stop")
            state = os.path.join(work, "state.bin")
            shutil.copyfile(params, state)
            script = os.path.join(work, "s.txt")
            with open(script, "w") as f:
                f.write("100.05 $PMCL,GET,RATE\n")
            sim = subprocess.run([a.sim, "--log", a.log, "--script", script, "--state", state],
                                 capture_output=True, text=True, timeout=60).stdout
            if f"$PMCL,ACK,GET,RATE,{rate}*" not in sim:
                fails.append(f"{sig.name}: parameter file does not hold rate {rate}")
        for f in fails:
            print("FAIL:", f)
        return 1 if fails else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
