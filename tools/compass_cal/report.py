"""--out DIR: report.html (self-contained: the PNGs are data URIs) and result.json."""
import base64
import datetime
import html
import io
import json
import os

import matplotlib

matplotlib.use("Agg")  # headless: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import fit  # noqa: E402

BEFORE = "#c0392b"
AFTER = "#1f77b4"


def _png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def collect(sess):
    """Field and gravity vectors the plots use: the captured points (point modes) or the
    thinned RAW stream (continuous modes)."""
    if sess.points and all("mag_uT" in p for p in sess.points):
        mag = np.array([p["mag_uT"] for p in sess.points])
        acc = np.array([p["acc_g"] for p in sess.points])
        return mag, acc, True
    rows = np.array(sess.stream) if sess.stream else np.zeros((0, 6))
    if len(rows) > 600:
        rows = rows[np.linspace(0, len(rows) - 1, 600).astype(int)]
    return rows[:, :3], rows[:, 3:6], False


def host_models(mode, result, mag, acc):
    """The host's re-fit of the same points: the full distortion (for 'before') and the
    device's model class (for 'after')."""
    plane = mode.startswith("PLANE")
    if plane:
        lv = fit.level_frame(mag, acc) if len(mag) else mag
        full = fit.fit_plane(mag, acc) if len(mag) else None
        return full, full, lv, True
    full = fit.fit_space(mag) if len(mag) else None
    after = full
    if result.get("model") == "HARD_IRON_ONLY":
        after = fit.fit_sphere_only(mag)
    return full, after, mag, False


