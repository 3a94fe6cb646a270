#!/usr/bin/python3
"""The gas-rock interface stress rule and the directions of the axes (docs/validation.md, "The
interface stress rule"; docs/design.md, "The interface stress depends on the axes").

Runs variants of two cases with numerics.interface_stress = "paper" (Eqs. 26-27) and "mirrored"
and prints, for each:
  * box_ela: tests/verification/cases/elastic_hole_box.toml (the paper's hole and spacing in a
    30 mm block of elastic rock, to 10 us): the cavity's largest radius (the farthest gas
    particle) within 10 degrees of the axes and of the diagonals, at 6 and 10 us;
  * blast_ela, blast_dmg, blast_noplast: cases/rock_blast_2d.toml (the paper's blast) to 20 us,
    its rock elastic (no plasticity, no damage), as shipped (damaging), or damaging without
    plasticity, with gauges at 7, 10, 24 and 40 mm from the centre at 0, 22.5 and 45 degrees: the
    peak radial compression of the first wave (t < 15 us) at each, and how far apart the
    directions are (largest over smallest); for blast_noplast also the cavity's radii;
  * e3d_ela (only when --only names it, 2 x 2-3 min): cases/rock_blast_3d.toml at 0.5 mm in a
    24 mm cube, elastic, to 10 us: the cavity's radii in the charge's mid-plane.
For blast_dmg it also prints the damage zone's extent on the axes and diagonals at each snapshot
(zone_extent: in 5-degree sectors about the four axes and the four diagonals, going out from
6 mm in 0.5 mm rings, the first ring whose rock has a mean damage below 0.5 after one above it); `--zone RUN_DIR` prints the same for
every snapshot of any 2D run (the paper's blast to 340 us, say) and exits.
A run that stops (blow-up: exit 3) is reported with its summary's message.

With --plot PNG it draws box_ela at 10 us, both rules (gas particles red over the rock's pressure).

Usage: /usr/bin/python3 tools/interface_rule_study.py --exe build/blastsph [--out out/interface_rule]
       [--threads 2] [--only box_ela,blast_ela,blast_dmg,e3d_ela] [--plot PNG] [--reuse]
       /usr/bin/python3 tools/interface_rule_study.py --zone RUN_DIR
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RULES = ("paper", "mirrored")
GAUGES = ((0.007, "g7"), (0.010, "g10"), (0.024, "g24"), (0.040, "g40"))
ANGLES = (0.0, 22.5, 45.0)
DEFAULT = ("box_ela", "blast_ela", "blast_dmg", "blast_noplast")


def absolute_data(text: str, case_dir: Path) -> str:
    """The case's material files by absolute path (the variants live in OUT)."""
    return re.sub(r'file = "([^"]+)"', lambda m: f'file = "{(case_dir / m.group(1)).resolve()}"', text)


def elastic(text: str, keys: str = "damage = false\nplasticity = false") -> str:
    rock = re.search(r'file = "[^"]*paper_rock\.toml"', text).group(0)
    return text.replace(rock, rock + "\n" + keys, 1)


def with_rule(text: str, rule: str) -> str:
    return text.replace("[numerics]\n", f'[numerics]\ninterface_stress = "{rule}"\n', 1)


