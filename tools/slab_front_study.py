#!/usr/bin/python3
"""Why the 2D slab's centre-line peak stays under P_CJ: point against plane initiation, narrow
against wide slab, at the paper's resolution (docs/validation.md, "2D TNT slab").

Writes variants of cases/tnt_slab_2d.toml (same spacing, h0, reaction zone and explosive) into
OUT, runs them with blastsph and prints the peak pressure and speed at the centre-line gauges:
  * w10_point_L100: the paper's case itself (10 mm wide, point detonator), gauges 20/50/90 mm;
  * w10_plane_L100: the same slab lit along its whole short edge (one detonator per particle
    column, so the front is plane), gauges 20/50/90 mm;
  * w30_point_L60 and w30_plane_L60: a 30 mm wide slab, 60 mm long, gauges 20/50 mm.
The plane front reaches P_CJ at this resolution; the point-lit (diverging) front does not, and the
slab width does not change it (the side release does not reach the peak). Compare with
tools/lagrange_burn.py, the converged 1D planar and cylindrical solutions of the same model.

Usage: /usr/bin/python3 tools/slab_front_study.py --exe build/blastsph [--out out/slab_front]
       [--threads 2] [--only NAME,...]
"""
from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from pathlib import Path

SPACING = 1.25e-4
VARIANTS = {  # name: (width m, length m, plane front, gauges m, end time s)
    "w10_point_L100": (0.01, 0.1, False, (0.02, 0.05, 0.09), 13.6e-6),
    "w10_plane_L100": (0.01, 0.1, True, (0.02, 0.05, 0.09), 13.6e-6),
    "w30_point_L60": (0.03, 0.06, False, (0.02, 0.05), 7.7e-6),
    "w30_plane_L60": (0.03, 0.06, True, (0.02, 0.05), 7.7e-6),
}


def case_text(name, width, length, plane, gauges, end, explosive):
    half = width / 2
    lines = [
        f'[case]\nname = "{name}"\ndimension = 2\nend_time = {end}\n',
        f'[[material]]\nname = "tnt"\nfile = "{explosive}"\n',
        f'[[region]]\nmaterial = "tnt"\nspacing = {SPACING}\nh_factor = 1.2\n'
        f'shape = {{ type = "box", min = [{-half}, 0.0], max = [{half}, {length}] }}\n',
        '[burn]\nreaction_zone = 6e-4\n',
        '[output]\ntimes = []\nvtu = false\n',
    ]
    if plane:  # one detonator under each particle column: t_b = y / D for every particle
        columns = round(width / SPACING)
        for i in range(columns):
            lines.append(f"[[detonator]]\nposition = [{-half + (i + 0.5) * SPACING:.7e}, 0.0]\n")
    else:
        lines.append("[[detonator]]\nposition = [0.0, 0.0]\n")
    for k, y in enumerate(gauges, 1):
        lines.append(f'[[gauge]]\nname = "gauge{k}"\nposition = [0.0, {y}]\n')
    return "\n".join(lines)


def peaks(run_dir, count):
    out = []
    for k in range(1, count + 1):
        with open(run_dir / "gauges" / f"gauge{k}.csv") as fh:
            rows = list(csv.DictReader(fh))
        p = max(float(r["p"]) for r in rows)
        v = max((float(r["vx"]) ** 2 + float(r["vy"]) ** 2) ** 0.5 for r in rows)
        out.append((p, v))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default="build/blastsph")
    ap.add_argument("--out", default="out/slab_front")
    ap.add_argument("--threads", default="2")
    ap.add_argument("--only", default="", help="comma-separated variant names")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    explosive = (Path(__file__).resolve().parent.parent / "data/explosives/tnt.toml").as_posix()
    names = [n for n in VARIANTS if not args.only or n in args.only.split(",")]
    print("| variant | " + " | ".join(f"peak p / speed at {int(g * 1000)} mm" for g in (0.02, 0.05, 0.09)) + " |")
    print("|---|---|---|---|")
    for name in names:
        width, length, plane, gauges, end = VARIANTS[name]
        case = out / f"{name}.toml"
        case.write_text(case_text(name, width, length, plane, gauges, end, explosive))
        subprocess.run([args.exe, "run", str(case), "-o", str(out / name), "-q", "--threads", args.threads],
                       check=True)
        cells = [f"{p / 1e9:.2f} GPa / {v:.0f} m/s" for p, v in peaks(out / name, len(gauges))]
        cells += [""] * (3 - len(cells))
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
