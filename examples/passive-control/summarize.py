#!/usr/bin/env python3
"""Summarises the passive-control runs of run.sh: the pointing accuracy each reached beside the design table's
claim, and the torques that limit it (standard library only; docs/simulate.md, "The passive-control study")."""
import csv
import json
import math
import sys
from pathlib import Path

SOURCES = ["srp", "albedo", "ir", "drag", "drag_damping", "gravity_gradient", "magnetic"]
# label, regime, sample, the design table's claim (deg), what the error is measured against
RUNS = [
    ("spin", "spin", "spinner", 1.0, "spin axis (+z) vs its release direction"),
    ("aerodynamic", "aerodynamic", "shuttlecock", 5.0, "nose (+x) vs the relative wind"),
    ("dual-spin", "dual spin", "dual-spinner", 0.1, "wheel axis (+z) vs its release direction"),
    ("gravity-gradient", "gravity gradient", "gg-boom", 5.0, "boom (+z) vs nadir"),
    ("magnetic", "magnetic", "spinner drum + 20 A m^2 magnet", 1.0, "magnet (+z) vs the local field"),
    ("rcd", "SRP, RCD control", "cubesail", None, "sail normal (+x) vs the Sun"),
]


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def stats(values):
    v = sorted(values)
    n = len(v)
    return {"rms": math.sqrt(sum(x * x for x in v) / n), "p95": v[min(n - 1, math.ceil(0.95 * n) - 1)], "max": v[-1]}


def magnet_errors(rows, settle):
    """Angle between body +z and the body-frame field, deg."""
    out = []
    for r in rows:
        if r["t_s"] < settle:
            continue
        b = (r["b_x_T"], r["b_y_T"], r["b_z_T"])
        norm = math.sqrt(sum(x * x for x in b))
        out.append(math.degrees(math.acos(max(-1.0, min(1.0, b[2] / norm)))))
    return out


def limiting(rows, settle):
    """The two largest sources by RMS torque magnitude after the settle time."""
    rms = {}
    for s in SOURCES:
        vals = [r[f"{s}_tx_Nm"] ** 2 + r[f"{s}_ty_Nm"] ** 2 + r[f"{s}_tz_Nm"] ** 2 for r in rows if r["t_s"] >= settle]
        rms[s] = math.sqrt(sum(vals) / len(vals))
    top = sorted(rms, key=rms.get, reverse=True)[:2]
    return ", ".join(f"{s} {rms[s]:.1e} N m" for s in top if rms[s] > 0.0)


def main(out):
    out = Path(out)
    lines = ["| regime | sample | orbit, span | error measured | claim | facetray RMS / 95 % / max (deg) | verdict | largest torques (RMS) |",
             "|---|---|---|---|---|---|---|---|"]
    table = []
    for label, regime, sample, claim, measured in RUNS:
        j = json.loads((out / f"{label}.json").read_text())
        rows = read_rows(out / f"{label}.csv")
        settle = j["settle_s"]
        if label == "magnetic":
            s = stats(magnet_errors(rows, settle))
        else:
            s = stats([r["pointing_error_deg"] for r in rows if r["t_s"] >= settle])
        if claim is None:
            verdict = "no claim"
        elif s["p95"] <= claim:
            verdict = "meets the claim"
        elif s["p95"] <= 2.0 * claim:
            verdict = "about the claim (within 2x)"
        else:
            verdict = f"misses the claim ({s['p95'] / claim:.0f}x)"
        span = f"{j['duration_s'] / j['period_s']:.1f} orbits" + (f", first {settle:.0f} s left out" if settle else "")
        limit = limiting(rows, settle)
        claim_text = "-" if claim is None else f"~{claim:g} deg"
        lines.append(f"| {regime} | {sample} | {span} | {measured} | {claim_text} | "
                     f"{s['rms']:.3g} / {s['p95']:.3g} / {s['max']:.3g} | {verdict} | {limit} |")
        table.append({"regime": regime, "sample": sample, "claim_deg": claim, **s, "verdict": verdict,
                      "damping": j["damping"], "limiting": limit})
    (out / "results.md").write_text("\n".join(lines) + "\n")
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0].keys()))
        w.writeheader()
        w.writerows(table)
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent / "out")