def sphere_figure(vecs, corrected, field, plane, cov_pct, is_points):
    fig = plt.figure(figsize=(13.5, 4.6))
    label = "captured points" if is_points else "samples"
    if plane:
        ax = fig.add_subplot(1, 3, 1)
        ax.scatter(vecs[:, 0], vecs[:, 1], c=BEFORE, s=22, label=f"{label}, uncorrected")
        if corrected is not None:
            ax.scatter(corrected[:, 0], corrected[:, 1], c=AFTER, s=22, label="corrected")
            t = np.linspace(0, 2 * np.pi, 200)
            rh = np.median(np.hypot(corrected[:, 0], corrected[:, 1]))
            ax.plot(rh * np.cos(t), rh * np.sin(t), color=AFTER, lw=0.8)
        ax.axhline(0, color="0.8", lw=0.5)
        ax.axvline(0, color="0.8", lw=0.5)
        ax.set_aspect("equal")
        ax.set_xlabel("level-frame forward field (µT)")
        ax.set_ylabel("level-frame right field (µT)")
        ax.set_title("Horizontal field, before and after")
        ax.legend(fontsize=8, loc="lower right")
    else:
        for k, (data, colour, title) in enumerate(
                [(vecs, BEFORE, "Before: uncorrected field (µT)"),
                 (corrected, AFTER, "After: corrected field on the sphere (µT)")]):
            ax = fig.add_subplot(1, 3, k + 1, projection="3d")
            if data is None:
                ax.set_title(title + "\n(no host fit)")
                continue
            r = field if k == 1 else np.median(np.linalg.norm(data - data.mean(0), axis=1))
            c = np.zeros(3) if k == 1 else data.mean(0)
            u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:13j]
            ax.plot_wireframe(c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v),
                              c[2] + r * np.cos(v), color="0.85", lw=0.5)
            ax.scatter(data[:, 0], data[:, 1], data[:, 2], c=colour, s=18 if is_points else 4,
                       depthshade=False)
            if is_points and len(data) <= 40:
                for i, p in enumerate(data):
                    ax.text(p[0], p[1], p[2], f" {i + 1}", fontsize=7, color=colour)
            ax.scatter([0], [0], [0], marker="+", c="k", s=40)
            ax.set_xlabel("X")
            ax.set_ylabel("Y")
            ax.set_zlabel("Z")
            ax.set_box_aspect((1, 1, 1))
            lim = np.abs(np.vstack([data, c + r, c - r])).max() * 1.05
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
            ax.set_zlim(-lim, lim)
            ax.set_title(title, fontsize=10)
    # Coverage: where the corrected field directions lie, on an equal-area map.
    ax = fig.add_subplot(1, 3, 3, projection="mollweide")
    d = corrected if corrected is not None else (vecs - vecs.mean(0) if len(vecs) else vecs)
    if d is not None and len(d):
        n = d / np.linalg.norm(d, axis=1, keepdims=True)
        lon = np.arctan2(n[:, 1], n[:, 0])
        lat = np.arcsin(np.clip(n[:, 2], -1, 1))
        ax.scatter(lon, lat, c=AFTER, s=26 if is_points else 5)
        if is_points:
            for i, (a, b) in enumerate(zip(lon, lat)):
                ax.annotate(str(i + 1), (a, b), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.grid(True, color="0.8")
    ax.tick_params(labelsize=7)
    ax.set_xlabel("azimuth in the sensor X-Y plane; latitude = elevation toward +Z", fontsize=8)
    ax.set_title(f"Coverage: field directions in the sensor frame\n(device: {cov_pct} % of 24 "
                 f"equal-area cells)", fontsize=10)
    fig.tight_layout()
    return _png(fig)


def residual_figure(corrected, field, plane, result):
    fig, ax = plt.subplots(figsize=(6.5, 3.4))
    if plane:
        radius = np.hypot(corrected[:, 0], corrected[:, 1])
        res = (radius - np.median(radius)) * 1000.0
        ylabel = "horizontal |B| − median (nT)"
    else:
        res = (np.linalg.norm(corrected, axis=1) - field) * 1000.0
        ylabel = "|B corrected| − field (nT)"
    idx = np.arange(1, len(res) + 1)
    if len(res) <= 60:
        ax.bar(idx, res, color=AFTER)
    else:
        ax.plot(idx, res, ".", color=AFTER, ms=3)
    rms = float(np.sqrt(np.mean(res ** 2))) if len(res) else 0.0
    dev = result.get("rms_uT")
    title = f"Residual per point (host re-fit rms {rms:.1f} nT"
    if isinstance(dev, (int, float)):
        title += f"; device rms {dev * 1000:.0f} nT"
        ax.axhline(dev * 1000, color="0.5", ls="--", lw=0.8)
        ax.axhline(-dev * 1000, color="0.5", ls="--", lw=0.8)
    ax.set_title(title + ")", fontsize=10)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("point" if len(res) <= 60 else "sample")
    ax.set_ylabel(ylabel)
    fig.tight_layout()
    return _png(fig), rms


def deviation_figure(full, after, mag, acc, dip, result, plane, is_points):
    fig, ax = plt.subplots(figsize=(8.5, 3.8))
    psi, before, after_err = fit.deviation_curve(full, after, dip, plane=plane)
    ax.plot(psi, before, color=BEFORE, lw=1.8,
            label=f"before: factory calibration only (max {np.max(np.abs(before)):.1f}°)")
    if after_err is not None:
        ax.plot(psi, after_err, color=AFTER, lw=1.8,
                label=f"after: with the correction (max {np.max(np.abs(after_err)):.2f}°)")
    pred = result.get("pred_heading_err_deg")
    if isinstance(pred, (int, float)) and result.get("status") == "OK":
        ax.fill_between(psi, -pred, pred, color=AFTER, alpha=0.15,
                        label=f"device's predicted error ±{pred:.2f}°")
    if is_points and len(mag):
        down = acc
        h_raw = fit.heading_deg(mag if not plane else mag, down)
        corr = after.correct(fit.level_frame(mag, acc) if plane else mag)
        h_cor = fit.heading_deg(corr, np.tile([0, 0, 1.0], (len(mag), 1)) if plane else down)
        ax.plot(h_cor, fit.wrap180(h_raw - h_cor), "o", color=BEFORE, ms=5, mfc="none",
                label="captured points: uncorrected − corrected heading")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 45))
    ax.set_xlabel("heading (°)")
    ax.set_ylabel("heading error (°)")
    ax.set_title(f"Heading deviation of a level board, 0–360° ({'horizontal ' if plane else ''}field {full.field:.1f} µT, "
                 f"dip {dip:.1f}°)", fontsize=10)
    ax.legend(fontsize=8, loc="best")
    ax.grid(True, color="0.9")
    fig.tight_layout()
    step = slice(None, None, 5)  # every 5° for result.json
    curve = {"heading_deg": [round(x, 1) for x in psi[step]],
             "before_deg": [round(x, 4) for x in before[step]],
             "after_deg": None if after_err is None else [round(x, 4) for x in after_err[step]]}
    return _png(fig), float(np.max(np.abs(before))), (
        float(np.max(np.abs(after_err))) if after_err is not None else None), curve


def _rows(d):
    return "".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>"
                   for k, v in d.items())


