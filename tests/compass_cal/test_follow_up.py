"""The sentences that follow an OK RESULT (docs/protocol.md): CAL,ACC after SPACE_POINTS and
CAL,TERMS after PLANE_CIRCLE. compass-cal must show them and write them to result.json;
the reference is the same sentence read straight off compass-sim's wire here."""
import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "tools"))
from compass_cal import device  # noqa: E402

EX = ROOT / "examples/example_seed12"
DECK_SCN = ROOT / "tests/replay/scenarios/plane_deck_roll10.scn"


def wire_sentence(lines, prefix):
    hits = [l.split("*")[0].split(",") for l in lines if l.startswith(prefix)]
    assert len(hits) == 1, (prefix, hits)
    return hits[0]


def test_parsers_take_the_protocol_forms_and_reject_the_rest():
    ok = device.parse_acc_share("PMCL,CAL,ACC,OK,-0.804,0.601,-0.507,0.025".split(","))
    assert ok == {"status": "OK", "offset_sensor_mg": [-0.804, 0.601, -0.507], "sigma_mg": 0.025}
    assert device.parse_acc_share("PMCL,CAL,ACC,NONE,NARROW".split(",")) == {"status": "NONE", "why": "NARROW"}
    for bad in ("PMCL,CAL,ACC,OK,1,2", "PMCL,CAL,ACC,OK,1,x,3,4", "PMCL,CAL,ACC", "PMCL,CAL,ACC,MAYBE,1"):
        assert device.parse_acc_share(bad.split(","))["status"] == "UNREADABLE", bad
    t = device.parse_terms("PMCL,CAL,TERMS,WMM,3,NOROT,4.2,7.5".split(","))
    assert t == {"vertical_hard_iron": "WMM", "couplings": 3, "rotation": "NOROT",
                 "tilt_rms_deg": 4.2, "tilt_max_deg": 7.5}
    for bad in ("PMCL,CAL,TERMS,FIT,5,ROT", "PMCL,CAL,TERMS,GUESS,5,ROT,1,2", "PMCL,CAL,TERMS,FIT,5,SPIN,1,2",
                "PMCL,CAL,TERMS,FIT,five,ROT,1,2"):
        assert device.parse_terms(bad.split(","))["vertical_hard_iron"] == "UNREADABLE", bad
    roll = device.parse_terms("PMCL,CAL,TERMS,ROLL,2,NOROT,1.2,2.5".split(","))
    assert roll["vertical_hard_iron"] == "ROLL" and "roll estimate" in device.describe_terms(roll)
    assert "UNREADABLE" not in device.describe_terms(t) and "unreadable" in device.describe_terms(
        device.parse_terms(["PMCL", "CAL", "TERMS"]))


def test_space_points_shows_the_accelerometer_share(compass_sim, run_tool, tmp_path):
    ref = subprocess.run([compass_sim, "--log", f"{EX}.log.csv", "--script", f"{EX}.cal-script.txt",
                          "--state", str(tmp_path / "ref.bin")], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    f = wire_sentence(ref, "$PMCL,CAL,ACC,")
    assert f[3] == "OK"
    ref_mg, ref_sigma = [float(x) for x in f[4:7]], float(f[7])
    out = tmp_path / "out"
    p = run_tool("calibrate", "--sim", f"{EX}.log.csv", "--speed", "50", "--mode", "SPACE_POINTS",
                 "--auto", "--out", str(out))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "accelerometer offset estimated on site" in p.stdout
    doc = json.loads((out / "result.json").read_text())
    got = doc["acc_share"]
    assert got["status"] == "OK"
    # The tool's points are other seconds of the same holds: the estimates agree within
    # their own 1-σ figures, and (the example has no accelerometer offset left after the
    # factory stage) both lie within 4 σ of zero.
    for a, b in zip(got["offset_sensor_mg"], ref_mg):
        assert abs(a - b) <= 2.0 * max(got["sigma_mg"], ref_sigma), (got, ref_mg)
        assert abs(a) <= 4.0 * got["sigma_mg"] + 0.001
    assert "CAL,ACC" in (out / "report.html").read_text()
    assert doc["terms"] is None


def test_plane_circle_on_a_rolling_deck_shows_the_terms(compass_sim, run_tool, tmp_path):
    gen = os.environ.get("SCENARIO_GEN") or str(ROOT / "build/host/host-sim/scenario-gen/scenario-gen")
    if not os.access(gen, os.X_OK):
        pytest.fail(f"scenario-gen not built at {gen} (set SCENARIO_GEN)")
    log = tmp_path / "deck.log.csv"
    subprocess.run([gen, str(DECK_SCN), "--log", str(log)], check=True)
    # Reference: the same turn replayed with a scripted START from the first sample (the
    # device ends the turn by itself at 360°).
    script = tmp_path / "script.txt"
    script.write_text("0.000 $PMCL,CAL,START,PLANE_CIRCLE\n")
    ref = subprocess.run([compass_sim, "--log", str(log), "--script", str(script)],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    f = wire_sentence(ref, "$PMCL,CAL,TERMS,")
    out = tmp_path / "out"
    p = run_tool("calibrate", "--sim", str(log), "--speed", "20", "--mode", "PLANE_CIRCLE", "--auto",
                 "--out", str(out), timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    doc = json.loads((out / "result.json").read_text())
    got = doc["terms"]
    # The scenario rolls ±10° and pitches ±6°: every term is determined (the replay test
    # replay_cal_plane_deck_level asserts the same on the wire).
    assert (got["vertical_hard_iron"], got["couplings"], got["rotation"]) == ("FIT", 5, "ROT")
    assert (f[3], int(f[4]), f[5]) == ("FIT", 5, "ROT")
    # The tool's START comes a few samples after the scripted one: the same turn's tilt.
    assert abs(got["tilt_rms_deg"] - float(f[6])) <= 0.3
    assert abs(got["tilt_max_deg"] - float(f[7])) <= 0.3
    assert 6.0 <= got["tilt_rms_deg"] <= 10.0 and got["tilt_max_deg"] <= 11.7  # hypot(10, 6) = 11.66
    assert "vertical hard iron determined by the turn's tilts; 5 of 5" in p.stdout
    # The RESULT's appended field: the deck measured the rotation, so nothing is assumed,
    # as on compass-sim's own wire.
    wire = wire_sentence(ref, "$PMCL,CAL,RESULT,")
    assert wire[-2] == "LEVEL_ONLY" and float(wire[-1]) == 0.0
    assert doc["result"]["assumed_heading_err_deg"] == 0.0
    assert "(all of it measured)" in p.stdout
    assert doc["acc_share"] is None
