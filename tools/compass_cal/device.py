"""What the tool asks of the module beyond the link: configuration it borrows for a
session (and gives back), the INFO/GET,CAL parameters, RESULT parsing (docs/protocol.md)."""
import time

from . import nmea
from .link import LinkError

# Worst-case sentence lengths (docs/protocol.md, bandwidth rule).
_LEN = {"HDG": 29, "HDT": 20, "HDM": 20, "XDR": 44, "HPR": 43, "RAW": 82, "TMP": 28}

OK_FIELDS = ["status", "points", "rms_uT", "rms_pct", "coverage_pct", "pred_heading_err_deg",
             "field_uT", "rotation", "model", "assumed_heading_err_deg"]
FAIL_FIELDS = ["status", "reason", "points", "rms_uT", "coverage_pct", "pred_heading_err_deg"]


def parse_result(fields):
    """['PMCL','CAL','RESULT','OK',...] -> dict with numbers as numbers."""
    vals = fields[3:]
    names = OK_FIELDS if vals and vals[0] == "OK" else FAIL_FIELDS
    out = {}
    for n, v in zip(names, vals):
        x = nmea.num(v)
        out[n] = int(x) if n in ("points", "coverage_pct") and x is not None else (
            x if x is not None and n not in ("status", "reason", "rotation", "model") else v)
    return out


def parse_acc_share(fields):
    """['PMCL','CAL','ACC','OK',x,y,z,sigma] or [...,'NONE',why] -> dict: the accelerometer
    offset (mg, sensor frame) the SPACE_POINTS solve estimated, or why it did not."""
    vals = fields[3:]
    if len(vals) >= 5 and vals[0] == "OK":
        nums = [nmea.num(v) for v in vals[1:5]]
        if None not in nums:
            return {"status": "OK", "offset_sensor_mg": nums[:3], "sigma_mg": nums[3]}
    if len(vals) >= 2 and vals[0] == "NONE":
        return {"status": "NONE", "why": vals[1]}
    return {"status": "UNREADABLE", "fields": vals}


def parse_terms(fields):
    """['PMCL','CAL','TERMS',hz,couplings,ROT|NOROT,tilt_rms,tilt_max] -> dict: what a
    PLANE_CIRCLE turn determined (docs/protocol.md, CAL,TERMS)."""
    vals = fields[3:]
    if len(vals) >= 5:
        couplings, rms, mx = nmea.num(vals[1]), nmea.num(vals[3]), nmea.num(vals[4])
        if (vals[0] in _HZ and vals[2] in ("ROT", "NOROT")
                and None not in (couplings, rms, mx)):
            return {"vertical_hard_iron": vals[0], "couplings": int(couplings),
                    "rotation": vals[2], "tilt_rms_deg": rms, "tilt_max_deg": mx}
    return {"vertical_hard_iron": "UNREADABLE", "fields": vals}


def describe_acc_share(acc):
    if acc.get("status") == "OK":
        x, y, z = acc["offset_sensor_mg"]
        return (f"accelerometer offset estimated on site: ({x:.3f}, {y:.3f}, {z:.3f}) mg, "
                f"1σ {acc['sigma_mg']:.3f} mg (SAVE applies it)")
    if acc.get("status") == "NONE":
        return f"accelerometer offset not estimated: {acc['why']} (the factory values stay)"
    return f"accelerometer offset: unreadable reply {acc.get('fields')}"


_HZ = {"FIT": "determined by the turn's tilts", "WMM": "from the expected field (WMM)",
       "ZERO": "not determined, kept at 0",
       "ROLL": "not determined, kept at the turn's roll estimate"}


def describe_terms(t):
    hz = t.get("vertical_hard_iron")
    if hz not in _HZ:
        return f"terms: unreadable reply {t.get('fields')}"
    rot = ("determined" if t["rotation"] == "ROT" else "not seen (a level turn cannot see it)")
    return (f"vertical hard iron {_HZ[hz]}; {t['couplings']} of 5 vertical soft-iron couplings "
            f"determined; rotation about the vertical {rot}; tilt during the turn "
            f"{t['tilt_rms_deg']:.1f}° RMS, {t['tilt_max_deg']:.1f}° max")


def _must(reply, what):
    if reply is None:
        raise LinkError(f"the device did not answer {what} within 2 s "
                        f"(it sends sentences, so the line works: is this an MCL601 module?)")
    return reply


