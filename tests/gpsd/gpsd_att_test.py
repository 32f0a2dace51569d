#!/usr/bin/env python3
"""gpsd reads compass-sim's serial stream unmodified and reports the same attitude.

Runs compass-sim on a log with a manual declination (so HDT is sent), feeds its stdout to a
real gpsd through gpsfake, collects ATT objects with gpspipe -w, and checks that every ATT
heading gpsd reports is a true heading compass-sim sent (to the printed resolution), and that
gpsd saw a substantial share of them.

Debian 12's gpsd 3.22 builds ATT from HDT only (no XDR attitude parsing, and PTNTHPR is not
a sentence it knows), so pitch and roll are not checked through gpsd here; see
docs/protocol.md.
"""
import json
import os
import socket
import subprocess
import sys
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    sim, log = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        script = os.path.join(tmp, "script.txt")
        with open(script, "w") as f:
            # Before the first sample: declination known from the start.
            f.write("-1000000 $PMCL,SET,DECL,-7.25\n")
        nmea = os.path.join(tmp, "out.nmea")
        with open(nmea, "wb") as out:
            subprocess.run([sim, "--log", log, "--script", script], stdout=out, check=True)
        sent = []
        with open(nmea) as f:
            for line in f:
                if line.startswith("$HCHDT,"):
                    field = line.split(",")[1]
                    if field:
                        sent.append(float(field))
        if len(sent) < 50:
            print(f"FAIL: compass-sim sent only {len(sent)} HDT sentences")
            return 1

        port = free_port()
        fake = subprocess.Popen(["gpsfake", "-q", "-1", "-c", "0.002", "-P", str(port), nmea],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            # gpsfake starts gpsd in the background: wait until it listens (a slow machine
            # may need a while), then read what it reports.
            deadline = time.time() + 30.0
            while time.time() < deadline:
                try:
                    socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
                    break
                except OSError:
                    time.sleep(0.2)
            try:
                pipe = subprocess.run(["gpspipe", "-w", "-n", "400", f"localhost:{port}"],
                                      capture_output=True, text=True, timeout=90)
                stdout = pipe.stdout
            except subprocess.TimeoutExpired as e:
                stdout = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        finally:
            fake.terminate()
            try:
                fake.wait(timeout=10)
            except subprocess.TimeoutExpired:
                fake.kill()
    att = []
    for line in stdout.splitlines():
        try:
            obj = json.loads(line)
        except json.JSONDecodeError:
            continue
        if obj.get("class") == "ATT" and "heading" in obj:
            att.append(obj["heading"])
    if len(att) < 20:
        print(f"FAIL: gpsd reported only {len(att)} ATT headings")
        return 1
    sent_set = sorted(sent)
    bad = [h for h in att if min(abs(h - s) for s in sent_set) > 0.0051]
    if bad:
        print(f"FAIL: gpsd ATT headings not among those sent: {bad[:5]}")
        return 1
    print(f"gpsd ATT: {len(att)} headings, all equal to compass-sim HDT values "
          f"(of {len(sent)} sent)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
