#!/usr/bin/env python3
"""compass-sim heading vs the BROAD optical ground truth (data/real/).

    broad_compare.py OUTPUT_STAMPED TRUTH.csv [--from T] [--until T] [--max-elev 50]
                     [--max-median E] [--max-p95 E]

Each PTNTHPR line is matched to the truth row of the same t_s (the stamp is the log's own
t_s); rows without optical tracking, or with the X axis steeper than --max-elev (heading
ill-defined), are skipped. Prints the median, 95th percentile and max absolute heading
error; with limits, exits 1 when one is exceeded.
"""
import argparse
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("output")
    ap.add_argument("truth")
    ap.add_argument("--from", dest="start", type=float, default=-1e18)
    ap.add_argument("--until", type=float, default=1e18)
    ap.add_argument("--max-elev", type=float, default=50.0)
    ap.add_argument("--max-median", type=float)
    ap.add_argument("--max-p95", type=float)
    ap.add_argument("--label", default="")
    a = ap.parse_args()
    truth = {}
    with open(a.truth) as f:
        for line in f:
            if line.startswith("#") or line.startswith("t_s"):
                continue
            t, h, e, _ = line.strip().split(",")
            if h and e:
                truth[round(float(t), 5)] = (float(h), float(e))
    errs = []
    with open(a.output) as f:
        for line in f:
            stamp, _, s = line.partition(" ")
            if not s.startswith("$PTNTHPR,"):
                continue
            t = round(float(stamp), 5)
            if not (a.start <= t <= a.until) or t not in truth:
                continue
            fields = s.split("*")[0].split(",")
            if not fields[1]:
                continue
            ref, elev = truth[t]
            if abs(elev) > a.max_elev:
                continue
            errs.append(abs((float(fields[1]) - ref + 180.0) % 360.0 - 180.0))
    if len(errs) < 20:
        print(f"FAIL: only {len(errs)} comparable outputs")
        return 1
    errs.sort()
    med, p95, mx = errs[len(errs) // 2], errs[int(0.95 * (len(errs) - 1))], errs[-1]
    print(f"{a.label}heading vs optical truth over {len(errs)} outputs: median {med:.2f} deg, "
          f"95th percentile {p95:.2f} deg, max {mx:.2f} deg")
    bad = (a.max_median is not None and med > a.max_median) or (a.max_p95 is not None and p95 > a.max_p95)
    if bad:
        print("FAIL: limit exceeded", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
