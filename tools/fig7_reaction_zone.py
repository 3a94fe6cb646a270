#!/usr/bin/python3
"""Fig. 7 of the paper: peak detonation pressure vs time for several reaction-zone lengths w.

For each w, a copy of the 1D TNT case is written with its [burn] section replaced by
``reaction_zone = w`` (Delta t_b = w / D_CJ), profile output every --dt-out seconds and no VTU,
and run with ``blastsph run -q --threads N``. From each profile the peak pressure (max p over
particles) and the front position (x of that maximum) are taken. The mean of the peak pressure
over the profiles whose front is past --x-past (0.05 m) is tabulated against P_CJ.

Usage:
    /usr/bin/python3 tools/fig7_reaction_zone.py --exe build/blastsph --out /tmp/fig7 \
        [--case cases/tnt_1d.toml] [--zones 0,2.5e-5,5e-5,7.5e-5,1e-4] [--end-time T] \
        [--dt-out 5e-7] [--threads 1] [--reuse] [--plot-only]

Outputs in --out: fig7_peak_pressure.png, fig7_table.csv, fig7_table.md, fig7_history.csv,
runs/w_<w>/{case.toml,run/} (the temporary cases and their run directories).
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from plotlib import (JWL, find_exe, jwl_params, load_case, read_gauges, read_profiles,  # noqa: E402
                     read_summary, repo_root, run_case, write_case)

GPa = 1e-9
US = 1e6
MM = 1e3


def region_spacing(case):
    sp = [float(r["spacing"]) for r in case.get("region", []) if "spacing" in r]
    return min(sp) if sp else float("nan")


def make_case(base, w, end_time, dt_out):
    """The case dict for reaction-zone length w."""
    c = dict(base)
    c["case"] = dict(base["case"])
    c["case"]["name"] = f"{base['case'].get('name', 'case')}_w{w:g}"
    if end_time is not None:
        c["case"]["end_time"] = float(end_time)
    T = float(c["case"]["end_time"])
    c["burn"] = {"reaction_zone": float(w)}
    out = dict(base.get("output", {}))
    n = int(np.floor(T / dt_out * (1 + 1e-9)))
    times = [round(k * dt_out, 15) for k in range(1, n + 1)]
    times = [t for t in times if t <= T]
    out["times"] = times
    out["vtu"] = False
    out["profiles"] = True
    c["output"] = out
    return c


def analyse(run_dir, x_past):
    """Peak pressure history of a run and the statistics once the front is past x_past."""
    hist = []
    for t, p in read_profiles(run_dir):
        if t <= 0:
            continue
        i = int(np.argmax(p["p"]))
        yb = np.nonzero(p["Y"] > 0)[0]
        hist.append({"t": t, "p_max": float(p["p"][i]), "x_pmax": float(p["x"][i]),
                     "x_burn": float(p["x"][yb.max()]) if yb.size else float("nan")})
    past = [h for h in hist if h["x_pmax"] > x_past]
    pk = np.array([h["p_max"] for h in past])
    gauges = read_gauges(run_dir)
    g_peak = {name: float(g["p"].max()) for name, g in gauges.items()}
    return {
        "history": hist,
        "n_past": len(past),
        "mean_peak": float(pk.mean()) if pk.size else float("nan"),
        "std_peak": float(pk.std()) if pk.size else float("nan"),
        "min_peak": float(pk.min()) if pk.size else float("nan"),
        "max_peak": float(pk.max()) if pk.size else float("nan"),
        "max_peak_all": max((h["p_max"] for h in hist), default=float("nan")),
        "gauge_peak": g_peak,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", help="blastsph executable (default <repo>/build/blastsph)")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--case", default=str(repo_root() / "cases" / "tnt_1d.toml"))
    ap.add_argument("--zones", default="0,2.5e-5,5e-5,7.5e-5,1e-4",
                    help="comma-separated reaction-zone lengths w (m)")
    ap.add_argument("--end-time", type=float, default=None, help="end time (s); default the case's")
    ap.add_argument("--dt-out", type=float, default=0.5e-6, help="profile output interval (s)")
    ap.add_argument("--x-past", type=float, default=0.05,
                    help="average the peak pressure over profiles whose front is past this x (m)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--p-cj", type=float, default=None,
                    help="reference CJ pressure (Pa); default the data file's P_cj (TNT: 21.0 GPa)")
    ap.add_argument("--reuse", action="store_true", help="skip runs whose summary.json says completed")
    ap.add_argument("--plot-only", action="store_true", help="only analyse existing runs")
    args = ap.parse_args(argv)

    case_path = Path(args.case)
    if not case_path.is_absolute() and not case_path.exists():
        case_path = repo_root() / case_path
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = load_case(case_path)
    mat = jwl_params(base, case_path)
    eos = JWL.from_table(mat)
    cj = eos.cj()
    p_cj = args.p_cj if args.p_cj is not None else float(mat.get("P_cj", cj["p"]))
    dx = region_spacing(base)
    zones = [float(z) for z in args.zones.split(",") if z.strip()]
    exe = None if args.plot_only else find_exe(args.exe)

    results = []
    for w in zones:
        wdir = out / "runs" / f"w_{w:g}"
        run_dir = wdir / "run"
        c = make_case(base, w, args.end_time, args.dt_out)
        if not args.plot_only:
            done = False
            if args.reuse and (run_dir / "summary.json").exists():
                done = read_summary(run_dir).get("status") == "completed"
            if not done:
                cpath = write_case(c, wdir / "case.toml", case_path,
                                   header=f"generated by tools/fig7_reaction_zone.py from {case_path}: "
                                          f"reaction_zone = {w:g} m")
                t0 = time.time()
                print(f"w = {w:g} m: running {cpath} ...", flush=True)
                run_case(exe, cpath, run_dir, threads=args.threads, quiet=True, log=wdir / "run.log")
                print(f"   done in {time.time() - t0:.1f} s", flush=True)
        summ = read_summary(run_dir)
        if summ.get("status") != "completed":
            print(f"warning: w = {w:g}: run status {summ.get('status')}: {summ.get('message', '')}")
        res = analyse(run_dir, args.x_past)
        res.update({"w": w, "w_dx": w / dx, "status": summ.get("status"), "wall_s": summ.get("wall_time_s")})
        results.append(res)
        print(f"   w = {w:g} m (w/dx = {w / dx:g}): mean peak after x > {args.x_past:g} m = "
              f"{res['mean_peak'] * GPa:.3f} GPa over {res['n_past']} profiles "
              f"(min {res['min_peak'] * GPa:.3f}, max {res['max_peak'] * GPa:.3f}); "
              f"ratio {res['mean_peak'] / p_cj:.4f}", flush=True)

    # ---- tables
    with (out / "fig7_table.csv").open("w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(["w_m", "w_over_dx", "mean_peak_p_GPa", "ratio_to_PCJ", "std_peak_p_GPa",
                     "min_peak_p_GPa", "max_peak_p_GPa", "n_profiles", "gauge_peak_p_GPa"])
        for r in results:
            gp = ";".join(f"{v * GPa:.4f}" for v in r["gauge_peak"].values())
            wr.writerow([f"{r['w']:g}", f"{r['w_dx']:g}", f"{r['mean_peak'] * GPa:.4f}",
                         f"{r['mean_peak'] / p_cj:.4f}", f"{r['std_peak'] * GPa:.4f}",
                         f"{r['min_peak'] * GPa:.4f}", f"{r['max_peak'] * GPa:.4f}", r["n_past"], gp])
    gnames = list(results[0]["gauge_peak"]) if results else []
    lines = [
        f"Peak pressure of the 1D {mat.get('name', '')} detonation vs reaction-zone length "
        f"(dx = {dx:g} m; P_CJ = {p_cj * GPa:g} GPa; mean over profiles every {args.dt_out * US:g} µs "
        f"with the front (x of max p) past {args.x_past:g} m)",
        "",
        "| w (m) | w/dx | mean peak p after front passed %g m (GPa) | ratio to P_CJ | min / max (GPa) | profiles |%s"
        % (args.x_past, "".join(f" gauge {g} peak (GPa) |" for g in gnames)),
        "|---|---|---|---|---|---|" + "---|" * len(gnames),
    ]
    for r in results:
        lines.append(f"| {r['w']:g} | {r['w_dx']:g} | {r['mean_peak'] * GPa:.3f} | {r['mean_peak'] / p_cj:.4f} | "
                     f"{r['min_peak'] * GPa:.3f} / {r['max_peak'] * GPa:.3f} | {r['n_past']} |"
                     + "".join(f" {r['gauge_peak'][g] * GPa:.3f} |" for g in gnames))
    (out / "fig7_table.md").write_text("\n".join(lines) + "\n")
    with (out / "fig7_history.csv").open("w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(["w_m", "t_s", "p_max_Pa", "x_pmax_m", "x_burn_front_m"])
        for r in results:
            for h in r["history"]:
                wr.writerow([f"{r['w']:g}", f"{h['t']:.6e}", f"{h['p_max']:.6e}", f"{h['x_pmax']:.6e}",
                             f"{h['x_burn']:.6e}"])
    (out / "fig7_results.json").write_text(json.dumps({"p_cj": p_cj, "cj_python": cj, "dx": dx,
                                                        "results": results}, indent=2))
    print((out / "fig7_table.md").read_text())

    # ---- figure
    from plotlib.style import colors, plt, savefig

    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), gridspec_kw={"width_ratios": [1.6, 1]})
    ax = axes[0]
    cs = colors(len(results), "viridis", 0.0, 0.9)
    for r, c in zip(results, cs):
        t = np.array([h["t"] for h in r["history"]])
        p = np.array([h["p_max"] for h in r["history"]])
        ax.plot(t * US, p * GPa, "o-", color=c, ms=3, lw=1.2,
                label=f"w = {r['w']:g} m (w/dx = {r['w_dx']:g})")
    ax.axhline(p_cj * GPa, color="r", ls="--", lw=1, label=f"$P_{{CJ}}$ = {p_cj * GPa:g} GPa")
    t_past = args.x_past / cj["D"]
    ax.axvline(t_past * US, color="0.4", ls=":", lw=1)
    ax.text(t_past * US, ax.get_ylim()[0], f" front at x = {args.x_past * MM:g} mm", fontsize=8,
            color="0.3", va="bottom")
    ax.set_xlim(left=0)
    ax.set_xlabel("t (µs)")
    ax.set_ylabel("peak pressure (GPa)")
    ax.set_title(f"Fig. 7: peak pressure vs time, dx = {dx:g} m")
    ax.legend(loc="best")
    ax = axes[1]
    wd = np.array([r["w_dx"] for r in results])
    mp = np.array([r["mean_peak"] for r in results])
    lo = np.array([r["min_peak"] for r in results])
    hi = np.array([r["max_peak"] for r in results])
    ax.errorbar(wd, mp * GPa, yerr=[(mp - lo) * GPa, (hi - mp) * GPa], fmt="ko-", capsize=3, ms=5,
                label=f"mean (bars: min-max) after x > {args.x_past * MM:g} mm")
    ax.axhline(p_cj * GPa, color="r", ls="--", lw=1, label="$P_{CJ}$")
    ax.set_xlabel("reaction-zone length w / dx")
    ax.set_ylabel("peak pressure (GPa)")
    ax.set_title("steady peak pressure vs reaction-zone length")
    ax.legend(loc="upper right")
    fig.tight_layout()
    savefig(fig, out / "fig7_peak_pressure.png")


if __name__ == "__main__":
    main()
