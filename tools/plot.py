#!/usr/bin/python3
"""Plots of blastsph runs against the paper's figures and exact solutions.

Usage:
    /usr/bin/python3 tools/plot.py KIND RUN_DIR CASE.toml [--exe PATH] [--out DIR]

KIND:
    tnt_1d   Fig. 5 (rho, p, v, Y profiles vs the exact CJ + Taylor-wave solution),
             Fig. 6 (p-V path vs product Hugoniot and Rayleigh line, CJ point),
             peak pressure / front position vs time, gauge histories vs exact.
             -> fig5_profiles.png, fig5_front_zoom.png, fig6_pv.png, peak_pressure.png,
                tnt_1d_metrics.json
    sod      rho, v, p, e at the final profile time vs the exact Riemann solution on [0, 1]
             -> sod.png, sod_errors.json
    gauges   time histories of every gauge of a run (p, velocity, Y, density) -> gauges.png

The exact solutions come from ``blastsph exact CASE --time T``; the CJ state, Hugoniot and
Rayleigh line are computed here (tools/plotlib/jwl.py) from the explosive's data file.
New kinds: write a function ``plot_<kind>(args)`` and register it in KINDS.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from plotlib import (JWL, find_exe, jwl_params, load_case, material_table,  # noqa: E402
                     read_gauges, read_profiles, run_exact)
from plotlib.style import colors, plt, savefig  # noqa: E402

GPa = 1e-9
MM = 1e3
US = 1e6


# ---------------------------------------------------------------------------------------------
# helpers

def _profile_selection(case, profiles, times_arg=None):
    """Profiles to plot: the requested times, else the case's [output] times, else all t > 0."""
    want = None
    if times_arg:
        want = [float(x) for x in times_arg.split(",")]
    elif case.get("output", {}).get("times"):
        want = [float(x) for x in case["output"]["times"] if float(x) > 0]
    if not want:
        return [(t, p) for t, p in profiles if t > 0]
    sel = []
    for w in want:
        best = min(profiles, key=lambda tp: abs(tp[0] - w))
        if abs(best[0] - w) <= 1e-3 * max(w, 1e-300) + 1e-12:
            sel.append(best)
        else:
            print(f"warning: no profile at t = {w:g} s (closest {best[0]:g} s)")
    return sel


def _front_position(prof, p_frac=0.5):
    """SPH detonation-front position: the leading x where p exceeds p_frac of the maximum."""
    p = prof["p"]
    if p.max() <= 0:
        return np.nan
    idx = np.nonzero(p >= p_frac * p.max())[0]
    return float(prof["x"][idx.max()])


def _burn_front(prof):
    """Leading particle with Y > 0 (position of the program-burn front)."""
    idx = np.nonzero(prof["Y"] > 0)[0]
    return float(prof["x"][idx.max()]) if idx.size else np.nan


# ---------------------------------------------------------------------------------------------
# tnt_1d: Figs. 5 and 6 of the paper

