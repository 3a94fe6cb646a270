#!/usr/bin/python3
"""Why the 2D slab's centre-line peak stays under P_CJ: point against plane initiation, narrow
against wide slab, at the paper's resolution (docs/validation.md, "2D TNT slab").

Writes variants of cases/tnt_slab_2d.toml (same spacing, h0, reaction zone and explosive) into
OUT, runs them with blastsph and prints the peak pressure and speed at the centre-line gauges:
  * w10_point_L100: the paper's case itself (10 mm wide, point detonator), gauges 20/50/90 mm;
  * w10_plane_L100: the same slab lit along its whole short edge by a plane detonator
    (`normal = [0, 1]`), gauges 20/50/90 mm;
  * w10_plane_L60: the plane-lit slab cut to 60 mm (gauges 20/50 mm), the test bed for the
    plane front's instability (with --refine 2);
  * w30_point_L60 and w30_plane_L60: a 30 mm wide slab, 60 mm long, gauges 20/50 mm;
  * w10_point_L30: the paper's slab cut to 30 mm, to 5 us (gauge 20 mm): with --refine 3
    --gradient-correction the reproducer of the corrected scheme's blow-up in the thinning
    products (4.46 us, 3.5 min on 2 threads) before escaping particles left the calculation;
  * w10_point_L10: a 10 mm x 10 mm slab to 10 us (gauge 5 mm), which with --refine 3 blew up
    with plain SPH too before that change (docs/validation.md).
  These two run only when --only names them.
The plane front reaches P_CJ at this resolution (and overshoots it: a lattice-aligned plane front
is unstable at h = 1.2 dx, see docs/validation.md); the point-lit (diverging) front does not, and
the slab width does not change it (the side release does not reach the peak). Compare with
tools/lagrange_burn.py, the converged 1D planar and cylindrical solutions of the same model.

With --plot PNG it also draws the centre-line peaks against distance with the converged model
(tools/lagrange_burn.py, cylindrical, dr = 20 um, cfl 0.2: within 0.1 GPa of its finest run) and
the exact planar end state (the weak point), and the runs with the gradient correction
(--gradient-correction, names _gc) of the paper's slab and its plane-lit twin when OUT has them;
--reuse skips variants whose run is already in OUT.

Usage: /usr/bin/python3 tools/slab_front_study.py --exe build/blastsph [--out out/slab_front]
       [--threads 2] [--only NAME,...] [--plot docs/img/slab_front.png] [--reuse] [--refine K]
       [--gradient-correction] [--continuity volume]
A run that stops (blow-up: exit 3) is reported in its row with its summary's message, and the
study goes on.
"""
from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tomllib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lagrange_burn  # noqa: E402

SPACING = 1.25e-4
VARIANTS = {  # name: (width m, length m, plane front, gauges m, end time s)
    "w10_point_L100": (0.01, 0.1, False, (0.02, 0.05, 0.09), 13.6e-6),
    "w10_plane_L100": (0.01, 0.1, True, (0.02, 0.05, 0.09), 13.6e-6),
    "w10_plane_L60": (0.01, 0.06, True, (0.02, 0.05), 7.7e-6),
    "w30_point_L60": (0.03, 0.06, False, (0.02, 0.05), 7.7e-6),
    "w30_plane_L60": (0.03, 0.06, True, (0.02, 0.05), 7.7e-6),
    "w10_point_L30": (0.01, 0.03, False, (0.02,), 5e-6),
    "w10_point_L10": (0.01, 0.01, False, (0.005,), 1e-5),
}
ON_REQUEST = {"w10_point_L30", "w10_point_L10"}  # run only when --only names it


def case_text(name, width, length, plane, gauges, end, explosive, spacing=SPACING, corrected=False,
              continuity="paper"):
    half = width / 2
    lines = [
        f'[case]\nname = "{name}"\ndimension = 2\nend_time = {end}\n',
        f'[[material]]\nname = "tnt"\nfile = "{explosive}"\n',
        f'[[region]]\nmaterial = "tnt"\nspacing = {spacing}\nh_factor = 1.2\n'
        f'shape = {{ type = "box", min = [{-half}, 0.0], max = [{half}, {length}] }}\n',
        '[burn]\nreaction_zone = 6e-4\n',
        '[output]\ntimes = []\nvtu = false\n',
    ]
    numerics = []
    if corrected:  # the opt-in kernel-gradient correction (docs/design.md)
        numerics.append("gradient_correction = true")
    if continuity != "paper":
        numerics.append(f'continuity = "{continuity}"')
    if numerics:
        lines.append("[numerics]\n" + "\n".join(numerics) + "\n")
    if plane:  # the whole edge y = 0 lit at t = 0: t_b = y / D for every particle
        lines.append("[[detonator]]\nposition = [0.0, 0.0]\nnormal = [0.0, 1.0]\n")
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


