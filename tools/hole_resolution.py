#!/usr/bin/python3
"""Explosive pressure in the blast hole against resolution (paper Fig. 13, physics.md section 7).

Usage:
    /usr/bin/python3 tools/hole_resolution.py [--exe build/blastsph] [--spacings 4e-4,2e-4,1e-4]
        [--end-time 1.5e-6] [--half-width 0.015] [--threads 2] [--out out/hole_resolution]

For each particle spacing it writes a copy of cases/rock_blast_2d.toml with that spacing (rock and
emulsion; h = 1.2 dx, the burn interval n_b dx / (sqrt(2) D) scales with it as in the paper), the
rock cut to a square of the given half-width (the first microseconds do not see the outer faces:
the wave travels about 5 mm in 1.5 us) and snapshots every 0.05 us; runs it and prints the largest
explosive pressure at 0.5 and 1.28 us (the paper's Fig. 13 times) and over all snapshots. Results
go to OUT/resolution.json. The paper reports 5.25 GPa; the independent no-damage hydrocode of
physics.md 7-9 GPa.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from plotlib import load_case, read_pvd, read_vtu, repo_root, run_case, write_case  # noqa: E402


def explosive_index(case):
    names = [m["name"] for m in case["material"]]
    return names.index("emulsion")


def study(args):
    base_path = repo_root() / "cases" / "rock_blast_2d.toml"
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for dx in [float(s) for s in args.spacings.split(",")]:
        case = load_case(base_path)
        case["case"]["end_time"] = args.end_time
        case["case"]["name"] = f"hole_{dx:g}"
        for r in case["region"]:
            r["spacing"] = dx
            if r["shape"]["type"] == "box":
                w = args.half_width
                r["shape"]["min"], r["shape"]["max"] = [-w, -w], [w, w]
        case["gauge"] = [g for g in case.get("gauge", []) if max(abs(c) for c in g["position"]) < args.half_width]
        case["output"] = {"times": [0.5e-6, 1.28e-6], "every": 0.05e-6}
        path = write_case(case, out / f"hole_{dx:g}.toml", case_path=base_path,
                          header=f"tools/hole_resolution.py: rock_blast_2d at dx = {dx:g} m, first {args.end_time:g} s")
        run_dir = run_case(args.exe, path, out / f"run_{dx:g}", threads=args.threads)
        k = explosive_index(case)
        series = []
        for t, vtu in read_pvd(run_dir / "snapshots.pvd"):
            _, d = read_vtu(vtu)
            p = np.asarray(d["pressure"])[np.asarray(d["material"]) == k]
            series.append((t, float(p.max()) if p.size else 0.0))
        at = {round(t * 1e6, 2): p for t, p in series}
        t_max, p_max = max(series, key=lambda tp: tp[1])
        row = {"dx_m": dx, "p_0.5us_GPa": at[0.5] / 1e9, "p_1.28us_GPa": at[1.28] / 1e9,
               "p_max_GPa": p_max / 1e9, "t_max_us": t_max * 1e6}
        rows.append(row)
        print(f"dx = {dx * 1e3:.3g} mm: explosive p_max {row['p_0.5us_GPa']:.2f} GPa at 0.5 us, "
              f"{row['p_1.28us_GPa']:.2f} GPa at 1.28 us, {row['p_max_GPa']:.2f} GPa over the snapshots "
              f"(at {row['t_max_us']:.2f} us)", flush=True)
    (out / "resolution.json").write_text(json.dumps(rows, indent=2))
    print(f"wrote {out / 'resolution.json'}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=None, help="blastsph executable (default: <repo>/build/blastsph)")
    ap.add_argument("--spacings", default="4e-4,2e-4,1e-4", help="particle spacings (m), comma-separated")
    ap.add_argument("--end-time", type=float, default=1.5e-6)
    ap.add_argument("--half-width", type=float, default=0.015, help="half-width of the rock square (m)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="out/hole_resolution")
    study(ap.parse_args(argv))


if __name__ == "__main__":
    main()
