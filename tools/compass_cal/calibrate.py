"""compass-cal calibrate: one on-site calibration session driven over the serial port."""
import collections
import json
import os
import queue
import sys
import threading
import time

from . import device, guidance, nmea
from .link import EXIT_LINK, LinkError, open_from_args

EXIT_FAIL = 1      # the device's RESULT was FAIL (or the user aborted)
EXIT_DEVICE = 4    # the device refused the session, or the session never finished

POINT_MODES = ("SPACE_POINTS", "PLANE_POINTS")
MODES = ("PLANE_CIRCLE", "PLANE_POINTS", "SPACE_POINTS", "SPACE_ROTATION")
DEFAULT_POINTS = {"SPACE_POINTS": 12, "PLANE_POINTS": 8}
DEFAULT_COVERAGE = {"SPACE_ROTATION": 80, "PLANE_CIRCLE": 100}


class Screen:
    """Event lines scroll; one status line is redrawn in place on a terminal."""

    def __init__(self, out=sys.stdout):
        self.out = out
        self.tty = out.isatty()
        self.status_shown = False

    def say(self, text):
        if self.status_shown:
            self.out.write("\r\x1b[K")
            self.status_shown = False
        self.out.write(text + "\n")
        self.out.flush()

    def status(self, text):
        if self.tty:
            self.out.write("\r\x1b[K" + text)
            self.out.flush()
            self.status_shown = True


def _stdin_lines():
    q = queue.Queue()

    def run():
        for line in sys.stdin:
            q.put(line.strip())
        q.put(None)

    threading.Thread(target=run, daemon=True).start()
    return q


