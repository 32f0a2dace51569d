#!/usr/bin/env python3
"""Can any figure computed from level data alone put >= 95 % of cases in the 0.5-1.5x band
(+0.02 deg) when the soft iron's rotation about the vertical is random? (issue 10 part 2)

A level turn (PLANE_CIRCLE, PLANE_POINTS without references) cannot see a rotation R_z(t)
of the soft iron: the data of W and of R_z(t)·W are the same, so the heading is off by a
constant t that leaves no trace in the data. A figure f computed from the data is therefore
independent of t, and for any rule f(data)

    P(inside) = E_data[ P_t(0.5 f - 0.02 <= E <= 1.5 f + 0.02) ]
             <= max over f of P_t(0.5 f - 0.02 <= E <= 1.5 f + 0.02),

where E = max heading error ~ |t| + m (m: what the fit itself leaves, known from the data).
This script evaluates the right-hand side, for
  - |t| half-normal of scale s (any s, m = 0): the bound tends to 0.483 once s >> 0.02 deg;
  - the generator's general iron (tools/prediction_distribution.py --iron general:
    off-diagonals uniform +-0.04, independent): t = the polar angle of the horizontal 2x2
    block, drawn from the generator itself (Monte Carlo); with m the fit's part;
  - symmetric iron: t = 0, and the bound is 1 (reporting the fit's own part reaches it).

    unseen_rotation_band.py [--samples N] [--fit-part DEG] [--seed S]
"""
import argparse
import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from prediction_distribution import random_case  # noqa: E402  (the same installations)


def share_inside(errors, f):
    return sum(0.5 * f - 0.02 <= e <= 1.5 * f + 0.02 for e in errors) / len(errors)


def best_share(errors):
    """max over f of the share inside, by a fine scan of f (and f at each error's own edges)."""
    cands = set()
    for e in errors:
        cands.update((max(e - 0.02, 0.0) / 1.5, (e + 0.02) / 0.5))
    cands.update(0.001 * k for k in range(1, 5001))
    best = max(cands, key=lambda f: share_inside(errors, f))
    return share_inside(errors, best), best


def halfnormal_bound(s, n, rng):
    return best_share([abs(rng.gauss(0.0, s)) for _ in range(n)])


def generator_rotation_deg(case):
    s = [float(v) for v in case["soft_iron"].split(",")]
    a00, a01, a10, a11 = s[0], s[1], s[3], s[4]
    # Polar decomposition of the 2x2 block: A = R(t) * symmetric; t = atan2(a10 - a01, a00 + a11).
    return math.degrees(math.atan2(a10 - a01, a00 + a11))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=4000)
    ap.add_argument("--fit-part", type=float, default=0.02,
                    help="deg the fit itself leaves (added to |t|); 0.02: the symmetric-iron level turns' median")
    ap.add_argument("--seed", type=int, default=5)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    print("|t| half-normal of scale s (fit part 0): best share over all f")
    for s in (0.02, 0.05, 0.1, 0.3, 1.0):
        share, f = halfnormal_bound(s, a.samples, rng)
        print(f"  s = {s:5.2f} deg: {100 * share:5.1f} % (at f = {f:.3f} deg)")
    cases = [random_case(rng, False, 70.0) for _ in range(a.samples)]
    t = [generator_rotation_deg(c) for c in cases]
    errors = [abs(x) + a.fit_part for x in t]
    share, f = best_share(errors)
    ts = sorted(abs(x) for x in t)
    print(f"generator's general iron: |t| median {ts[len(ts) // 2]:.2f} deg, 95 % {ts[int(0.95 * len(ts))]:.2f} deg, "
          f"max {ts[-1]:.2f} deg; E = |t| + {a.fit_part:.2f} deg: best share over all f {100 * share:.1f} % "
          f"(at f = {f:.2f} deg)")
    print(f"symmetric iron (t = 0): E = {a.fit_part:.2f} deg for every case: best share 100 % (f = E)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