class Borrowed:
    """Output sentences (and rate) changed for a session; restore() puts them back.
    Only the running configuration is touched (no SAVE): a power cycle also restores it."""

    def __init__(self, link):
        self.link = link
        self.outputs = None
        self.rate = None
        self.changed_outputs = False
        self.changed_rate = False

    def rate_hz(self):
        return self.rate or 10.0

    def need(self, want):
        """Make sure the sentences in want (e.g. {'HPR','RAW'}) are sent."""
        r = _must(self.link.request("PMCL,GET,OUTPUT", ["PMCL", "ACK", "GET", "OUTPUT"]), "GET,OUTPUT")
        if r[1] == "ERR":
            raise LinkError(f"the device refused GET,OUTPUT: {','.join(r[2:])}")
        self.outputs = [x for x in r[4:] if x and x != "NONE"]
        r = _must(self.link.request("PMCL,GET,RATE", ["PMCL", "ACK", "GET", "RATE"]), "GET,RATE")
        self.rate = nmea.num(r[4]) if r[1] == "ACK" and len(r) > 4 else 10.0
        if set(want) <= set(self.outputs):
            return
        for names in (self.outputs + sorted(set(want) - set(self.outputs)), sorted(want)):
            r = self.link.request("PMCL,SET,OUTPUT," + ",".join(names), ["PMCL", "ACK", "SET", "OUTPUT"])
            if r and r[1] == "ACK":
                self.changed_outputs = True
                return
        # Still too much for the line: slow the output so HPR + RAW fit 90 % of it.
        per_output = sum(_LEN[n] for n in want)
        hz = max(1, int(0.9 * self.link.baud / 10 / per_output))
        r = self.link.request(f"PMCL,SET,RATE,{hz}", ["PMCL", "ACK", "SET", "RATE"])
        if r and r[1] == "ACK":
            self.changed_rate = True
            self.old_rate, self.rate = self.rate, float(hz)
            r = self.link.request("PMCL,SET,OUTPUT," + ",".join(sorted(want)), ["PMCL", "ACK", "SET", "OUTPUT"])
            if r and r[1] == "ACK":
                self.changed_outputs = True
                return
        raise LinkError("the device refused to send " + " and ".join(sorted(want)) +
                        f" at {self.link.baud} baud: " + (",".join(r[2:]) if r else "no answer"))

    def restore(self):
        try:
            if self.changed_outputs:
                self.link.request("PMCL,SET,OUTPUT," + (",".join(self.outputs) or "NONE"),
                                  ["PMCL", "ACK", "SET", "OUTPUT"], timeout=1.0)
            if self.changed_rate:
                self.link.request(f"PMCL,SET,RATE,{int(self.old_rate)}", ["PMCL", "ACK", "SET", "RATE"],
                                  timeout=1.0)
        except LinkError:
            pass  # the device is gone; nothing left to restore


def read_parameters(link):
    """The calibration parameters the protocol exposes: GET,CAL and the two INFO lines."""
    params = {}
    r = link.request("PMCL,GET,CAL", ["PMCL", "ACK", "GET", "CAL"])
    if r and r[1] == "ACK" and len(r) >= 7:
        params["cal"] = {"mode": r[4], "points": int(nmea.num(r[5]) or 0),
                         "pred_heading_err_deg": nmea.num(r[6])}
    # INFO answers two sentences (identity, calibration), newer firmware a third (counters):
    # take INFO lines until a short quiet spell after the calibration line.
    got = {}
    link.send("PMCL,INFO")
    deadline = time.monotonic() + 2.0
    quiet_until = None
    while time.monotonic() < deadline and not (quiet_until and time.monotonic() > quiet_until):
        item = link.get(0.02)
        if item is None:
            continue
        f = item[1]
        if f[:2] == ["PMCL", "INFO"] and len(f) >= 3:
            got[f[2]] = f
            if "CAL" in got:
                quiet_until = time.monotonic() + (0.0 if "CNT" in got else 0.3)
    fw = got.get("MCL601-FW")
    if fw and len(fw) >= 5:
        params["firmware"] = {"version": fw[3], "build": fw[4]}
    cal = got.get("CAL")
    if cal and len(cal) >= 8:
        params["info_cal"] = {"mode": cal[3], "points": int(nmea.num(cal[4]) or 0),
                              "pred_heading_err_deg": nmea.num(cal[5]), "factory": cal[7]}
    cnt = got.get("CNT")
    if cnt and len(cnt) >= 7:
        params["counters"] = dict(zip(["samples", "sensor_errors", "rx_lines", "tx_dropped_bytes"],
                                      (int(nmea.num(x) or 0) for x in cnt[3:7])))
    return params