class Session:
    def __init__(self, link, args, screen):
        self.link = link
        self.args = args
        self.scr = screen
        self.mode = args.mode
        self.target_points = args.points or DEFAULT_POINTS.get(self.mode, 0)
        self.target_cov = args.coverage or DEFAULT_COVERAGE.get(self.mode, 0)
        self.cov = guidance.Coverage(self.mode, self.target_points)
        self.hpr = collections.deque(maxlen=200)  # (heading, pitch, roll, status letters)
        self.last_raw = None
        self.raw_window = None                    # RAW rows during a capture
        self.capturing = False
        self.capture_att = None
        self.motion_since_capture = True
        self.points = []        # dicts: index, mag_uT, acc_g, heading, pitch, roll
        self.stream = []        # continuous modes: thinned RAW rows
        self.result = None
        self.hint = None
        self.acc_share = None   # SPACE_POINTS: $PMCL,CAL,ACC after an OK RESULT
        self.terms = None       # PLANE_CIRCLE: $PMCL,CAL,TERMS after an OK RESULT
        self.refusals = []
        self.end_sent = False

    # ---- stillness -------------------------------------------------------------------
    def still_n(self):
        return max(3, round(self.args.still * self.borrow.rate_hz()))

    def is_still(self):
        n = self.still_n()
        if len(self.hpr) < n:
            return False
        w = list(self.hpr)[-n:]
        pitch = [x[1] for x in w if x[1] is not None]
        roll = [x[2] for x in w if x[2] is not None]
        hdg = [x[0] for x in w if x[0] is not None]
        if len(pitch) < n or len(roll) < n:
            return False
        if max(pitch) - min(pitch) > self.args.still_deg or guidance.circ_spread(roll) > self.args.still_deg:
            return False
        return not hdg or len(hdg) < n or guidance.circ_spread(hdg) <= 2 * self.args.still_deg

    def level_enough(self):
        """Plane modes are refused NOT_LEVEL beyond 5° of tilt: do not offer such points."""
        if not self.mode.startswith("PLANE"):
            return True
        _, p, r = self.attitude_now()
        return p is not None and r is not None and abs(p) < 4.0 and abs(r) < 4.0

    def attitude_now(self):
        return self.hpr[-1][:3] if self.hpr else (None, None, None)

    def new_attitude(self, att):
        """Not (nearly) the attitude of a point already taken."""
        for p in self.points:
            d = [abs(guidance.circ_spread([a, b]) * 2) if a is not None and b is not None else 0
                 for a, b in zip(att, (p["heading"], p["pitch"], p["roll"]))]
            if max(d) < self.args.min_change:
                return False
        return True

    # ---- sentences -------------------------------------------------------------------
    def on_sentence(self, f):
        addr = f[0]
        if addr == "PTNTHPR" and len(f) >= 7:
            att = (nmea.num(f[1]), nmea.num(f[3]), nmea.num(f[5]), f[2] + f[4] + f[6])
            if self.hpr:
                prev = self.hpr[-1]
                if any(a is not None and b is not None and abs(guidance.circ_spread([a, b])) > self.args.still_deg
                       for a, b in zip(att[:3], prev[:3])):
                    self.motion_since_capture = True
            self.hpr.append(att)
        elif addr == "PMCL" and len(f) >= 8 and f[1] == "RAW":
            vals = [nmea.num(x) for x in f[2:8]]
            if None not in vals:
                self.last_raw = vals
                if self.raw_window is not None:
                    self.raw_window.append(vals)
                if self.mode not in POINT_MODES and self.collecting():
                    self.stream.append(vals)
        elif addr == "PMCL" and f[1] == "ACK" and f[2:4] == ["CAL", "POINT"]:
            self.raw_window = []
        elif addr == "PMCL" and f[1] == "CAL" and len(f) >= 5 and f[2] == "POINT":
            self.point_done(int(nmea.num(f[3]) or 0), int(nmea.num(f[4]) or 0))
        elif addr == "PMCL" and f[1] == "ERR" and self.capturing:
            self.capturing = False
            self.raw_window = None
            why = ",".join(f[2:])
            self.refusals.append(why)
            self.scr.say(f"  point refused by the device ({why}): hold the board still for the "
                         f"whole second")
            self.hpr.clear()
        elif addr == "PMCL" and f[1] == "CAL" and len(f) >= 5 and f[2] == "PROGRESS":
            n, c = int(nmea.num(f[3]) or 0), int(nmea.num(f[4]) or 0)
            self.cov.device_n, self.cov.device_cov = n, c
            tip = ("turn slowly through a full level circle" if self.mode == "PLANE_CIRCLE"
                   else "keep turning and tilting slowly through every attitude")
            self.scr.say(f"  progress: {n} samples, coverage {c} % — {tip}")
            if self.args.auto and self.target_cov and c >= self.target_cov:
                self.send_end(f"coverage {c} % reached the target {self.target_cov} %")
        elif addr == "PMCL" and f[1] == "CAL" and len(f) >= 4 and f[2] == "RESULT":
            self.result = device.parse_result(f)
        elif addr == "PMCL" and f[1] == "CAL" and f[2] == "HINT":
            self.hint = ",".join(f[3:])
        elif addr == "PMCL" and f[1] == "CAL" and f[2] == "ACC":
            self.acc_share = device.parse_acc_share(f)
        elif addr == "PMCL" and f[1] == "CAL" and f[2] == "TERMS":
            self.terms = device.parse_terms(f)

    def collecting(self):
        return self.result is None

    def point_done(self, n, cov_pct):
        self.capturing = False
        rows = self.raw_window or ([self.last_raw] if self.last_raw else [])
        self.raw_window = None
        att = self.capture_att or self.attitude_now()
        gained = self.cov.add(att, n, cov_pct)
        p = {"index": n, "heading_deg": att[0], "pitch_deg": att[1], "roll_deg": att[2],
             "device_coverage_pct": cov_pct, "raw_rows": len(rows)}
        if rows:
            k = len(rows)
            p["mag_uT"] = [sum(r[i] for r in rows) / k for i in range(3)]
            p["acc_g"] = [sum(r[3 + i] for r in rows) / k for i in range(3)]
        self.points.append(dict(p, heading=att[0], pitch=att[1], roll=att[2]))
        h = "—" if att[0] is None else f"{att[0]:.0f}°"
        note = "" if gained > 0 or n == 1 else "  (no new coverage: choose another attitude)"
        self.scr.say(f"point {n}: heading {h}, pitch {att[1]:.0f}°, roll {att[2]:.0f}° — {self.cov.summary()}{note}")
        if self.target_points and n >= self.target_points:
            self.send_end(f"{n} points taken")
        elif self.mode in POINT_MODES:
            self.scr.say(f"  next: {self.cov.next_step(att[0])}")

    # ---- actions ---------------------------------------------------------------------
    def capture(self, ref=None):
        if self.capturing or self.end_sent:
            return
        self.capturing = True
        self.capture_att = self.attitude_now()
        self.motion_since_capture = False
        cmd = "PMCL,CAL,POINT" + (f",{ref:g}" if ref is not None else "")
        self.link.send(cmd)

    def send_end(self, why):
        if self.end_sent:
            return
        self.end_sent = True
        self.scr.say(f"ending the session ({why}): CAL,END")
        self.link.send("PMCL,CAL,END")

    def handle_input(self, line):
        word = line.lower()
        if word in ("e", "end"):
            self.send_end("asked for")
        elif word in ("q", "quit", "abort"):
            raise KeyboardInterrupt
        elif self.mode in POINT_MODES:
            ref = None
            if word and self.mode == "PLANE_POINTS":
                ref = nmea.num(word)
                if ref is None:
                    self.scr.say("  type Enter for a point, a reference heading then Enter, e, or q")
                    return
            self.capture(ref)
        elif word == "" and self.mode not in POINT_MODES:
            self.send_end("Enter pressed")

    def run(self):
        link, args = self.link, self.args
        self.borrow = device.Borrowed(link)
        self.borrow.need({"HPR", "RAW"})
        self.params_before = device.read_parameters(link)
        r = link.request(f"PMCL,CAL,START,{self.mode}", ["PMCL", "ACK", "CAL", "START"])
        if r and r[1] == "ERR" and "SESSION_ACTIVE" in r:
            self.scr.say("a calibration session was already collecting on the device: aborting it")
            link.request("PMCL,CAL,ABORT", ["PMCL", "ACK", "CAL", "ABORT"])
            r = link.request(f"PMCL,CAL,START,{self.mode}", ["PMCL", "ACK", "CAL", "START"])
        if r is None:
            raise LinkError("the device did not answer CAL,START")
        if r[1] == "ERR":
            self.scr.say(f"the device refused CAL,START: {','.join(r[2:])}")
            return EXIT_DEVICE
        self.started = True
        self.intro()
        inputs = None if (args.auto and not sys.stdin.isatty()) else _stdin_lines()
        t0 = time.monotonic()
        while self.result is None:
            if args.timeout and time.monotonic() - t0 > args.timeout:
                self.scr.say(f"no result after {args.timeout:g} s: aborting the session")
                link.request("PMCL,CAL,ABORT", ["PMCL", "ACK", "CAL", "ABORT"], timeout=1.0)
                return EXIT_DEVICE
            item = link.get(0.05)
            if item is not None:
                self.on_sentence(item[1])
            while inputs is not None:
                try:
                    line = inputs.get_nowait()
                except queue.Empty:
                    break
                if line is None:
                    inputs = None
                    break
                self.handle_input(line)
            if (args.auto and self.mode in POINT_MODES and not self.capturing and not self.end_sent
                    and self.motion_since_capture and self.is_still()
                    and self.new_attitude(self.attitude_now()) and self.level_enough()):
                self.capture()
            self.show_status()
        # A FAIL RESULT is followed by its HINT sentence; an OK one of SPACE_POINTS by the
        # accelerometer's share (CAL,ACC), of PLANE_CIRCLE by what the turn determined
        # (CAL,TERMS).
        deadline = time.monotonic() + 1.0
        while not self.follow_up_arrived() and time.monotonic() < deadline:
            item = link.get(0.05)
            if item is not None:
                self.on_sentence(item[1])
        return None

    def follow_up_arrived(self):
        if self.result.get("status") != "OK":
            return self.hint is not None
        if self.mode == "SPACE_POINTS":
            return self.acc_share is not None
        if self.mode == "PLANE_CIRCLE":
            return self.terms is not None
        return True

    def intro(self):
        m = self.mode
        self.scr.say(f"calibration session {m} started (the device keeps its previous calibration "
                     f"until you save)")
        if m in POINT_MODES:
            how = ("points are taken automatically once the board has been still for "
                   f"{self.args.still:g} s" if self.args.auto else
                   "press Enter to take a point" + (" (or type its reference heading, then Enter)"
                                                    if m == "PLANE_POINTS" else ""))
            self.scr.say(f"{self.target_points} points: {how}; e + Enter ends, q + Enter aborts")
            self.scr.say(f"  first: {self.cov.next_step(self.attitude_now()[0])}")
        elif m == "PLANE_CIRCLE":
            self.scr.say("keep the carrier level and turn it slowly through a full circle; the device "
                         "ends by itself at 360° (Enter ends earlier)")
        else:
            self.scr.say("turn and tilt the board slowly through as many attitudes as you can; "
                         "Enter ends" + (f" (ends by itself at {self.target_cov} % coverage)"
                                         if self.args.auto else ""))

    def show_status(self):
        if not self.scr.tty or not self.hpr:
            return
        h, p, r, st = self.hpr[-1]
        hs = "  —  " if h is None else f"{h:6.1f}"
        still = "still" if self.is_still() else "moving"
        cap = " capturing…" if self.capturing else ""
        self.scr.status(f"heading {hs}°  pitch {p:6.1f}°  roll {r:6.1f}°  [{still}]{cap}  "
                        f"{self.cov.device_n} pts, {self.cov.device_cov} %")


