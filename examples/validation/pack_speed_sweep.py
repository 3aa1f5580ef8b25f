#!/usr/bin/env python3
"""Speed sweep of each preset's default design (docs/validation.md §9):
every 50 rpm (10 rpm on the marine engine), written to
docs/data/pack_speed_sweep.csv.

Run from the repository root after `cargo build --release`:

    python3 examples/validation/pack_speed_sweep.py [path/to/ringpack]

Each point is one `ringpack eval` of the default request at that speed, with
its traces; nothing here is computed that the response does not give, except
the second land's peak and (crank-weighted) mean pressure and the pack's
largest friction power, taken from the traces.
"""
import csv
import json
import subprocess
import sys
import tempfile

RINGPACK = sys.argv[1] if len(sys.argv) > 1 else "target/release/ringpack"
SWEEPS = [
    ("diesel-95x117", range(800, 7001, 50)),
    ("turnbull2021-si", range(1000, 6501, 50)),
    ("wolff-marine-2s", range(40, 131, 10)),
]
COLUMNS = [
    "preset", "rpm", "valid", "blowby", "p2max", "p2mean", "lift_share",
    "collapsed", "fmep", "pack_fmep", "second", "oil",
    "evap", "past_top", "past_oil", "midfilm", "peak_pack_kw",
]


def crank_mean(crank, values):
    """Mean of `values` over the crank angle (trapezoid, one cycle)."""
    total = area = 0.0
    for k in range(1, len(crank)):
        w = crank[k] - crank[k - 1]
        area += 0.5 * (values[k] + values[k - 1]) * w
        total += w
    return area / total


def point(preset, rpm):
    req = {"preset": preset, "operating": {"speed_rpm": rpm}, "include_traces": True}
    with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
        json.dump(req, f)
        f.flush()
        # An invalid result is printed too (exit status 3): it is kept and marked.
        out = subprocess.run([RINGPACK, "eval", f.name], capture_output=True, text=True)
    d = json.loads(out.stdout)
    s, t, g = d["summary"], d["traces"], d["diagnostics"]
    p2 = t["second_land_pressure_bar"]
    power = [
        t["friction_power_w"][k] + sum(r["friction_power_w"][k] for r in t["pack"])
        for k in range(len(t["crank_deg"]))
    ]
    return {
        "preset": preset,
        "rpm": rpm,
        "valid": g["valid"],
        "blowby": s["blowby_mg_per_cycle"],
        "p2max": max(p2),
        "p2mean": crank_mean(t["crank_deg"], p2),
        "lift_share": s["ring_lifted_share"],
        "collapsed": s["ring_collapsed_share"],
        "fmep": s["fmep_kpa"],
        "pack_fmep": s["pack_fmep_kpa"],
        "second": s["second_ring_fmep_kpa"],
        "oil": s["oil_ring_fmep_kpa"],
        "evap": s["oil_evaporation_g_per_h"],
        "past_top": s["oil_past_top_ring_mg_per_cycle"],
        "past_oil": s["oil_past_oil_ring_mg_per_cycle"],
        "midfilm": s["mid_stroke_film_um"],
        "peak_pack_kw": max(power) * 1e-3,
    }


def main():
    with open("docs/data/pack_speed_sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for preset, speeds in SWEEPS:
            for rpm in speeds:
                w.writerow(point(preset, rpm))
                f.flush()


if __name__ == "__main__":
    main()
