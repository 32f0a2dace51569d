#!/usr/bin/env python3
"""How honest is CAL,RESULT's predicted heading error? Many random cases (scenario-gen seeds
with random iron, field, noise), each calibrated on the device through compass-sim, then
evaluated on level and tilted sweeps against the truth: the ratio measured max error /
reported figure. Issue 10's goal: measured within 0.5x..1.5x of the figure (+0.02 deg) in
>= 95 % of cases.

    prediction_distribution.py --sim SIM --gen GEN --scenarios DIR [--cases N] [--seed S]
        [--mode SPACE_POINTS|SPACE_ROTATION|PLANE_DECK|PLANE_CIRCLE|PLANE_POINTS]
        [--iron general|symmetric] [--ref] [--min-share 0.95] [--json] [--details FILE]
        [--cmd '$PMCL,SET,FILTER,0' ...]

Plane modes (issue 10 part 2): PLANE_DECK is a full turn on a deck rolling ±10° / pitching
±6° (random frequencies 0.1-0.2 Hz), judged on sweeps within ±10° of level; PLANE_CIRCLE
(level turn) and PLANE_POINTS (8 level points) are judged on the level sweep. --iron
symmetric draws a symmetric soft iron (no rotation about the vertical for a level fit to
miss); general (the default, as for the space modes) has independent off-diagonal terms,
whose antisymmetric part a level turn cannot see at all.

Weak tilts (PLANE_DECK): --deck-amp A rolls the turn ±A° (pitch ±A·--deck-pitch-ratio,
default 0.6: ±10 / ±6); --eval-holds own moves the evaluation sweeps from ±10° to ±A;
--judge within|level|all judges the holds within the turn's own largest tilt, the level
ones, or all (the default); --dip-abs LO:HI redraws |dip| in [LO, HI]. --details lines
carry the CAL,TERMS line and the refused cases too; with a non-default --judge or
--eval-holds, the measured maxima by group of holds. The defaults print what they printed
before these options.

--ref: PLANE_POINTS with each point's reference heading (CAL,POINT,<deg>): the deviation
curve's constant term then measures the rotation about the vertical. --details FILE: one
JSON line per case (the case's parameters, the RESULT fields, measured level / tilted max)
for studying which cases fall outside.

--max-under K: also count the cases measured > 3x the figure and > 1 deg (an under-prediction
no band tolerates) and the replays that ended without a FAIL RESULT and without a judged OK
(an OK that SAVE refused, a crash before any RESULT); exit 1 when more than K of the first
or any of the second.

Exit 1 when --min-share is given and not met.
"""
import argparse
import csv
import json
import math
import os
import random
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def random_case(rng, symmetric=False, max_dip=75.0):
    """Iron, field and noise of one case (what a random installation would bring)."""
    h = [rng.uniform(-30.0, 30.0) for _ in range(3)]
    s = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            s[i][j] = rng.uniform(0.9, 1.1) if i == j else rng.uniform(-0.04, 0.04)
    if symmetric:
        for i in range(3):
            for j in range(i):
                s[i][j] = s[j][i]
    field = rng.uniform(25.0, 65.0)
    dip = rng.uniform(-max_dip, max_dip)
    decl = rng.uniform(-20.0, 20.0)
    noise_nt = rng.choice([20.0, 50.0, 100.0, 200.0])
    return {
        "hard_iron": ",".join(f"{v:.3f}" for v in h),
        "soft_iron": ",".join(f"{v:.4f}" for row in s for v in row),
        "field": f"{field:.2f},{dip:.2f},{decl:.2f}",
        "noise": f"{noise_nt:.0f},0.2,0.01",
        "seed": str(rng.randrange(1, 1 << 30)),
    }


# mode: scenario, session, first evaluated hold
MODES = {
    "SPACE_POINTS": ("space12_eval.scn", "SPACE_POINTS:0:12", 12),
    "SPACE_ROTATION": ("rotation_eval.scn", "SPACE_ROTATION:0:2", 2),
    "PLANE_DECK": ("plane_deck_roll10.scn", "PLANE_CIRCLE:0:2", 2),
    "PLANE_CIRCLE": ("plane_level_eval10.scn", "PLANE_CIRCLE:0:2", 62),
    "PLANE_POINTS": ("plane_points_eval.scn", "PLANE_POINTS:0:8", 8),
}