def write(out_dir, sess, result, hint, saved, params, port_name):
    os.makedirs(out_dir, exist_ok=True)
    mag, acc, is_points = collect(sess)
    full, after, vecs, plane = host_models(sess.mode, result, mag, acc)
    imgs = []
    refit = None
    if full is not None and len(vecs):
        corrected = after.correct(vecs)
        dip = fit.dip_deg(full.correct(mag) if not plane else fit.level_frame(mag, acc), acc if not plane
                          else np.tile([0, 0, 1.0], (len(mag), 1)))
        field = full.field
        imgs.append(("Points on the field sphere", sphere_figure(vecs, corrected, field, plane,
                                                                 result.get("coverage_pct"), is_points)))
        png, rms_nt = residual_figure(corrected, after.field, plane, result)
        imgs.append(("Residual per point", png))
        png, before_max, after_max, curve = deviation_figure(full, after, mag, acc, dip, result, plane, is_points)
        imgs.append(("Heading deviation before and after", png))
        refit = {"kind": full.kind, "centre_uT": [round(x, 4) for x in full.centre],
                 "unit_matrix_per_uT": [[round(x, 7) for x in row] for row in full.S],
                 "field_uT": round(full.field, 4), "dip_deg": round(dip, 3),
                 "after_kind": after.kind, "rms_residual_nT": round(rms_nt, 2),
                 "level_deviation_before_max_deg": round(before_max, 3),
                 "level_deviation_after_max_deg": None if after_max is None else round(after_max, 4),
                 "level_deviation_curve": curve}
    elif len(vecs):
        imgs.append(("Points (no host fit possible)", sphere_figure(vecs, None, 1.0, plane,
                                                                    result.get("coverage_pct"), is_points)))
    doc = {
        "tool": "compass-cal",
        "written_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "connection": port_name,
        "mode": sess.mode,
        "result": result,
        "hint": hint,
        "acc_share": sess.acc_share,
        "terms": sess.terms,
        "saved": saved,
        "parameters": params,
        "parameters_before": getattr(sess, "params_before", {}),
        "refused_points": sess.refusals,
        "points": [{k: v for k, v in p.items() if k not in ("heading", "pitch", "roll")} for p in sess.points],
        "host_refit": refit,
    }
    with open(os.path.join(out_dir, "result.json"), "w") as f:
        json.dump(doc, f, indent=2)
    follow_up = ""
    if sess.acc_share is not None:
        follow_up += (f"<table><caption>Accelerometer's share (CAL,ACC)</caption>"
                      f"{_rows(sess.acc_share)}</table>")
    if sess.terms is not None:
        follow_up += (f"<table><caption>What the turn determined (CAL,TERMS)</caption>"
                      f"{_rows(sess.terms)}</table>")
    ok = result.get("status") == "OK"
    verdict = ("OK" if ok else f"FAIL: {result.get('reason')}")
    verdict_html = f'<div class="verdict {"ok" if ok else "fail"}">{html.escape(verdict)}</div>'
    if hint:
        verdict_html += f'<p class="hint">Hint from the device: {html.escape(hint)}</p>'
    saved_html = ("<p>Saved on the device (CAL,SAVE acknowledged).</p>" if saved else
                  "<p>Not saved: the device keeps its previous calibration.</p>")
    figs = "".join(f'<h2>{html.escape(t)}</h2><img alt="{html.escape(t)}" src="data:image/png;base64,{b}">'
                   for t, b in imgs)
    flat_params = {}
    for k, v in params.items():
        for kk, vv in (v.items() if isinstance(v, dict) else [("", v)]):
            flat_params[f"{k}.{kk}" if kk else k] = vv
    notes = ("<p class='note'>The device sends its RESULT figures, not its correction matrix. "
             "The plots come from the tool's own least-squares re-fit of the same points (RAW "
             "means during each capture, sensor frame); its field figure is shown next to the "
             "device's as a cross-check. The deviation curve is that of a level board in the "
             "measured distortion; the 'after' curve applies the device's model class refitted on the "
             "host (zero by construction for a full ellipsoid: the device's own predicted error is the "
             "shaded band).</p>")
    cross = ""
    if refit:
        cross = _rows({"host re-fit": refit["kind"],
                       "host hard iron (µT)": ", ".join(f"{x:.2f}" for x in refit["centre_uT"]), "host field (µT)": refit["field_uT"],
                       "host rms residual (nT)": refit["rms_residual_nT"],
                       "level deviation before, max (°)": refit["level_deviation_before_max_deg"],
                       "level deviation after, max (°)": refit["level_deviation_after_max_deg"]})
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>compass-cal report — {html.escape(sess.mode)}</title>
<style>
body {{ font-family: sans-serif; margin: 24px auto; max-width: 1280px; color: #222; }}
h1 {{ font-size: 22px; margin-bottom: 4px; }} h2 {{ font-size: 17px; margin-top: 28px; }}
.verdict {{ display: inline-block; font-size: 26px; font-weight: bold; padding: 6px 18px;
  border-radius: 6px; color: white; }}
.ok {{ background: #2e8b57; }} .fail {{ background: #c0392b; }}
.hint {{ font-size: 16px; color: #a33; }}
table {{ border-collapse: collapse; margin: 8px 16px 8px 0; display: inline-table; vertical-align: top; }}
th, td {{ border: 1px solid #ccc; padding: 3px 10px; text-align: left; font-size: 14px; }}
th {{ background: #f3f3f3; font-weight: normal; }}
img {{ max-width: 100%; display: block; }} .note {{ color: #555; font-size: 13px; }}
</style></head><body>
<h1>Compass calibration — {html.escape(sess.mode)}</h1>
<p>{html.escape(doc['written_utc'])} · {html.escape(port_name)}</p>
{verdict_html}
{saved_html}
<h2>Result figures</h2>
<table><caption>RESULT from the device</caption>{_rows(result)}</table>
{follow_up}
<table><caption>Parameters (GET,CAL / INFO)</caption>{_rows(flat_params)}</table>
<table><caption>Cross-check</caption>{cross}</table>
{figs}
{notes}
</body></html>
"""
    path = os.path.join(out_dir, "report.html")
    with open(path, "w") as f:
        f.write(page)
    return path