def variant_text(name: str, rule: str) -> str:
    if name == "box_ela":
        src = ROOT / "tests/verification/cases/elastic_hole_box.toml"
        text = absolute_data(src.read_text(), src.parent)
        text = text.replace("[numerics]\n", "[output]\ntimes = [6e-6]\n\n[numerics]\n", 1)
    elif name in ("blast_ela", "blast_dmg", "blast_noplast"):
        src = ROOT / "cases/rock_blast_2d.toml"
        text = absolute_data(src.read_text(), ROOT)
        text = text.split("[[gauge]]")[0]
        text = re.sub(r"end_time = [0-9.e-]+", "end_time = 20e-6", text)
        text = re.sub(r"times = \[[^\]]*\]", "times = [10e-6]", text)
        if name == "blast_ela":
            text = elastic(text)
        if name == "blast_noplast":
            text = elastic(text, "plasticity = false")
        for r, g in GAUGES:
            for deg in ANGLES:
                c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
                text += f'\n[[gauge]]\nname = "{g}_{deg:g}"\nposition = [{r * c:.9f}, {r * s:.9f}]\n'
    elif name == "e3d_ela":
        src = ROOT / "cases/rock_blast_3d.toml"
        text = elastic(absolute_data(src.read_text(), ROOT)).split("[[gauge]]")[0]
        text = text.replace("spacing = 1.25e-3", "spacing = 0.5e-3")
        text = text.replace("min = [-0.02, -0.02, -0.02], max = [0.02, 0.02, 0.02]",
                            "min = [-0.012, -0.012, -0.012], max = [0.012, 0.012, 0.012]")
        text = text.replace("z_min = -0.012, z_max = 0.012", "z_min = -0.006, z_max = 0.006")
        text = re.sub(r"end_time = [0-9.e-]+", "end_time = 10e-6", text)
        text = re.sub(r"times = \[[^\]]*\]", "times = [5e-6]", text)
    else:
        raise SystemExit(f"unknown variant {name}")
    return with_rule(text, rule)


def run(exe: str, case: Path, out: Path, threads: int, reuse: bool) -> dict:
    if not (reuse and (out / "summary.json").exists()):
        subprocess.run([exe, "run", str(case), "-o", str(out), "-q", "--threads", str(threads)], check=False)
    return json.loads((out / "summary.json").read_text())


def gas_points(vtu: Path, dim: int):
    """Positions of the gas (material 1) particles of a snapshot, via meshio."""
    import meshio
    import numpy as np
    m = meshio.read(str(vtu))
    gas = m.point_data["material"].ravel() == 1
    x = m.points[gas]
    if dim == 3:
        x = x[np.abs(x[:, 2]) < 2e-3]  # the charge's mid-plane
    return x, m


def cavity_radii(vtu: Path, dim: int = 2) -> tuple[float, float]:
    import numpy as np
    x, _ = gas_points(vtu, dim)
    r = np.hypot(x[:, 0], x[:, 1])
    deg = np.degrees(np.arctan2(x[:, 1], x[:, 0])) % 90
    return float(r[(deg < 10) | (deg > 80)].max()), float(r[np.abs(deg - 45) < 10].max())


def zone_extent(vtu: Path) -> tuple[float, float]:
    """Where the rock's damage zone ends on the axes and on the diagonals (see the module doc)."""
    import meshio
    import numpy as np
    m = meshio.read(str(vtu))
    x = m.points
    rock = m.point_data["material"].ravel() == 0
    damage = m.point_data["damage"].ravel()
    r = np.hypot(x[:, 0], x[:, 1])
    deg = np.degrees(np.arctan2(x[:, 1], x[:, 0])) % 90
    ends = []
    for centre in (0.0, 45.0):
        sector = rock & (np.abs(((deg - centre + 45) % 90) - 45) < 5)
        end, inside = float("nan"), False
        for lo in np.arange(6e-3, 50e-3, 0.5e-3):
            ring = sector & (r >= lo) & (r < lo + 0.5e-3)
            if not ring.any():
                continue
            if damage[ring].mean() >= 0.5:
                inside = True
            elif inside:
                end = float(lo)
                break
        ends.append(end)
    return ends[0], ends[1]


def print_zones(run_dir: Path, label: str) -> None:
    for snap in sorted((run_dir / "snapshots").glob("snap_*.vtu"))[1:]:
        axes, diag = zone_extent(snap)
        print(f"{label} | {snap.name}: damage zone ends {axes * 1e3:.1f} mm on the axes, {diag * 1e3:.1f} mm on the "
              f"diagonals")