def deck_scenario(case, tmp, eval_amp=None):
    """plane_deck_roll10.scn with this case's roll and pitch (a program line, which --set
    cannot change). eval_amp: the evaluation sweeps at ±eval_amp instead of ±10 (roll ±A,
    pitch ±A, pitch 0.6A / roll -0.8A, level last: the same hold indices)."""
    src = open(os.path.join(HERE, "..", "tests", "replay", "scenarios", "plane_deck_roll10.scn")).read()
    assert "deck 10 0.15 6 0.1\n" in src
    src = src.replace("deck 10 0.15 6 0.1\n", f"deck {case['deck']}\n")
    if eval_amp is not None:
        A = eval_amp
        for old, (p, r) in {"0 10": (0, A), "0 -10": (0, -A), "10 0": (A, 0), "-10 0": (-A, 0),
                            "6 -8": (0.6 * A, -0.8 * A)}.items():
            line = f"sweep 0 330 30 {old} 2 1.5\n"
            assert line in src, line
            src = src.replace(line, f"sweep 0 330 30 {p:.4f} {r:.4f} 2 1.5\n")
    path = os.path.join(tmp, "deck.scn")
    with open(path, "w") as f:
        f.write(src)
    return path


def deck_case_scenario(case, tmp, amp=10.0, eval_amp=None, ratio=0.6):
    """A PLANE_DECK case's scenario: roll and pitch frequencies from the case's own seed (the
    space modes' draws stay as they were); roll ±amp, pitch ±ratio·amp (10, 0.6: ±10 / ±6)."""
    r = random.Random(int(case["seed"]))
    deck = f"{amp:g} {r.uniform(0.1, 0.2):.3f} {ratio * amp:g} {r.uniform(0.1, 0.2):.3f}"
    return deck_scenario(dict(case, deck=deck), tmp, eval_amp)


def tilt_deg(p, r):
    c = math.cos(math.radians(p)) * math.cos(math.radians(r))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def is_level_hold(h):
    """An evaluation hold at level (pitch and roll 0 in the scenario)."""
    return abs(float(h.get("pitch_deg", 0))) < 1e-6 and abs(float(h.get("roll_deg", 0))) < 1e-6


def hold_span(hs):
    """The time span (s) of contiguous holds hs, from the first's start to the last's end."""
    return float(hs[0]["t_start_s"]) - 1e-6, float(hs[-1]["t_end_s"]) + 1e-6


def turn_tilt(truth_csv):
    """The turn's (segment 1) max tilt, max |roll|, max |pitch| from the truth."""
    tm = rm = pm = 0.0
    for row in csv.DictReader(open(truth_csv)):
        if row["segment"] == "1":
            p, r = float(row["pitch_deg"]), float(row["roll_deg"])
            tm = max(tm, tilt_deg(p, r))
            rm = max(rm, abs(r))
            pm = max(pm, abs(p))
    return tm, rm, pm


def replay_command(sim, gen, scn, session, keep, case):
    """replay_case.py for one case (its iron, field, noise and seed), files kept in keep."""
    cmd = [sys.executable, os.path.join(HERE, "..", "tests", "replay", "replay_case.py"), "--sim", sim,
           "--gen", gen, "--scenario", scn, "--session", session, "--keep", keep]
    for k in ("hard_iron", "soft_iron", "field", "noise", "seed"):
        cmd += ["--set", f"{k}={case[k]}"]
    return cmd


