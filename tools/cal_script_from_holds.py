#!/usr/bin/env python3
"""Write a compass-sim --script that calibrates on the first N holds of a scenario.

    cal_script_from_holds.py HOLDS.csv --mode SPACE_POINTS --points 12 [--ref] > SCRIPT

Each CAL,POINT is sent --delay seconds after its hold starts (so the 1 s capture lies inside
the hold), CAL,END after the last capture and CAL,SAVE after that. With --ref the hold's
reference heading is passed (PLANE_POINTS with known bearings). Extra commands can be put
before the session with --pre "t text".
"""
import argparse
import csv


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("holds")
    ap.add_argument("--mode", default="SPACE_POINTS")
    ap.add_argument("--points", type=int, default=12)
    ap.add_argument("--first", type=int, default=0, help="index of the first hold used")
    ap.add_argument("--delay", type=float, default=0.6)
    ap.add_argument("--ref", action="store_true")
    ap.add_argument("--no-save", action="store_true")
    ap.add_argument("--pre", action="append", default=[])
    a = ap.parse_args()
    holds = list(csv.DictReader(open(a.holds)))[a.first:a.first + a.points]
    if len(holds) < a.points:
        raise SystemExit(f"only {len(holds)} holds available")
    for line in a.pre:
        print(line)
    start = float(holds[0]["t_start_s"]) - 0.5
    print(f"{start:.3f} $PMCL,CAL,START,{a.mode}")
    t = start
    for h in holds:
        t = float(h["t_start_s"]) + a.delay
        ref = f",{float(h['heading_mag_deg']) % 360.0:.2f}" if a.ref else ""
        print(f"{t:.3f} $PMCL,CAL,POINT{ref}")
    print(f"{t + 1.2:.3f} $PMCL,CAL,END")
    if not a.no_save:
        print(f"{t + 1.3:.3f} $PMCL,CAL,SAVE")


if __name__ == "__main__":
    main()