def _ask_save(args, screen):
    if args.save:
        return True
    if not sys.stdin.isatty():
        screen.say("not saved: no --save and no terminal to ask on (the device keeps its previous "
                   "calibration)")
        return False
    ans = input("save this calibration to the device? [y/N] ").strip().lower()
    return ans in ("y", "yes")


def _assumed_text(res):
    """LEVEL_ONLY results: how much of the figure is assumed, not measured (docs/protocol.md)."""
    a = res.get("assumed_heading_err_deg")
    if not isinstance(a, (int, float)):
        return ""
    if a == 0:
        return " (all of it measured)"
    return (f" (of which {a:.2f}° is assumed: the rotation about the vertical a level turn "
            f"cannot see; reference headings or a rolling deck measure it)")


def describe_result(res, hint):
    if res.get("status") == "OK":
        return (f"RESULT OK: {res['points']} points, residual {res['rms_uT']:.3f} µT "
                f"({res['rms_pct']:.2f} %), coverage {res['coverage_pct']} %, predicted heading "
                f"error {res['pred_heading_err_deg']:.2f}°, field {res['field_uT']:.2f} µT, "
                f"{res['rotation']}, model {res['model']}" + _assumed_text(res))
    text = (f"RESULT FAIL: {res.get('reason')} ({res.get('points')} points, residual "
            f"{res.get('rms_uT')} µT, coverage {res.get('coverage_pct')} %)")
    if hint:
        text += f"\n  hint from the device: {hint}"
    return text