def plot(png, results, explosive):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(explosive, "rb") as fh:
        par = tomllib.load(fh)
    _, _, _, r, peak = lagrange_burn.run(par, "cylindrical", 2e-5, 0.1, 6e-4, [0.09], cfl=0.2,
                                         return_profile=True)
    (_, p_weak), _ = lagrange_burn.rayleigh_hugoniot_points(par, par["D_cj"])
    keep = (r > 2e-3) & (r <= 0.09)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.axhspan(0.95 * par["P_cj"] / 1e9, 1.05 * par["P_cj"] / 1e9, color="0.9", label="P_CJ +- 5%")
    ax.axhline(p_weak / 1e9, color="tab:green", ls="--",
               label=f"planar model, exact (weak point, {p_weak / 1e9:.2f} GPa)")
    ax.plot(r[keep] * 1e3, peak[keep] / 1e9, color="k", label="point-lit model, converged (1D cylindrical hydrocode)")
    styles = {"w10_point_L100": ("o", "tab:red", "SPH, paper's slab (point detonator)"),
              "w30_point_L60": ("x", "tab:red", "SPH, 30 mm wide, point detonator"),
              "w10_plane_L100": ("s", "tab:blue", "SPH, paper's slab lit by a plane front (unstable when refined)"),
              "w10_plane_L60": ("s", "tab:blue", None),
              "w30_plane_L60": ("+", "tab:blue", "SPH, 30 mm wide, plane front"),
              "w10_point_L100_gc": ("o", "tab:purple", "SPH with gradient correction, paper's slab"),
              "w10_plane_L100_gc": ("s", "tab:cyan", "SPH with gradient correction, plane front")}
    for name, (gauges, values) in results.items():
        m, c, label = styles[name]
        ax.plot([g * 1e3 for g in gauges], [v[0] / 1e9 for v in values], m, color=c, ms=8, mfc="none",
                label=label or "_nolegend_")
    ax.set_xlabel("distance from the detonator along the centre line (mm)")
    ax.set_ylabel("peak pressure (GPa)")
    ax.set_title("2D TNT slab, dx = 0.125 mm, w = 0.6 mm: centre-line peaks")
    ax.set_ylim(14, 23)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default="build/blastsph")
    ap.add_argument("--out", default="out/slab_front")
    ap.add_argument("--threads", default="2")
    ap.add_argument("--only", default="", help="comma-separated variant names")
    ap.add_argument("--plot", default="", help="PNG of the peaks against distance with the model")
    ap.add_argument("--reuse", action="store_true", help="keep runs already in OUT")
    ap.add_argument("--refine", type=int, default=1,
                    help="divide the spacing (and so h0 = 1.2 dx) by this factor; names get _xK")
    ap.add_argument("--gradient-correction", action="store_true",
                    help="turn on numerics.gradient_correction; names get _gc")
    ap.add_argument("--continuity", default="paper", choices=("paper", "volume"),
                    help="numerics.continuity; names get _vol for volume")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    explosive = (Path(__file__).resolve().parent.parent / "data/explosives/tnt.toml").as_posix()
    names = [n for n in VARIANTS if n in args.only.split(",")] if args.only else \
        [n for n in VARIANTS if n not in ON_REQUEST]
    results = {}
    print("| variant | " + " | ".join(f"peak p / speed at {int(g * 1000)} mm" for g in (0.02, 0.05, 0.09))
          + " | energy drift |")
    print("|---|---|---|---|---|")
    for variant in names:
        width, length, plane, gauges, end = VARIANTS[variant]
        name = variant if args.refine == 1 else f"{variant}_x{args.refine}"
        name += "_gc" if args.gradient_correction else ""
        name += "_vol" if args.continuity == "volume" else ""
        case = out / f"{name}.toml"
        case.write_text(case_text(name, width, length, plane, gauges, end, explosive, SPACING / args.refine,
                                  args.gradient_correction, args.continuity))
        if not (args.reuse and (out / name / "summary.json").exists()):
            (out / name / "summary.json").unlink(missing_ok=True)  # no stale message below
            run = subprocess.run([args.exe, "run", str(case), "-o", str(out / name), "-q", "--threads",
                                  args.threads], stderr=subprocess.PIPE, text=True)
            if run.returncode != 0:  # a blow-up (exit 3): report it and go on
                summary_file = out / name / "summary.json"
                reason = json.loads(summary_file.read_text()).get("message", "") if summary_file.exists() \
                    else run.stderr.strip()
                print(f"| {name} | run stopped (exit {run.returncode}): {reason} | | | |", flush=True)
                continue
        values = peaks(out / name, len(gauges))
        results[variant] = (gauges, values)
        cells = [f"{p / 1e9:.2f} GPa / {v:.0f} m/s" for p, v in values]
        cells += [""] * (3 - len(cells))
        summary = json.loads((out / name / "summary.json").read_text())
        cells.append(f"{summary['relative_energy_drift']:.1e}")
        label = name if gauges == VARIANTS["w10_point_L100"][3][:len(gauges)] else \
            f"{name} (gauges at {', '.join(f'{g * 1000:g}' for g in gauges)} mm)"
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)
    if args.plot:
        for variant in ("w10_point_L100", "w10_plane_L100"):  # corrected runs already in OUT, if any
            name = f"{variant}_gc"
            if not args.gradient_correction and args.refine == 1 and (out / name / "summary.json").exists():
                gauges = VARIANTS[variant][3]
                results[name] = (gauges, peaks(out / name, len(gauges)))
        plot(args.plot, results, explosive)
        print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