def first_wave_peak(path: Path, before: float = 15e-6) -> float:
    """Largest radial compression (-sigma_rr, Pa) at a gauge before `before`."""
    rows = [r for r in csv.DictReader(path.open()) if float(r["t"]) < before]
    th = math.atan2(float(rows[0]["y"]), float(rows[0]["x"]))
    c, s = math.cos(th), math.sin(th)
    return max(-(c * c * float(r["sxx"]) + s * s * float(r["syy"]) + 2 * c * s * float(r["sxy"])) for r in rows)


def report(name: str, rule: str, out: Path, summary: dict) -> None:
    status = summary.get("status", "?")
    head = f"{name:10s} {rule:9s} {status:10s} steps {summary.get('steps', '?'):>5}"
    if status != "completed":
        print(head, "|", summary.get("message", "")[:160])
    snaps = sorted((out / "snapshots").glob("snap_*.vtu"))
    if name in ("box_ela", "e3d_ela"):
        for snap in snaps[1:]:
            axes, diag = cavity_radii(snap, 3 if name == "e3d_ela" else 2)
            print(f"{head} | {snap.name}: cavity radius along the axes {axes * 1e3:.2f} mm, diagonals "
                  f"{diag * 1e3:.2f} mm, ratio {axes / diag:.3f}")
    else:
        cells = []
        for _, g in GAUGES:
            peaks = [first_wave_peak(out / "gauges" / f"{g}_{deg:g}.csv") / 1e9 for deg in ANGLES]
            cells.append(f"{g}: " + " / ".join(f"{p:.2f}" for p in peaks) + f" ({max(peaks) / min(peaks) - 1:+.0%})")
        print(f"{head} | first-wave -sigma_rr (GPa) at 0 / 22.5 / 45 deg: " + "  ".join(cells))
        if name == "blast_dmg":
            print_zones(out, head)
        if name == "blast_noplast":
            for snap in snaps[1:]:
                axes, diag = cavity_radii(snap)
                print(f"{head} | {snap.name}: cavity radius along the axes {axes * 1e3:.2f} mm, diagonals "
                      f"{diag * 1e3:.2f} mm")


def plot(out: Path, png: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, axs = plt.subplots(1, 2, figsize=(11, 5.2))
    for ax, rule in zip(axs, RULES):
        snap = sorted((out / f"box_ela_{rule}" / "snapshots").glob("snap_*.vtu"))[-1]
        _, m = gas_points(snap, 2)
        x, gas = m.points, m.point_data["material"].ravel() == 1
        p = m.point_data["pressure"].ravel()
        sc = ax.scatter(x[~gas, 0] * 1e3, x[~gas, 1] * 1e3, c=p[~gas] / 1e9, s=1.2, cmap="RdBu_r", vmin=-3, vmax=3)
        ax.scatter(x[gas, 0] * 1e3, x[gas, 1] * 1e3, c="k", s=1.2)
        axes, diag = cavity_radii(snap)
        ax.set_title(f'interface_stress = "{rule}", 10 us\ncavity {axes * 1e3:.1f} mm on the axes, '
                     f'{diag * 1e3:.1f} mm diagonally', fontsize=10)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_aspect("equal")
        ax.set_xlim(-15, 15)
        ax.set_ylim(-15, 15)
    fig.colorbar(sc, ax=axs, label="rock pressure (GPa); products black")
    fig.savefig(png, dpi=90)
    print(f"wrote {png}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", default=str(ROOT / "build/blastsph"))
    ap.add_argument("--out", default="out/interface_rule")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--only", default=",".join(DEFAULT))
    ap.add_argument("--plot")
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--zone", help="print the damage zone's extent for every snapshot of this run folder, and exit")
    a = ap.parse_args()
    if a.zone:
        print_zones(Path(a.zone), a.zone)
        return
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in a.only.split(","):
        for rule in RULES:
            case = out / f"{name}_{rule}.toml"
            case.write_text(variant_text(name, rule))
            run_dir = out / f"{name}_{rule}"
            report(name, rule, run_dir, run(a.exe, case, run_dir, a.threads, a.reuse))
    if a.plot:
        plot(out, Path(a.plot))


if __name__ == "__main__":
    sys.exit(main())