def run(args):
    screen = Screen()
    if args.mode not in MODES:
        screen.say(f"unknown mode {args.mode}; one of {', '.join(MODES)}")
        return 2
    try:
        link = open_from_args(args)
    except LinkError as e:
        print(f"compass-cal: {e}", file=sys.stderr)
        return EXIT_LINK
    sess = Session(link, args, screen)
    sess.started = False
    code = None
    try:
        link.check_alive(args.wait)
        code = sess.run()
        if code is not None:
            return code
        res = sess.result
        screen.say(describe_result(res, sess.hint))
        if sess.acc_share is not None:
            screen.say("  " + device.describe_acc_share(sess.acc_share))
        if sess.terms is not None:
            screen.say("  " + device.describe_terms(sess.terms))
        saved = False
        if res.get("status") == "OK":
            if _ask_save(args, screen):
                r = link.request("PMCL,CAL,SAVE", ["PMCL", "ACK", "CAL", "SAVE"])
                if r and r[1] == "ACK":
                    saved = True
                    screen.say("saved: the device uses the new calibration now")
                else:
                    screen.say("the device did not save: " + (",".join(r[2:]) if r else "no answer"))
        params = device.read_parameters(link)
        if args.out:
            from . import report  # matplotlib only when a report is asked for
            path = report.write(args.out, sess, res, sess.hint, saved, params, link.name)
            screen.say(f"report: {path}  (and {os.path.join(args.out, 'result.json')})")
        return 0 if res.get("status") == "OK" and (saved or not args.save) else EXIT_FAIL
    except LinkError as e:
        print(f"compass-cal: {e}", file=sys.stderr)
        if sess.started and sess.result is None:
            print("compass-cal: the calibration session did not finish", file=sys.stderr)
        return EXIT_LINK
    except KeyboardInterrupt:
        screen.say("aborted: CAL,ABORT (the previous calibration stays)")
        try:
            link.request("PMCL,CAL,ABORT", ["PMCL", "ACK", "CAL", "ABORT"], timeout=1.0)
        except LinkError:
            pass
        return EXIT_FAIL
    finally:
        if getattr(sess, "borrow", None):
            sess.borrow.restore()
        link.close()