def run_case(a, case, tmp):
    name, session, first = MODES[a.mode]
    scn = os.path.join(a.scenarios, name)
    if a.mode == "PLANE_DECK":
        eval_amp = a.deck_amp if a.eval_holds == "own" else None
        scn = deck_case_scenario(case, tmp, a.deck_amp, eval_amp, a.deck_pitch_ratio)
    if a.ref:
        session += ":OK:ref"
    cmd = replay_command(a.sim, a.gen, scn, session, tmp, case)
    for c in a.cmd or []:
        cmd += ["--cmd", c]
    r = subprocess.run(cmd, capture_output=True, text=True)
    res = next((l.split(" ", 1)[1] for l in open(os.path.join(tmp, "out.txt")) if "$PMCL,CAL,RESULT," in l), "")
    case["terms"] = next((l.split(" ", 1)[1].strip() for l in open(os.path.join(tmp, "out.txt"))
                          if "$PMCL,CAL,TERMS," in l), "")
    f = res.split("*")[0].split(",")
    if r.returncode != 0 or len(f) < 9 or f[3] != "OK":
        return None, res + " " + r.stdout.strip().splitlines()[-1][:300] if r.stdout.strip() else res
    predicted = float(f[8])
    holds = list(csv.DictReader(open(os.path.join(tmp, "holds.csv"))))
    t_from = float(holds[first]["t_start_s"]) - 1e-6
    def worst(t0, t1=1e18):
        rep = subprocess.run([sys.executable, os.path.join(HERE, "heading_report.py"), "--output",
                              os.path.join(tmp, "out.txt"), "--truth", os.path.join(tmp, "truth.csv"),
                              f"--from={t0}", f"--until={t1}", "--quiet", "--json"], capture_output=True, text=True)
        return json.loads(rep.stdout.strip().splitlines()[-1])["heading_max"]
    if a.mode == "PLANE_DECK" and (a.judge != "all" or a.eval_holds != "fixed"):
        # Judged holds: all from the first evaluated (default), or only those whose tilt lies
        # within the turn's own largest tilt (--judge within; 0.05 deg margin for rounding).
        tmax, rmax, pmax = turn_tilt(os.path.join(tmp, "truth.csv"))
        case.update(turn_tilt_max=round(tmax, 3), turn_roll_max=round(rmax, 3), turn_pitch_max=round(pmax, 3))
        ev = holds[first:]
        def worst_of(hs):
            # holds are contiguous groups: take the max over each group's time span
            m, grp = None, []
            for h in hs + [None]:
                if h is not None and (not grp or int(h["hold"]) == int(grp[-1]["hold"]) + 1):
                    grp.append(h)
                    continue
                if grp:
                    v = worst(*hold_span(grp))
                    m = v if m is None else max(m, v)
                grp = [h] if h is not None else []
            return m
        tilt = lambda h: tilt_deg(float(h["pitch_deg"]), float(h["roll_deg"]))
        level = [h for h in ev if is_level_hold(h)]
        tilted = [h for h in ev if not is_level_hold(h)]
        inside = [h for h in ev if tilt(h) <= tmax + 0.05]
        case["measured_level"] = worst_of(level)
        case["measured_tilted"] = worst_of(tilted) if tilted else None
        case["measured_within"] = worst_of(inside)
        case["n_within"] = len(inside)
        case["hold_tilt_max"] = round(max(tilt(h) for h in ev), 3)
        case["measured_all"] = worst(t_from)
        measured = {"all": case["measured_all"], "within": case["measured_within"],
                    "level": case["measured_level"]}[a.judge]
    else:
        measured = worst(t_from)
    if a.details and a.mode.startswith("SPACE"):
        # Level part of the evaluation: SPACE_POINTS holds 12-23; the tumble's level holds.
        lv = [h for h in holds[first:] if is_level_hold(h)]
        if lv:
            case["measured_level"] = worst(*hold_span(lv)) if "t_end_s" in lv[-1] else None
    return (predicted, measured), res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", required=True)
    ap.add_argument("--gen", required=True)
    ap.add_argument("--scenarios", required=True)
    ap.add_argument("--cases", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--mode", default="SPACE_POINTS", choices=sorted(MODES))
    ap.add_argument("--iron", default="general", choices=["general", "symmetric"])
    ap.add_argument("--ref", action="store_true")
    ap.add_argument("--details")
    ap.add_argument("--dip-abs", help="LO:HI: |dip| drawn in [LO, HI] deg, random sign (other draws unchanged)")
    ap.add_argument("--deck-amp", type=float, default=10.0,
                    help="PLANE_DECK: roll amplitude A deg of the turn (pitch ratio*A)")
    ap.add_argument("--deck-pitch-ratio", type=float, default=0.6,
                    help="PLANE_DECK: pitch amplitude / roll amplitude (0.6: the tool's ±10/±6)")
    ap.add_argument("--eval-holds", default="fixed", choices=["fixed", "own"],
                    help="PLANE_DECK: evaluation sweeps at ±10 (fixed, the scenario's) or at ±A (own)")
    ap.add_argument("--judge", default="all", choices=["all", "within", "level"],
                    help="PLANE_DECK: holds judged: all evaluated, those within the turn's own max tilt, "
                         "or level only")
    ap.add_argument("--cmd", action="append",
                    help="a command sent before the data (e.g. '$PMCL,SET,FILTER,0': the output as the "
                         "interval mean, without the estimator's settling after each move)")
    ap.add_argument("--min-share", type=float)
    ap.add_argument("--max-under", type=int,
                    help="exit 1 when more cases than this are measured > 3x the figure and > 1 deg, or "
                         "any replay ended without a FAIL RESULT or a judged OK")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    ratios, inside, refused = [], 0, 0
    inside_measured, with_assumed = 0, 0
    under, unfinished = 0, 0
    details = open(a.details, "w") if a.details else None
    for i in range(a.cases):
        # Plane modes: dip to ±70° (a level turn needs a horizontal field).
        case = random_case(rng, a.iron == "symmetric", 70.0 if a.mode.startswith("PLANE") else 75.0)
        if a.dip_abs:
            # Redraw the dip only (own generator: the other draws stay those of --seed).
            lo, hi = (float(x) for x in a.dip_abs.split(":"))
            r2 = random.Random(a.seed * 100003 + i)
            fs = case["field"].split(",")
            fs[1] = f"{r2.choice([-1.0, 1.0]) * r2.uniform(lo, hi):.2f}"
            case["field"] = ",".join(fs)
        with tempfile.TemporaryDirectory() as tmp:
            pm, res = run_case(a, case, tmp)
        if pm is None:
            refused += 1   # a refused calibration reports no figure to judge
            # Not a refusal: an OK the replay could not finish (SAVE refused it), or no RESULT.
            unfinished += not res.startswith("$PMCL,CAL,RESULT,FAIL,")
            if details:
                details.write(json.dumps(dict(case, index=i, refused=True, result=res.strip())) + "\n")
            if not a.json:
                print(f"case {i:3d}: refused {res}")
            continue
        p, m = pm
        ok = 0.5 * p - 0.02 <= m <= 1.5 * p + 0.02
        # LEVEL_ONLY results append the assumed part of the figure: judge the measured part
        # alone as well (what the figure would be if the assumption were dropped).
        fields = res.split("*")[0].split(",")
        if len(fields) > 12:
            with_assumed += 1
            # Both fields are printed to 0.01: the measured part lies between what the
            # roundings allow (a figure of 0.22 with 0.22 assumed may hold 0.07 measured).
            asm = float(fields[12])
            lo = math.sqrt(max((p - 0.005) ** 2 - (asm + 0.005) ** 2, 0.0))
            hi = math.sqrt(max((p + 0.005) ** 2 - max(asm - 0.005, 0.0) ** 2, 0.0))
            inside_measured += 0.5 * lo - 0.02 <= m <= 1.5 * hi + 0.02
        if details:
            details.write(json.dumps(dict(case, index=i, predicted=p, measured=m, inside=ok, result=res.strip(),
                                          measured_part_inside=bool(len(fields) > 12 and
                                                                    0.5 * lo - 0.02 <= m <= 1.5 * hi + 0.02)))
                          + "\n")
        inside += ok
        under += m > 3.0 * p and m > 1.0
        ratios.append(m / p if p > 0 else float("inf"))
        if not a.json:
            print(f"case {i:3d}: predicted {p:.2f}  measured {m:.3f}  ratio {ratios[-1]:.2f}  "
                  f"{'ok' if ok else 'OUTSIDE'}")
    judged = len(ratios)
    share = inside / judged if judged else 0.0
    srt = sorted(ratios)
    q = (lambda f: srt[min(judged - 1, int(f * judged))]) if judged else (lambda f: float("nan"))
    summary = {"mode": a.mode, "iron": a.iron, "cases": a.cases, "judged": judged, "refused": refused, "inside_share": share,
               "inside_share_measured_part": inside_measured / with_assumed if with_assumed else None,
               "ratio_p5": q(0.05), "ratio_median": q(0.5), "ratio_p95": q(0.95),
               "ratio_min": srt[0] if srt else float("nan"), "ratio_max": srt[-1] if srt else float("nan")}
    if a.max_under is not None:
        summary.update(under=under, unfinished=unfinished)
    print(json.dumps(summary) if a.json else
          f"{judged} judged, {refused} refused: {100 * share:.1f} % inside 0.5-1.5x (+0.02 deg); measured/predicted "
          f"ratio min {summary['ratio_min']:.2f}, 5 % {summary['ratio_p5']:.2f}, median {summary['ratio_median']:.2f}, "
          f"95 % {summary['ratio_p95']:.2f}, max {summary['ratio_max']:.2f}"
          + (f"; measured part alone (figure less the assumed): {100 * summary['inside_share_measured_part']:.1f} % inside"
             if with_assumed else ""))
    if a.max_under is not None:
        if not a.json:
            print(f"{under} measured > 3x the figure and > 1 deg; {unfinished} replays unfinished "
                  "(no FAIL RESULT, no judged OK)")
        if under > a.max_under or unfinished:
            return 1
    if a.min_share is not None and share < a.min_share:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