def plot_tnt_1d(args):
    run, case_path, out = Path(args.run_dir), Path(args.case), Path(args.out)
    exe = find_exe(args.exe)
    case = load_case(case_path)
    mat = jwl_params(case, case_path)
    eos = JWL.from_table(mat)
    cj = eos.cj()
    rho0 = eos.rho0
    profiles = read_profiles(run)
    if not profiles:
        raise SystemExit(f"{run}: no profiles")
    sel = _profile_selection(case, profiles, args.times)
    cols = colors(len(sel), "plasma", 0.0, 0.8)
    exact = {t: run_exact(exe, case_path, t, points=4000) for t, _ in sel}
    x_end = max(float(r["shape"]["max"]) if np.isscalar(r["shape"]["max"]) else float(r["shape"]["max"][0])
                for r in case.get("region", []))

    # ---- Fig. 5: four panels of profiles
    fields = [("rho", r"density $\rho$ (kg/m$^3$)", 1.0), ("p", "pressure $p$ (GPa)", GPa),
              ("v", "velocity $v$ (m/s)", 1.0), ("Y", "burn fraction $Y$", 1.0)]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    xmin = min(p["x"].min() for _, p in sel) * MM
    for ax, (key, label, scale) in zip(axes.flat, fields):
        for (t, prof), c in zip(sel, cols):
            ex = exact[t]
            ok = np.isfinite(ex[key])
            ax.plot(ex["x"][ok] * MM, ex[key][ok] * scale, "-", color=c, lw=3.2, alpha=0.35,
                    solid_capstyle="butt")
            ax.plot(prof["x"] * MM, prof[key] * scale, "-", color=c, lw=0.7)
            k = max(1, len(prof["x"]) // 120)
            ax.plot(prof["x"][::k] * MM, prof[key][::k] * scale, "o", color=c, ms=2.6, mfc="none",
                    markeredgewidth=0.7)
        ax.set_ylabel(label)
        ax.set_xlim(xmin - 2, x_end * MM + 2)
    for ax in axes[1]:
        ax.set_xlabel("x (mm)")
    # legend: times (colour) and style (SPH vs exact)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=c, lw=2, label=f"t = {t * US:g} µs") for (t, _), c in zip(sel, cols)]
    handles += [Line2D([], [], color="k", lw=3.2, alpha=0.35, label="exact (CJ + Taylor wave)"),
                Line2D([], [], color="k", marker="o", mfc="none", ls="-", lw=0.7, ms=3,
                       label="SPH (line: all particles, markers: every %d-th)" % max(1, len(sel[0][1]["x"]) // 120))]
    axes[0, 0].legend(handles=handles, loc="upper left")
    axes[0, 1].axhline(cj["p"] * GPa, color="0.5", ls=":", lw=1)
    axes[0, 1].text(xmin, cj["p"] * GPa, f" $P_{{CJ}}$ = {cj['p'] * GPa:.2f} GPa", va="bottom", fontsize=8,
                    color="0.3")
    fig.suptitle(f"1D {mat.get('name', 'explosive')} detonation ({case['case'].get('name', '')}): "
                 f"SPH vs exact  (Fig. 5)", fontsize=11)
    fig.tight_layout()
    savefig(fig, out / "fig5_profiles.png")

    # ---- zoom on the fronts (reaction zone structure): p and Y within a few mm of each front
    fig, axes = plt.subplots(1, len(sel), figsize=(4.2 * len(sel), 3.6), squeeze=False)
    for ax, (t, prof), c in zip(axes[0], sel, cols):
        ex = exact[t]
        xf = cj["D"] * t
        m = (prof["x"] > xf - 3e-3) & (prof["x"] < xf + 1e-3)
        me = (ex["x"] > xf - 3e-3) & (ex["x"] < xf + 1e-3)
        ax.plot(ex["x"][me] * MM, ex["p"][me] * GPa, "-", color="k", lw=1.4, label="exact")
        ax.plot(prof["x"][m] * MM, prof["p"][m] * GPa, "o-", color=c, ms=2.5, lw=0.6, label="SPH p")
        ax.axvline(xf * MM, color="0.5", ls=":", lw=1)
        ax.set_xlabel("x (mm)")
        ax.set_title(f"t = {t * US:g} µs (front D t = {xf * MM:.2f} mm)")
        ax2 = ax.twinx()
        ax2.plot(prof["x"][m] * MM, prof["Y"][m], "s--", color="tab:green", ms=2, lw=0.6, label="SPH Y")
        ax2.set_ylim(-0.05, 1.6)
        ax2.grid(False)
        ax2.set_ylabel("Y", color="tab:green")
        if ax is axes[0][0]:
            ax.set_ylabel("p (GPa)")
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = ax2.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, loc="upper left")
    fig.tight_layout()
    savefig(fig, out / "fig5_front_zoom.png")

    # ---- Fig. 6: p-V plane (full view and zoom on the reaction zone)
    window = args.window
    gauges = read_gauges(run)
    gcols = ["tab:green", "tab:cyan", "tab:olive", "tab:brown"]
    markers = ["o", "s", "^", "D", "v", "P"]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.6))
    p_top = max(30.0, 1.1 * max(p["p"].max() for _, p in sel) * GPa)
    for ax, (vlo, vhi, ptop) in zip(axes, [(0.5, 1.8, p_top), (0.68, 1.02, 1.2 * max(cj["p"], max(p["p"].max() for _, p in sel)) * GPa)]):
        V = np.linspace(max(vlo, 0.45), vhi, 600)
        ax.plot(V, eos.hugoniot(V) * GPa, "k-", lw=1.8, label="product Hugoniot $p_H(V)$")
        Vr = np.linspace(max(vlo, 0.5), 1.0, 100)
        ax.plot(Vr, eos.rayleigh(Vr, cj["D"]) * GPa, "b--", lw=1.4,
                label=f"Rayleigh line, D = {cj['D']:.0f} m/s")
        Vs = np.linspace(cj["V"], vhi, 300)
        ax.plot(Vs, eos.isentrope(Vs, cj) * GPa, "-", color="0.6", lw=1.0, label="isentrope through CJ")
        for (name, g), c in zip(gauges.items(), gcols):
            ax.plot(rho0 / g["rho"], g["p"] * GPa, "-", color=c, lw=1.0, alpha=0.9,
                    label=f"gauge {name} (x = {g['x'][0] * MM:.1f} mm): particle path")
        for (t, prof), c, mk in zip(sel, cols, markers):
            xf = _burn_front(prof)
            m = (prof["x"] >= xf - window) & (prof["x"] <= xf + 2 * prof["h"].max())
            ax.plot(rho0 / prof["rho"][m], prof["p"][m] * GPa, mk, color=c, ms=4.5, mfc="none",
                    markeredgewidth=0.9, label=f"SPH particles, t = {t * US:g} µs")
        ax.plot([cj["V"]], [cj["p"] * GPa], "r*", ms=15, zorder=5,
                label=f"CJ: V = {cj['V']:.4f}, p = {cj['p'] * GPa:.2f} GPa")
        ax.set_xlim(vlo, vhi)
        ax.set_ylim(0, ptop)
        ax.set_xlabel(r"relative volume $V = \rho_0/\rho$")
        ax.set_ylabel("pressure p (GPa)")
    axes[0].set_title(f"p-V plane, {mat.get('name', '')} (Fig. 6); SPH: particles from "
                      f"{window * MM:g} mm behind the burn front to the front")
    axes[1].set_title("zoom: reaction zone and CJ point")
    axes[0].legend(loc="upper right")
    fig.tight_layout()
    savefig(fig, out / "fig6_pv.png")

    # ---- peak pressure and front position vs time; gauge p(t) vs exact
    tt = np.array([t for t, _ in profiles if t > 0])
    pk = np.array([p["p"].max() for t, p in profiles if t > 0])
    xf_p = np.array([_front_position(p) for t, p in profiles if t > 0])
    xf_b = np.array([_burn_front(p) for t, p in profiles if t > 0])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    ax = axes[0]
    ax.plot(tt * US, pk * GPa, "ko-", ms=4, label="SPH peak p (max over particles)")
    ax.axhline(cj["p"] * GPa, color="r", ls="--", lw=1, label=f"$P_{{CJ}}$ = {cj['p'] * GPa:.2f} GPa")
    for (name, g), c in zip(gauges.items(), ["tab:green", "tab:cyan", "tab:olive", "tab:brown"]):
        ax.plot(g["t"] * US, g["p"] * GPa, "-", color=c, lw=1.2, label=f"gauge {name} (SPH)")
        tg = g["t"][g["t"] > 0]
        xg = g["x"][g["t"] > 0]
        pe = np.array([eos.taylor_wave(np.array([x]), t, cj=cj)["p"][0] for x, t in zip(xg[::5], tg[::5])])
        ax.plot(tg[::5] * US, pe * GPa, "-", color=c, lw=3.5, alpha=0.35, label=f"gauge {name} (exact)")
    ax.set_xlabel("t (µs)")
    ax.set_ylabel("p (GPa)")
    ax.set_title("peak pressure and gauge history")
    ax.legend(loc="best")
    ax = axes[1]
    dx0 = min(float(r.get("spacing", np.inf)) for r in case.get("region", []))
    ax.plot(tt * US, (xf_b - cj["D"] * tt) * MM, "gs-", ms=5, lw=0.8, label="SPH: leading particle with Y > 0")
    ax.plot(tt * US, (xf_p - cj["D"] * tt) * MM, "bo-", ms=4, lw=0.8, mfc="none",
            label="SPH: leading particle with p > p_max/2")
    ax.plot(tt * US, (np.array([p["x"][np.argmax(p["p"])] for t, p in profiles if t > 0]) - cj["D"] * tt) * MM,
            "k^-", ms=4, lw=0.8, mfc="none", label="SPH: position of p_max")
    ax.axhline(0, color="r", lw=1, ls="--", label=f"exact front D t, D = {cj['D']:.0f} m/s")
    if np.isfinite(dx0):
        sec = ax.secondary_yaxis("right", functions=(lambda y: y / (dx0 * MM), lambda y: y * dx0 * MM))
        sec.set_ylabel("(units of the initial spacing dx)")
    ax.set_xlabel("t (µs)")
    ax.set_ylabel("front position - D t (mm)")
    ax.set_title("detonation front position relative to D t")
    ax.legend(loc="lower left")
    fig.tight_layout()
    savefig(fig, out / "peak_pressure.png")

    def _l1(t, prof):
        """Mean relative |SPH - exact| over the particles in [0, D t] (the Taylor wave)."""
        ex = run_exact(exe, case_path, t, 4000)
        m = (prof["x"] >= 0) & (prof["x"] <= cj["D"] * t)
        out = {}
        for k in ("rho", "p", "v"):
            ref = np.interp(prof["x"][m], ex["x"], ex[k])
            out[k] = float(np.mean(np.abs(prof[k][m] - ref)) / np.mean(np.abs(ref)))
        return out

    metrics = {
        "cj_python": cj,
        "escape_velocity_python": eos.escape_velocity(cj),
        "profiles": [
            {"t": t, "p_max_GPa": float(p["p"].max() * GPa), "x_pmax_mm": float(p["x"][np.argmax(p["p"])] * MM),
             "front_p_half_mm": _front_position(p) * MM, "front_Y_mm": _burn_front(p) * MM,
             "D_t_mm": cj["D"] * t * MM, "v_min": float(p["v"].min()), "v_max": float(p["v"].max()),
             "exact_v_min": float(np.nanmin(run_exact(exe, case_path, t, 2000)["v"])),
             "L1_rel_0_to_Dt": _l1(t, p),
             "leading_particle": {"x_mm": float(p["x"][0] * MM), "rho": float(p["rho"][0]),
                                  "p_GPa": float(p["p"][0] * GPa), "v": float(p["v"][0])}}
            for t, p in profiles if t > 0],
        "gauges": {name: {"p_max_GPa": float(g["p"].max() * GPa), "t_pmax_us": float(g["t"][np.argmax(g["p"])] * US),
                          "v_max": float(g["vx"].max())} for name, g in gauges.items()},
    }
    (out / "tnt_1d_metrics.json").write_text(json.dumps(metrics, indent=2))
    print(json.dumps(metrics, indent=2))


# ---------------------------------------------------------------------------------------------
# sod

def plot_sod(args):
    run, case_path, out = Path(args.run_dir), Path(args.case), Path(args.out)
    exe = find_exe(args.exe)
    case = load_case(case_path)
    gamma = float(material_table(case, case_path).get("gamma", 1.4))
    profiles = read_profiles(run)
    if not profiles:
        raise SystemExit(f"{run}: no profiles")
    if args.times:
        t_want = float(args.times.split(",")[-1])
        t, prof = min(profiles, key=lambda tp: abs(tp[0] - t_want))
    else:
        t, prof = profiles[-1]
    end_time = float(case["case"]["end_time"])
    if abs(t - end_time) > 1e-6 * end_time:
        print(f"warning: last profile at t = {t:g}, case end_time = {end_time:g}")
    ex = run_exact(exe, case_path, t, points=4000)
    ex["e"] = ex["p"] / ((gamma - 1) * ex["rho"])
    lo, hi = args.xrange
    m = (prof["x"] >= lo) & (prof["x"] <= hi)
    me = (ex["x"] >= lo) & (ex["x"] <= hi)
    fields = [("rho", r"density $\rho$"), ("v", "velocity v"), ("p", "pressure p"),
              ("e", "specific internal energy e")]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    errors = {}
    for ax, (key, label) in zip(axes.flat, fields):
        ax.plot(ex["x"][me], ex[key][me], "k-", lw=1.5, label="exact Riemann")
        ax.plot(prof["x"][m], prof[key][m], "o", color="tab:red", ms=2.2, markeredgewidth=0,
                alpha=0.8, label=f"SPH ({m.sum()} particles)")
        ax.set_ylabel(label)
        ref = np.interp(prof["x"][m], ex["x"], ex[key])
        errors[key] = {"L1": float(np.mean(np.abs(prof[key][m] - ref))),
                       "L1_rel": float(np.mean(np.abs(prof[key][m] - ref)) / np.mean(np.abs(ref)))}
    for ax in axes[1]:
        ax.set_xlabel("x")
    axes[0, 0].legend(loc="upper right")
    fig.suptitle(f"Sod shock tube, $\\gamma$ = {gamma:g}, t = {t:g}", fontsize=11)
    fig.tight_layout()
    savefig(fig, out / "sod.png")
    (out / "sod_errors.json").write_text(json.dumps({"t": t, "xrange": [lo, hi], "errors": errors}, indent=2))
    print(json.dumps({"t": t, "errors": errors}, indent=2))


# ---------------------------------------------------------------------------------------------
# gauges: time histories of every gauge

def plot_gauges(args):
    run, out = Path(args.run_dir), Path(args.out)
    gauges = read_gauges(run)
    if not gauges:
        raise SystemExit(f"{run}: no gauges")
    fields = [("p", "pressure (GPa)", GPa), ("vx", "velocity $v_x$ (m/s)", 1.0),
              ("rho", r"density (kg/m$^3$)", 1.0), ("Y", "burn fraction Y", 1.0)]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    cs = colors(len(gauges), "tab10") if len(gauges) > 1 else ["C0"]
    for ax, (key, label, scale) in zip(axes.flat, fields):
        for (name, g), c in zip(gauges.items(), cs):
            ax.plot(g["t"] * US, g[key] * scale, "-", color=c, label=name)
        ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel("t (µs)")
    axes[0, 0].legend()
    fig.tight_layout()
    savefig(fig, out / "gauges.png")


KINDS = {"tnt_1d": plot_tnt_1d, "sod": plot_sod, "gauges": plot_gauges}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=sorted(KINDS))
    ap.add_argument("run_dir")
    ap.add_argument("case", help="the case file the run used (CASE.toml)")
    ap.add_argument("--exe", help="blastsph executable (default: <repo>/build/blastsph)")
    ap.add_argument("--out", help="output directory (default RUN_DIR/plots)")
    ap.add_argument("--times", help="comma-separated profile times to plot (s); default the case's [output] times")
    ap.add_argument("--window", type=float, default=2e-3,
                    help="tnt_1d Fig. 6: length behind the burn front whose particles are shown (m)")
    ap.add_argument("--xrange", type=float, nargs=2, default=(0.0, 1.0), help="sod: x range plotted")
    args = ap.parse_args(argv)
    if args.out is None:
        args.out = str(Path(args.run_dir) / "plots")
    KINDS[args.kind](args)


if __name__ == "__main__":
    main()
