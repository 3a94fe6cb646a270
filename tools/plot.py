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
    slab_2d  2D TNT slab (paper section 4.2): Fig. 9 (p and |v| at the centre-line gauges, the
             case's first three or --centre-gauges), Fig. 10 (p at the free-surface gauge, the
             fourth or --surface-gauge, with its depth below the face), Fig. 11 (particle
             pressure maps at the snapshots nearest 0.72, 4.27, 11.3, 14.6 µs or --times), and
             metrics: peak p / time / peak speed per gauge, arrival times (p first >= p_max/2),
             front speed from a least-squares line through distance vs arrival time.
             -> fig9_gauges.png, fig10_surface_gauge.png, fig11_pressure_maps.png,
                slab_2d_metrics.json
    rock_2d  rock blast with one hole (paper section 4.3): Fig. 13 (explosive pressure at --explosive-times,
             default 0.5, 1.28 µs; explosive = materials with burn_fraction > 0), Fig. 14
             (in-plane principal stresses σ1, σ2 in MPa and damage at --times, default 4.14,
             17.7, 26.9, 97.9 µs), Fig. 15 (damage at --damage-times, default 124.9, 167.3,
             213.4, 340 µs), Fig. 16 (peak pressure along y = hole centre (--line-y) from the
             hole wall to the free face: max over snapshots of particles within h of the line,
             binned by x, plus the gauges' history maxima), Fig. 17 (σxx, σyy at the gauges).
             Figures whose snapshots are missing are skipped with a note.
             -> fig13_explosive_pressure.png, fig14_stress_damage.png, fig15_damage.png,
                fig16_peak_pressure_line.png, fig17_gauge_stress.png, rock_2d_metrics.json
    fragments  a rock run's fragment analysis (RUN_DIR/fragments, written by the run): fragments
             coloured by id and the damage with the crushed zone and cracks marked (2D; 3D in the
             mid-plane of the first cylindrical hole), the peak particle velocity against distance
             with its fitted attenuation law, the passing curve with its Rosin-Rammler and Swebrec
             fits, and in 3D the crushed radius and cracks along each cylindrical hole; when
             `blastsph fragments CASE RUN_DIR` has written RUN_DIR/fragments_history.csv, each
             hole's crushed radius and cracks against time (open markers before it fires).
             -> fragments_map.png, fragments_ppv.png, fragments_passing.png (two fragments or
                more), fragments_profile.png (3D cylindrical holes), fragments_history.png
    slice_3d  damage and pressure of a 3D run in a plane (the first cylindrical hole's mid-plane,
             or --plane-normal x|y|z --plane-at M) at --times (default: its snapshots, at most
             four). -> slice_3d.png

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
from plotlib.style import colors, plt, savefig, tab_colors  # noqa: E402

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
    ex = run_exact(exe, case_path, t, points=400000)  # fine enough to interpolate at the particles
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
        out_of = prof["escaped"][m] > 0 if "escaped" in prof else np.zeros(m.sum(), bool)
        ax.plot(prof["x"][m][~out_of], prof[key][m][~out_of], "o", color="tab:red", ms=2.2, markeredgewidth=0,
                alpha=0.8, label=f"SPH ({(~out_of).sum()} particles)")
        if out_of.any():
            ax.plot(prof["x"][m][out_of], prof[key][m][out_of], "o", mfc="none", mec="tab:gray", ms=5,
                    label=f"{out_of.sum()} at the density cut-off, out of the calculation")
        ax.set_ylabel(label)
        # L1 = (1/(hi - lo)) integral of |f - f_exact| dx, trapezoidal over the sorted particles
        # (as tests/verification/verify_sod.cpp): the particles of Sod's case are not evenly spaced
        order = np.argsort(prof["x"][m])
        xs, fs = prof["x"][m][order], prof[key][m][order]
        ref = np.interp(xs, ex["x"], ex[key])
        def trapezoid(f):
            return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(xs)))
        l1 = trapezoid(np.abs(fs - ref)) / (hi - lo)
        errors[key] = {"L1": l1, "L1_rel": l1 / (trapezoid(np.abs(ref)) / (hi - lo))}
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
    # 1D: the signed velocity; 2D and 3D: the particle speed |v| (a v_x alone reads about zero on
    # a slab's centre line, where the motion is along y)
    planar = all(not np.any(g["vy"]) and not np.any(g["vz"]) for g in gauges.values())
    fields = [("p", "pressure (GPa)", GPa),
              ("vx", "velocity $v_x$ (m/s)", 1.0) if planar else ("speed", "particle speed |v| (m/s)", 1.0),
              ("rho", r"density (kg/m$^3$)", 1.0), ("Y", "burn fraction Y", 1.0)]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    cs = colors(len(gauges), "tab10") if len(gauges) > 1 else ["C0"]
    for ax, (key, label, scale) in zip(axes.flat, fields):
        for (name, g), c in zip(gauges.items(), cs):
            ax.plot(g["t"] * US, (_speed(g) if key == "speed" else g[key]) * scale, "-", color=c, label=name)
        ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel("t (µs)")
    axes[0, 0].legend()
    fig.tight_layout()
    savefig(fig, out / "gauges.png")



# ---------------------------------------------------------------------------------------------
# 2D helpers

def _case_gauges(case, gauges):
    """Gauge names in the case's [[gauge]] order (those with a CSV), then any other CSVs."""
    names = [g["name"] for g in case.get("gauge", []) if g.get("name") in gauges]
    return names + [n for n in gauges if n not in names]


def _name_list(arg, default):
    return [s.strip() for s in arg.split(",") if s.strip()] if arg else list(default)


def _speed(g):
    return np.sqrt(g["vx"] ** 2 + g["vy"] ** 2 + g["vz"] ** 2)


def _box_regions(case):
    """(min, max) of every box region of the case (2D), for gauge depths and map views."""
    out = []
    for r in case.get("region", []):
        sh = r.get("shape", {})
        if sh.get("type") == "box":
            out.append((np.asarray(sh["min"], float), np.asarray(sh["max"], float)))
    return out


def _time_list(arg, default):
    """Times from a comma-separated list in µs (values > 1e-3 taken as µs, else as s)."""
    if not arg:
        return list(default)
    vals = [float(x) for x in arg.split(",") if x.strip()]
    return [v * 1e-6 if v > 1e-3 else v for v in vals]


def _panel_grid(n, ncols=4, w=3.6, h=3.4):
    ncols = min(ncols, n)
    nrows = -(-n // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(w * ncols, h * nrows), squeeze=False)
    return fig, axes


# ---------------------------------------------------------------------------------------------
# slab_2d: Figs. 9-11 of the paper (2D TNT slab, section 4.2)

def _slab_gauge_figures(args, case, gauges, cj, det, boxes, metrics, out):
    """Figs. 9 and 10 of plot_slab_2d, and the gauges' metrics (into `metrics`)."""
    from plotlib.maps import arrival_time, fit_line
    order = _case_gauges(case, gauges)
    centre = [n for n in _name_list(args.centre_gauges, order[:3]) if n in gauges]
    surface = [n for n in _name_list(args.surface_gauge, order[3:4]) if n in gauges]
    case_g = {g["name"]: np.asarray(g["position"], float) for g in case.get("gauge", [])}
    spacing = min((float(r["spacing"]) for r in case.get("region", []) if "spacing" in r), default=np.nan)
    cs = tab_colors(len(order))
    col = {n: c for n, c in zip(order, cs)}

    def gpos(n):
        """Initial position of the gauge's particle (the first CSV row: a material gauge follows the
        particle nearest the case position, so that is where it measures)."""
        return np.array([gauges[n]["x"][0], gauges[n]["y"][0]])

    # ---- metrics
    for n in order:
        g = gauges[n]
        sp = _speed(g)
        ip, iv = int(np.argmax(g["p"])), int(np.argmax(sp))
        pos = gpos(n)
        m = {"case_position_mm": (case_g[n][:2] * MM).tolist() if n in case_g else None,
             "particle_initial_position_mm": (pos * MM).tolist(),
             "distance_from_detonator_mm": float(np.linalg.norm(pos - det[:2]) * MM),
             "p_max_GPa": float(g["p"][ip] * GPa), "t_pmax_us": float(g["t"][ip] * US),
             "speed_max": float(sp[iv]), "t_speed_max_us": float(g["t"][iv] * US),
             "t_arrival_half_peak_us": arrival_time(g["t"], g["p"], 0.5) * US}
        if boxes:
            lo, hi = boxes[0]
            x0 = np.array([g["x"][0], g["y"][0]])
            depth = float(np.min(np.concatenate([x0 - lo[:2], hi[:2] - x0])))
            m["depth_below_nearest_face_mm"] = depth * MM
            if np.isfinite(spacing):
                m["depth_below_nearest_face_dx"] = depth / spacing
        metrics["gauges"][n] = m
    d = np.array([metrics["gauges"][n]["distance_from_detonator_mm"] / MM for n in centre])
    ta = np.array([metrics["gauges"][n]["t_arrival_half_peak_us"] / US for n in centre])
    fit = fit_line(ta, d)  # distance = a + D t
    metrics["front_speed"] = {"gauges": centre, "distance_mm": (d * MM).tolist(),
                              "arrival_us": (ta * US).tolist(), "D_fit_m_per_s": fit["b"],
                              "D_fit_stderr": fit["b_stderr"], "intercept_mm": fit["a"] * MM,
                              "residual_rms_mm": fit["residual_rms"] * MM,
                              "method": "least-squares line distance(t_arrival), t_arrival = first time p >= p_max/2"}
    if len(centre) >= 1:
        metrics["peak_speed_last_centre_gauge"] = {"gauge": centre[-1],
                                                   "speed_max": metrics["gauges"][centre[-1]]["speed_max"]}
    if cj:
        metrics["front_speed"]["D_cj_python"] = cj["D"]

    # ---- Fig. 9: p and |v| at the centre-line gauges
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for n in centre:
        g, m = gauges[n], metrics["gauges"][n]
        lab = f"{n} ({m['distance_from_detonator_mm']:.0f} mm): peak {m['p_max_GPa']:.2f} GPa"
        axes[0].plot(g["t"] * US, g["p"] * GPa, "-", color=col[n], label=lab)
        axes[1].plot(g["t"] * US, _speed(g), "-", color=col[n],
                     label=f"{n}: peak {m['speed_max']:.0f} m/s")
    if cj:
        axes[0].axhline(cj["p"] * GPa, color="0.4", ls="--", lw=1, label=f"$P_{{CJ}}$ = {cj['p'] * GPa:.2f} GPa")
        axes[1].axhline(cj["u"], color="0.4", ls="--", lw=1, label=f"$u_{{CJ}}$ = {cj['u']:.0f} m/s")
    axes[0].set_ylabel("pressure (GPa)")
    axes[1].set_ylabel("particle speed |v| (m/s)")
    for ax in axes:
        ax.set_xlabel("t (µs)")
        ax.legend(loc="upper left")
        ax.set_ylim(bottom=0)
    fs = metrics["front_speed"]
    if np.isfinite(fs["D_fit_m_per_s"]):
        axes[0].set_title(f"centre-line gauges; front speed from arrival times: {fs['D_fit_m_per_s']:.0f} m/s"
                          + (f" ($D_{{CJ}}$ = {cj['D']:.0f})" if cj else ""))
    axes[1].set_title("particle speed at the centre-line gauges")
    fig.suptitle(f"{case['case'].get('name', '')}: gauge histories on the centre line (Fig. 9)", fontsize=11)
    fig.tight_layout()
    savefig(fig, out / "fig9_gauges.png")

    # ---- Fig. 10: p at the surface gauge (centre-line gauge at the same height for comparison)
    if surface:
        fig, ax = plt.subplots(figsize=(7, 4.4))
        for n in surface:
            g, m = gauges[n], metrics["gauges"][n]
            depth = ""
            if "depth_below_nearest_face_mm" in m:
                depth = f", {m['depth_below_nearest_face_mm']:.3g} mm"
                if "depth_below_nearest_face_dx" in m:
                    depth += f" = {m['depth_below_nearest_face_dx']:.2g} dx"
                depth += " inside the free surface"
            ax.plot(g["t"] * US, g["p"] * GPa, "-", color=col[n], lw=1.6,
                    label=f"{n}{depth}: peak {m['p_max_GPa']:.2f} GPa at {m['t_pmax_us']:.2f} µs")
            same = [c for c in centre if abs(gpos(c)[1] - gpos(n)[1]) < 0.51 * spacing]
            for c in same:
                ax.plot(gauges[c]["t"] * US, gauges[c]["p"] * GPa, "-", color=col[c], lw=0.9, alpha=0.5,
                        label=f"{c} (centre line, same height), for comparison")
        ax.set_xlabel("t (µs)")
        ax.set_ylabel("pressure (GPa)")
        ax.set_ylim(bottom=0)
        ax.legend(loc="upper left")
        ax.set_title(f"{case['case'].get('name', '')}: pressure at the free lateral surface (Fig. 10)")
        fig.tight_layout()
        savefig(fig, out / "fig10_surface_gauge.png")
    else:
        print("note: no surface gauge: fig10 skipped")


def plot_slab_2d(args):
    from plotlib.maps import load_snapshot, particle_map, particle_size, pick_snapshots, snapshot_index
    run, case_path, out = Path(args.run_dir), Path(args.case), Path(args.out)
    case = load_case(case_path)
    try:
        eos = JWL.from_table(jwl_params(case, case_path))
        cj = eos.cj()
    except (KeyError, FileNotFoundError) as exc:
        print(f"note: no CJ reference ({exc})")
        cj = None
    gauges = read_gauges(run)
    dets = [np.asarray(d["position"], float) for d in case.get("detonator", [])]
    det = dets[0] if dets else np.zeros(2)
    boxes = _box_regions(case)
    metrics = {"run": str(run), "case": str(case_path), "cj": cj, "gauges": {}}
    if gauges:
        _slab_gauge_figures(args, case, gauges, cj, det, boxes, metrics, out)
    else:
        print(f"note: {run} has no gauges: fig9 and fig10 skipped")

    # ---- Fig. 11: pressure maps
    index = snapshot_index(run)
    sel = [s for s in pick_snapshots(index, _time_list(args.times, [0.72e-6, 4.27e-6, 11.3e-6, 14.6e-6]),
                                     label="fig11: ") if s]
    if sel:
        snaps = [load_snapshot(p) for _, _, p in sel]
        vmax = max(float(np.max(d_["pressure"])) for _, d_ in snaps) * GPa
        if args.pmax:
            vmax = args.pmax
        if boxes:
            lo = np.min([b[0] for b in boxes], axis=0) * MM
            hi = np.max([b[1] for b in boxes], axis=0) * MM
        else:
            lo = np.min([pts.min(axis=0) for pts, _ in snaps], axis=0)[:2] * MM
            hi = np.max([pts.max(axis=0) for pts, _ in snaps], axis=0)[:2] * MM
        marg = args.map_margin * float(np.min(hi[:2] - lo[:2]))
        width = (hi[0] - lo[0]) + 2 * marg
        height = (hi[1] - lo[1]) + 2 * marg
        pw = max(1.6, min(4.5, 9.0 * width / height))
        fig, axes = plt.subplots(1, len(sel), figsize=(pw * len(sel) + 1.2, 9.0), squeeze=False,
                                 sharey=True, gridspec_kw={"wspace": 0.12})
        from matplotlib.ticker import MaxNLocator
        coll = None
        for ax, (w, t, _), (pts, d_) in zip(axes[0], sel, snaps):
            size = particle_size(d_) * MM
            coll = particle_map(ax, pts[:, 0] * MM, pts[:, 1] * MM, d_["pressure"] * GPa, size,
                                cmap="turbo", vmin=0.0, vmax=vmax)
            ax.set_xlim(lo[0] - marg, hi[0] + marg)
            ax.set_ylim(lo[1] - marg, hi[1] + marg)
            if dets:
                ax.plot([det[0] * MM], [det[1] * MM], "w*", ms=7, mec="k", mew=0.5)
            ax.set_title(f"t = {t * US:.3g} µs\npeak {np.max(d_['pressure']) * GPa:.1f} GPa")
            ax.set_xlabel("x (mm)")
            ax.xaxis.set_major_locator(MaxNLocator(nbins=3, symmetric=lo[0] < 0 < hi[0]))
        axes[0][0].set_ylabel("y (mm)")
        cb = fig.colorbar(coll, ax=list(axes[0]), fraction=0.04, pad=0.02)
        cb.set_label("pressure (GPa)")
        fig.suptitle(f"{case['case'].get('name', '')}: particle pressure (Fig. 11)", fontsize=11)
        savefig(fig, out / "fig11_pressure_maps.png")
        metrics["maps"] = [{"t_wanted_us": w * US, "t_us": t * US, "p_max_GPa": float(np.max(d_["pressure"]) * GPa),
                            "burnt_particles": int(np.sum(d_["burn_fraction"] > 0)),
                            "particles": int(len(d_["pressure"]))}
                           for (w, t, _), (_, d_) in zip(sel, snaps)]
    else:
        print("note: no snapshots near the Fig. 11 times: fig11 skipped")

    (out / "slab_2d_metrics.json").parent.mkdir(parents=True, exist_ok=True)
    (out / "slab_2d_metrics.json").write_text(json.dumps(metrics, indent=2))
    print(json.dumps({k: v for k, v in metrics.items() if k != "cj"}, indent=2))


# ---------------------------------------------------------------------------------------------
# rock_2d: Figs. 13-17 of the paper (rock blast, section 4.3)

def _inplane_principal(d_):
    """In-plane (x-y) principal stresses (sigma1 >= sigma2) from the stress tensor (row-major 3x3).

    Falls back to the first and last of principal_stress (the 3D set, which includes sigma_zz in
    plane strain) when the full tensor is absent.
    """
    if "stress" in d_ and np.ndim(d_["stress"]) == 2 and d_["stress"].shape[1] == 9:
        s = d_["stress"]
        sxx, syy, sxy = s[:, 0], s[:, 4], 0.5 * (s[:, 1] + s[:, 3])
        c, r = 0.5 * (sxx + syy), np.sqrt((0.5 * (sxx - syy)) ** 2 + sxy ** 2)
        return c + r, c - r
    ps = d_["principal_stress"]
    return ps[:, 0], ps[:, -1]


def _explosive_materials(index, case):
    """Material indices that burn: burn_fraction > 0 somewhere (the last snapshot first, since Y
    never decreases; then the others). Fallback: the positions of JWL materials in the case."""
    from plotlib.maps import load_snapshot
    for _, p in reversed(index):
        _, d_ = load_snapshot(p)
        if "burn_fraction" in d_ and "material" in d_:
            burnt = d_["burn_fraction"] > 0
            if burnt.any():
                return sorted({int(round(m)) for m in np.unique(d_["material"][burnt])})
    ids = _materials_of_type(case, None, "jwl")
    if ids:
        print(f"note: no particle has burnt yet; explosive materials from the case: {ids}")
    return ids


def plot_rock_2d(args):
    from matplotlib.colors import Normalize
    from plotlib.maps import load_snapshot, particle_map, particle_size, pick_snapshots, snapshot_index
    run, case_path, out = Path(args.run_dir), Path(args.case), Path(args.out)
    case = load_case(case_path) if case_path.exists() else {}
    name = case.get("case", {}).get("name", run.name)
    index = snapshot_index(run)
    gauges = read_gauges(run) if (run / "gauges").is_dir() else {}
    if not index and not gauges:
        raise SystemExit(f"{run}: no snapshots and no gauges")
    metrics = {"run": str(run), "case": str(case_path), "snapshots": len(index)}
    MPa = 1e-6

    expl = _explosive_materials(index, case) if index else []
    metrics["explosive_materials"] = expl
    print(f"explosive material index(es): {expl}")

    def split(d_):
        is_ex = np.isin(np.rint(d_["material"]).astype(int), expl) if expl else np.zeros(len(d_["material"]), bool)
        return is_ex, ~is_ex

    # geometry from the first snapshot: hole centre, radius, rock extent, spacing
    geo = None
    if index:
        pts0, d0 = load_snapshot(index[0][1])
        is_ex0, is_rk0 = split(d0)
        dx0 = float(np.median(particle_size(d0)))
        if is_ex0.any():
            c = pts0[is_ex0, :2].mean(axis=0)
            r_hole = float(np.max(np.linalg.norm(pts0[is_ex0, :2] - c, axis=1))) + 0.5 * dx0
            # one round hole, as the paper's, fills about pi r^2 with its particles; several holes
            # (or one long slot) reach much farther from their common centre than that
            dx_ex = particle_size(d0)[is_ex0]  # the explosive's own spacing, which may differ from the rock's
            r_disc = np.sqrt(np.sum(dx_ex ** 2) / np.pi)
            if r_hole > 1.5 * r_disc + 2 * float(np.max(dx_ex)):
                print(f"warning: the explosive is not one round hole (it reaches {r_hole * MM:.3g} mm from its centre "
                      f"of mass, a disc of its area {r_disc * MM:.3g} mm): rock_2d draws the paper's single hole, and "
                      "its hole centre and wall (Fig. 16) are of all the explosive together; `blastsph fragments` "
                      "and the `fragments` plots measure each charge", file=sys.stderr)
        else:
            dets = case.get("detonator", [])
            c = np.asarray(dets[0]["position"], float)[:2] if dets else pts0[:, :2].mean(axis=0)
            r_hole = 0.0
        rk = pts0[is_rk0, :2] if is_rk0.any() else pts0[:, :2]
        geo = {"centre": c, "r_hole": r_hole, "dx": dx0, "lo": rk.min(axis=0) - 0.5 * dx0,
               "hi": rk.max(axis=0) + 0.5 * dx0}
        metrics["geometry"] = {"centre_mm": (c * MM).tolist(), "hole_radius_mm": r_hole * MM,
                               "spacing_mm": dx0 * MM, "rock_min_mm": (geo["lo"] * MM).tolist(),
                               "rock_max_mm": (geo["hi"] * MM).tolist(), "from_snapshot_t_us": index[0][0] * US}

    def title(t, w):
        return f"t = {t * US:.4g} µs" + ("" if abs(t - w) <= 1e-3 * w else f" (wanted {w * US:g})")

    # ---- Fig. 13: explosive pressure at 0.5 and 1.28 µs
    sel = [s for s in pick_snapshots(index, _time_list(args.explosive_times, [0.5e-6, 1.28e-6]),
                                     label="fig13: ") if s]
    if sel and expl:
        snaps = [load_snapshot(p) for _, _, p in sel]
        vmax = max(float(np.max(d_["pressure"][split(d_)[0]], initial=0.0)) for _, d_ in snaps) * GPa
        fig, axes = plt.subplots(1, len(sel), figsize=(4.6 * len(sel) + 1, 4.4), squeeze=False)
        coll = None
        metrics["fig13"] = []
        for ax, (w, t, _), (pts, d_) in zip(axes[0], sel, snaps):
            is_ex, is_rk = split(d_)
            size = particle_size(d_) * MM
            ex_pts = pts[is_ex, :2]
            half = max(float(np.max(np.abs(ex_pts - geo["centre"]))) if len(ex_pts) else 0.0,
                       geo["r_hole"]) * 1.35 + 2 * geo["dx"]
            near = is_rk & np.all(np.abs(pts[:, :2] - geo["centre"]) < half, axis=1)
            particle_map(ax, pts[near, 0] * MM, pts[near, 1] * MM, None, size[near], color="0.8")
            coll = particle_map(ax, pts[is_ex, 0] * MM, pts[is_ex, 1] * MM, d_["pressure"][is_ex] * GPa,
                                size[is_ex], cmap="turbo", vmin=0.0, vmax=vmax or 1.0)
            ax.set_xlim((geo["centre"][0] - half) * MM, (geo["centre"][0] + half) * MM)
            ax.set_ylim((geo["centre"][1] - half) * MM, (geo["centre"][1] + half) * MM)
            pmax = float(np.max(d_["pressure"][is_ex], initial=0.0))
            ax.set_title(f"{title(t, w)}: explosive peak {pmax * GPa:.2f} GPa")
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            metrics["fig13"].append({"t_us": t * US, "explosive_p_max_GPa": pmax * GPa})
        cb = fig.colorbar(coll, ax=list(axes[0]), fraction=0.04, pad=0.02)
        cb.set_label("explosive pressure (GPa)")
        fig.suptitle(f"{name}: pressure of the explosive particles (Fig. 13; rock in grey)", fontsize=11)
        savefig(fig, out / "fig13_explosive_pressure.png")
    elif not expl:
        print("note: no explosive material identified: fig13 skipped")
    else:
        print("note: no snapshots near the Fig. 13 times: fig13 skipped")

    def rock_panel(ax, pts, d_, values, cmap, norm, label, fig):
        is_ex, is_rk = split(d_)
        size = particle_size(d_) * MM
        if is_ex.any():
            particle_map(ax, pts[is_ex, 0] * MM, pts[is_ex, 1] * MM, None, size[is_ex], color="0.75")
        coll = particle_map(ax, pts[is_rk, 0] * MM, pts[is_rk, 1] * MM, values[is_rk], size[is_rk],
                            cmap=cmap, norm=norm, order="abs")
        ax.set_xlim(geo["lo"][0] * MM, geo["hi"][0] * MM)
        ax.set_ylim(geo["lo"][1] * MM, geo["hi"][1] * MM)
        cb = fig.colorbar(coll, ax=ax, fraction=0.046, pad=0.03,
                          extend="both" if label.startswith("σ") else "neither")
        cb.set_label(label)
        return coll

    def stress_norm(v):
        lim = args.stress_lim if args.stress_lim else float(np.percentile(np.abs(v), 99)) if v.size else 1.0
        return Normalize(-max(lim, 1e-6), max(lim, 1e-6))

    # ---- Fig. 14: sigma1, sigma2, damage at 4 times
    sel = [s for s in pick_snapshots(index, _time_list(args.times, [4.14e-6, 17.7e-6, 26.9e-6, 97.9e-6]),
                                     label="fig14: ") if s]
    metrics["fig14"] = []
    if sel:
        fig, axes = plt.subplots(len(sel), 3, figsize=(14, 4.1 * len(sel)), squeeze=False)
        for row, (w, t, p) in zip(axes, sel):
            pts, d_ = load_snapshot(p)
            _, is_rk = split(d_)
            s1, s2 = _inplane_principal(d_)
            s1, s2 = s1 * MPa, s2 * MPa
            dmg = d_.get("damage", np.zeros(len(s1)))
            rock_panel(row[0], pts, d_, s1, "RdBu_r", stress_norm(s1[is_rk]), "σ1 (MPa)", fig)
            rock_panel(row[1], pts, d_, s2, "RdBu_r", stress_norm(s2[is_rk]), "σ2 (MPa)", fig)
            rock_panel(row[2], pts, d_, dmg, "magma_r", Normalize(0, 1), "damage D", fig)
            row[0].set_title(f"{title(t, w)}: major principal stress σ1")
            row[1].set_title("minor principal stress σ2 (in plane)")
            row[2].set_title(f"damage: {np.mean(dmg[is_rk] > 0.5) * 100:.1f}% of rock with D > 0.5")
            for ax in row:
                ax.set_xlabel("x (mm)")
            row[0].set_ylabel("y (mm)")
            metrics["fig14"].append({
                "t_us": t * US, "sigma1_max_MPa": float(s1[is_rk].max(initial=-np.inf)),
                "sigma2_min_MPa": float(s2[is_rk].min(initial=np.inf)),
                "damage_mean": float(dmg[is_rk].mean()) if is_rk.any() else float("nan"),
                "damaged_fraction_D_gt_0.5": float(np.mean(dmg[is_rk] > 0.5)) if is_rk.any() else float("nan")})
        fig.suptitle(f"{name}: in-plane principal stresses (tension > 0; colour limits ±99th percentile of "
                     f"|σ| unless --stress-lim)\nand damage in the rock (Fig. 14; explosive in grey)", fontsize=11)
        fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / (4.1 * len(sel))))
        savefig(fig, out / "fig14_stress_damage.png")
    else:
        print("note: no snapshots near the Fig. 14 times: fig14 skipped")

    # ---- Fig. 15: damage at later times
    sel = [s for s in pick_snapshots(index, _time_list(args.damage_times, [124.9e-6, 167.3e-6, 213.4e-6, 340e-6]),
                                     label="fig15: ") if s]
    metrics["fig15"] = []
    if sel:
        fig, axes = plt.subplots(1, len(sel), figsize=(4.6 * len(sel), 4.3), squeeze=False)
        for ax, (w, t, p) in zip(axes[0], sel):
            pts, d_ = load_snapshot(p)
            _, is_rk = split(d_)
            dmg = d_.get("damage", np.zeros(len(pts)))
            rock_panel(ax, pts, d_, dmg, "magma_r", Normalize(0, 1), "damage D", fig)
            ax.set_title(title(t, w))
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            metrics["fig15"].append({"t_us": t * US, "damage_mean": float(dmg[is_rk].mean()) if is_rk.any() else float("nan"),
                                     "damaged_fraction_D_gt_0.5": float(np.mean(dmg[is_rk] > 0.5)) if is_rk.any() else float("nan")})
        fig.suptitle(f"{name}: damage in the rock (Fig. 15; explosive in grey)", fontsize=11)
        fig.tight_layout(rect=(0, 0, 1, 0.94))
        savefig(fig, out / "fig15_damage.png")
    else:
        print("note: no snapshots near the Fig. 15 times: fig15 skipped")

    # ---- Fig. 16: peak pressure along the gauge line y = y_c, from the hole wall to the free face
    gnames = _case_gauges(case, gauges) if gauges else []
    if geo is not None:
        yl = args.line_y if args.line_y is not None else float(geo["centre"][1])
        x_wall = float(geo["centre"][0] + geo["r_hole"])
        x_face = float(geo["hi"][0])
        dx = geo["dx"]
        edges = np.arange(x_wall, x_face + dx, dx)
        nb = len(edges) - 1
        peak_rk = np.full(nb, np.nan)
        ex_edges = np.arange(0.0, geo["r_hole"] + 1.5 * dx, dx)  # explosive: by |x - x_c|, both sides
        peak_ex = np.full(len(ex_edges) - 1, np.nan)
        for t, p in index:
            pts, d_ = load_snapshot(p)
            is_ex, is_rk = split(d_)
            on = np.abs(pts[:, 1] - yl) <= d_["smoothing_length"]
            for sel_m, ed, pk, xx in ((on & is_rk, edges, peak_rk, pts[:, 0]),
                                      (on & is_ex, ex_edges, peak_ex, np.abs(pts[:, 0] - geo["centre"][0]))):
                if not sel_m.any() or len(ed) < 2:
                    continue
                b = np.digitize(xx[sel_m], ed) - 1
                ok = (b >= 0) & (b < len(ed) - 1)
                if ok.any():
                    vals = np.full(len(ed) - 1, -np.inf)
                    np.maximum.at(vals, b[ok], d_["pressure"][sel_m][ok])
                    vals[~np.isfinite(vals)] = np.nan
                    np.fmax(pk, vals, out=pk)
        fig, ax = plt.subplots(figsize=(8, 4.8))
        xc = 0.5 * (edges[:-1] + edges[1:])
        r0 = float(geo["centre"][0])
        ax.plot((xc - r0) * MM, peak_rk * MPa, "o-", ms=3, color="tab:brown",
                label=f"rock particles within h of y = {yl * MM:g} mm: max over {len(index)} snapshots")
        if np.isfinite(peak_ex).any():
            xe = 0.5 * (ex_edges[:-1] + ex_edges[1:])
            ax.plot(xe * MM, peak_ex * MPa, "s-", ms=3, color="tab:red",
                    label="explosive particles (by |x - x_c|, both sides of the centre)")
        ax.axvline(geo["r_hole"] * MM, color="0.5", ls=":", lw=1)
        ax.text(geo["r_hole"] * MM, 0.02, " hole wall", rotation=90, va="bottom", fontsize=8, color="0.4",
                transform=ax.get_xaxis_transform())
        gpk = {}
        for n in gnames:
            g = gauges[n]
            pos = np.array([g["x"][0], g["y"][0]])  # where it measures: its particle's initial position
            if abs(pos[1] - yl) > 2 * dx:
                continue
            gpk[n] = {"distance_mm": float((pos[0] - r0) * MM), "p_max_MPa": float(np.max(g["p"]) * MPa),
                      "sxx_min_MPa": float(np.min(g["sxx"]) * MPa) if "sxx" in g else float("nan")}
            ax.plot([(pos[0] - r0) * MM], [np.max(g["p"]) * MPa], "k*", ms=11)
            ax.annotate(f"{n}: {np.max(g['p']) * MPa:.0f} MPa", ((pos[0] - r0) * MM, np.max(g["p"]) * MPa),
                        textcoords="offset points", xytext=(6, 6), fontsize=8)
        ax.plot([], [], "k*", ms=9, label="gauges: max p of the full history (CSV)")
        top = np.nanmax(np.concatenate([peak_rk, peak_ex, [g["p_max_MPa"] / MPa for g in gpk.values()], [0.0]]))
        if top > 0:
            ax.set_yscale("log")
            ax.set_ylim(top * MPa * 1e-3, top * MPa * 3)
        ax.set_xlabel("distance from the hole centre along the line (mm)")
        ax.set_ylabel("peak pressure (MPa)")
        ax.set_xlim(0, (x_face - r0) * MM * 1.02)
        ax.legend(loc="lower left")
        if len(index) < 20:
            print(f"note: fig16: only {len(index)} snapshots: the snapshot peak-pressure curve is under-sampled "
                  "(set [output] every)")
        ax.set_title(f"{name}: peak pressure from the hole wall to the free face (Fig. 16)\n"
                     "snapshot peaks miss maxima between snapshots; the gauge stars do not")
        fig.tight_layout()
        savefig(fig, out / "fig16_peak_pressure_line.png")
        metrics["fig16"] = {"line_y_mm": yl * MM, "x_from_centre_mm": ((xc - r0) * MM).tolist(),
                            "rock_peak_p_MPa": [None if not np.isfinite(v) else float(v * MPa) for v in peak_rk],
                            "explosive_peak_p_GPa": float(np.nanmax(peak_ex) * GPa) if np.isfinite(peak_ex).any() else None,
                            "gauges": gpk}
    else:
        print("note: no snapshots: fig16 skipped")

    # ---- Fig. 17: sxx and syy at the gauges
    if gnames:
        fig, axes = plt.subplots(1, 2, figsize=(13, 4.6), sharex=True)
        cs = tab_colors(len(gnames))
        metrics["gauges"] = {}
        for n, c in zip(gnames, cs):
            g = gauges[n]
            pos = np.array([g["x"][0], g["y"][0]])  # where it measures: its particle's initial position
            r = float(np.linalg.norm(pos - geo["centre"])) if geo is not None else float("nan")
            lab = f"{n} (r = {r * MM:.1f} mm)" if np.isfinite(r) else n
            for ax, key in zip(axes, ("sxx", "syy")):
                ax.plot(g["t"] * US, g[key] * MPa, "-", color=c, lw=1.1, label=lab)
            i1, i2, i3 = int(np.argmin(g["sxx"])), int(np.argmax(g["syy"])), int(np.argmin(g["syy"]))
            metrics["gauges"][n] = {"r_mm": r * MM, "sxx_min_MPa": float(g["sxx"][i1] * MPa),
                                    "t_sxx_min_us": float(g["t"][i1] * US),
                                    "syy_max_MPa": float(g["syy"][i2] * MPa), "t_syy_max_us": float(g["t"][i2] * US),
                                    "syy_min_MPa": float(g["syy"][i3] * MPa), "p_max_MPa": float(np.max(g["p"]) * MPa),
                                    "damage_end": float(g["damage"][-1]) if "damage" in g else float("nan")}
        axes[0].set_ylabel("σxx (MPa), tension > 0")
        axes[1].set_ylabel("σyy (MPa), tension > 0")
        axes[0].set_title("(a) σxx (radial on the gauge line)")
        axes[1].set_title("(b) σyy (tangential on the gauge line)")
        for ax in axes:
            ax.set_xlabel("t (µs)")
            ax.axhline(0, color="0.3", lw=0.6)
            ax.legend(loc="lower right")
        fig.suptitle(f"{name}: stress histories at the gauges (Fig. 17)", fontsize=11)
        fig.tight_layout()
        savefig(fig, out / "fig17_gauge_stress.png")
    else:
        print("note: no gauges: fig17 skipped")

    out.mkdir(parents=True, exist_ok=True)
    (out / "rock_2d_metrics.json").write_text(json.dumps(metrics, indent=2, default=float))
    print(json.dumps({k: v for k, v in metrics.items() if k != "fig16"}, indent=2, default=float))


def _materials_of_type(case, case_path, kind):
    """Indices of the case's materials of a type ("rock", "jwl"), in [[material]] order: the
    numbers of the VTU's material field."""
    ids = []
    for i, m in enumerate(case.get("material", [])):
        try:
            if material_table(case, case_path, m.get("name")).get("type") == kind:
                ids.append(i)
        except (KeyError, FileNotFoundError):
            pass
    return ids


def _plane_axes(axis):
    """In-plane axes (u, w) normal to a unit axis, as src/analysis/Fragments.hpp defines them,
    (u, w, axis) right-handed: a horizontal axis has w = z, u = w x axis; otherwise u is the unit
    projection of x (of y if |axis_x| > 0.9) and w = axis x u."""
    if abs(axis[2]) <= 1e-9:
        w = np.array([0.0, 0.0, 1.0])
        u = np.cross(w, axis)
        return u / np.linalg.norm(u), w
    k = 1 if abs(axis[0]) > 0.9 else 0
    u = np.eye(3)[k] - axis[k] * axis
    u /= np.linalg.norm(u)
    return u, np.cross(axis, u)


def _hole_plane(rep):
    """The plane of a 3D run's pictures, from its fragments.json report `rep`: through the first
    cylindrical hole's centre, normal to its axis (its cracks are traced there), or, without one,
    through the first hole's centre normal to z. Returns (centre, axis, u, w, axis names, the
    hole's report)."""
    holes = list(rep.get("holes", {}).values())
    if not holes:
        raise SystemExit("a 3D run without a charge has no hole plane to draw (use ParaView on the snapshots)")
    ref = next((h for h in holes if "axis" in h), holes[0])
    axis = np.asarray(ref.get("axis", [0.0, 0.0, 1.0]), float)
    u, w = _plane_axes(axis)
    names = ("x", "y") if np.allclose(axis, [0, 0, 1]) else ("u", "w")
    return np.asarray(ref["centre"], float), axis, u, w, names, ref


def _in_plane(pts, centre, axis, half):
    """Mask of the points within `half` of the plane through centre normal to axis."""
    return np.abs((np.asarray(pts) - centre) @ axis) < half


def _fragment_plane(pts, rep):
    """The particles drawn and their plane coordinates (mm). 2D: all, (x, y). 3D: the layer within
    0.75 spacing of the hole plane (_hole_plane; the layers the analysis traces the cracks in), in
    its (u, w) coordinates, which are (x, y) for an axis
    along z. Also the holes lying in that plane, each with its centre there."""
    holes = list(rep.get("holes", {}).values())
    if rep.get("dimension", 2) != 3:
        return np.ones(len(pts), bool), pts[:, 0] * 1e3, pts[:, 1] * 1e3, ("x", "y"), \
            [(h, np.asarray(h["centre"][:2]) * 1e3) for h in holes]
    c, axis, u, w, names, ref = _hole_plane(rep)
    # the analysis's own mid-plane band (0.75 spacing); compact holes and older reports: h/2
    half = 0.75 * ref["spacing"] if "spacing" in ref else 0.5 * rep.get("smoothing_length", 0.0)
    keep = _in_plane(pts, c, axis, half)
    inplane = [(h, np.array([np.asarray(h["centre"]) @ u, np.asarray(h["centre"]) @ w]) * 1e3) for h in holes
               if np.allclose(h.get("axis", [0, 0, 1]), axis) and abs((np.asarray(h["centre"]) - c) @ axis) < half]
    print(f"3D run: drawing the {int(keep.sum())} particles within {half * 1e3:.3g} mm of the plane through "
          f"({c[0]:.4g}, {c[1]:.4g}, {c[2]:.4g}) m normal to ({axis[0]:.3g}, {axis[1]:.3g}, {axis[2]:.3g})")
    return keep, (pts[keep] @ u) * 1e3, (pts[keep] @ w) * 1e3, names, inplane


def plot_slice_3d(args):
    """Damage and pressure of a 3D run at the --times (default: its snapshots, at most four), in
    the hole plane of its fragments.json (_hole_plane: the first cylindrical hole's mid-plane) or,
    with --plane-normal x|y|z and --plane-at (m), in that coordinate plane. Each panel shows the
    particles within h/2 of the plane (h the snapshot's median smoothing length), as discs of
    their own size; damage is drawn for rock, other materials in grey."""
    from plotlib.maps import load_snapshot, particle_map, particle_size, pick_snapshots, snapshot_index
    run, case_path = Path(args.run_dir), Path(args.case)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    index = snapshot_index(run)
    if not index:
        raise SystemExit(f"{run}: no snapshots")
    if args.plane_normal:
        k = "xyz".index(args.plane_normal)
        axis = np.eye(3)[k]
        centre = axis * (args.plane_at or 0.0)
        i, j_ = [n for n in range(3) if n != k]  # normal x: (y, z); y: (x, z); z: (x, y)
        u, w, names = np.eye(3)[i], np.eye(3)[j_], ("xyz"[i], "xyz"[j_])
    else:
        rep_path = run / "fragments" / "fragments.json"
        if not rep_path.exists():
            raise SystemExit(f"{rep_path}: not found (a run with damaging rock writes it at its end); give "
                             "--plane-normal x|y|z and --plane-at instead")
        centre, axis, u, w, names, _ = _hole_plane(json.loads(rep_path.read_text()))
    times = _time_list(args.times, [])
    picks = [p for p in pick_snapshots(index, times, label="slice_3d: ") if p] if times else \
        [(t, t, p) for t, p in index[-4:]]
    rock_ids = _materials_of_type(load_case(case_path), case_path, "rock")
    fig, axes = plt.subplots(2, len(picks), figsize=(4.6 * len(picks), 7.6), squeeze=False, layout="constrained")
    for j, (_, t, path) in enumerate(picks):
        pts, d_ = load_snapshot(path)
        mat = np.rint(d_["material"]).astype(int)
        rock = np.isin(mat, rock_ids)
        h = np.asarray(d_["smoothing_length"])
        half = 0.5 * float(np.median(h[rock] if rock.any() else h))
        near = _in_plane(pts, centre, axis, half)
        x, y = (pts @ u) * 1e3, (pts @ w) * 1e3
        size = particle_size(d_, dim=3) * 1e3
        cap = 2.0 * float(np.median(size[rock] if rock.any() else size))  # expanded products: no giant discs
        top, bottom = axes[0, j], axes[1, j]
        other = near & ~rock
        if other.any():
            particle_map(top, x[other], y[other], None, size[other], color="0.8", max_size=cap)
        sc = particle_map(top, x[near & rock], y[near & rock], np.asarray(d_["damage"])[near & rock],
                          size[near & rock], cmap="magma_r", vmin=0, vmax=1, max_size=cap)
        top.set_title(f"damage, t = {t * 1e6:.3g} us")
        pr = particle_map(bottom, x[near], y[near], np.asarray(d_["pressure"])[near] * 1e-9, size[near],
                          cmap="viridis", order="value", max_size=cap)
        bottom.set_title(f"pressure (GPa), t = {t * 1e6:.3g} us")
        if j == len(picks) - 1:
            fig.colorbar(sc, ax=top, label="damage D")
        fig.colorbar(pr, ax=bottom, label="p (GPa)")
        for a_ in (top, bottom):
            a_.set_xlabel(f"{names[0]} (mm)")
            a_.set_ylabel(f"{names[1]} (mm)")
    print(f"plane through ({centre[0]:.4g}, {centre[1]:.4g}, {centre[2]:.4g}) m normal to "
          f"({axis[0]:.3g}, {axis[1]:.3g}, {axis[2]:.3g}); particles within h/2 of it")
    savefig(fig, out / "slice_3d.png")


def plot_fragments(args):
    """Fragments coloured by id, damage with the crushed zone and cracks marked, passing curve with
    the Rosin-Rammler and Swebrec fits (from RUN_DIR/fragments, written by rock runs). A 3D run is
    drawn in the mid-plane of its first cylindrical hole (see _fragment_plane)."""
    import matplotlib.pyplot as plt
    from plotlib.io import read_vtu
    fdir = Path(args.run_dir) / "fragments"
    out = Path(args.out)
    if not (fdir / "fragments.vtu").is_file() or not (fdir / "fragments.json").is_file():
        raise SystemExit(f"{fdir}: no fragment analysis (a run of a case with damaging rock writes it when it completes; for one that "
                         f"stopped or blew up, `blastsph fragments CASE SNAPSHOT -o NEW/fragments` analyses a "
                         f"snapshot, and `tools/plot.py fragments NEW CASE` draws it)")
    out.mkdir(parents=True, exist_ok=True)
    pts, data = read_vtu(str(fdir / "fragments.vtu"))
    rep = json.loads((fdir / "fragments.json").read_text())
    keep, x, y, names, holes = _fragment_plane(np.asarray(pts), rep)
    frag = np.asarray(data["fragment"]).ravel()[keep]
    dmg = np.asarray(data["damage"]).ravel()[keep]
    mat = np.asarray(data["material"]).ravel()[keep]
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.5))
    rng = np.random.default_rng(1)
    colours = rng.permutation(max(int(frag.max(initial=0)) + 1, 1))
    ok = frag >= 0
    ax[0].scatter(x[~ok], y[~ok], s=1, c="0.85")
    ax[0].scatter(x[ok], y[ok], s=2, c=colours[frag[ok].astype(int)], cmap="tab20")
    ax[0].set_title(f"{rep.get('fragments', 0)} fragments (damage < {rep.get('damage_threshold', 0.9)}); grey: damaged")
    rock_ids = _materials_of_type(load_case(Path(args.case)), Path(args.case), "rock") if Path(args.case).is_file() else [0]
    rock = np.isin(np.rint(mat).astype(int), rock_ids or [0])
    sc = ax[1].scatter(x[rock], y[rock], s=2, c=dmg[rock], cmap="magma_r", vmin=0, vmax=1)
    fig.colorbar(sc, ax=ax[1], label="damage D")
    for h, c in holes:
        t = np.linspace(0, 2 * np.pi, 200)
        r = h["crushed_radius"] * 1e3
        ax[1].plot(c[0] + r * np.cos(t), c[1] + r * np.sin(t), "c--", lw=1.5, label="crushed zone")
        # each crack as a ray from the wall in the direction of its innermost arc, as long as the
        # crack, and its tip where the report puts it (x; o where the crack ends at a free face): a
        # bent or branched crack's tip lies off the ray (reports before 2026-12-17 have no tip
        # directions: no x; before 2026-12-20 no free-face flags: all x)
        r0 = h["hole_radius"] * 1e3
        to_face = h.get("crack_reaches_free_face", [])
        for i, (ang, length) in enumerate(zip(h.get("crack_angles", []), h.get("crack_lengths", []))):
            r1 = r0 + length * 1e3
            ax[1].plot([c[0] + r0 * np.cos(ang), c[0] + r1 * np.cos(ang)],
                       [c[1] + r0 * np.sin(ang), c[1] + r1 * np.sin(ang)], "c-", lw=2)
            if i < len(h.get("crack_tip_angles", [])):
                tip = h["crack_tip_angles"][i]
                face = i < len(to_face) and to_face[i]
                ax[1].plot(c[0] + r1 * np.cos(tip), c[1] + r1 * np.sin(tip), "co" if face else "cx",
                           ms=7 if face else 9, mew=2.5, mfc="none" if face else None)
    ax[1].set_title("damage; crushed zone --, cracks: rays,\ntips x (o: at a free face)")
    for a in ax:
        a.set_aspect("equal")
        a.set_xlabel(f"{names[0]} (mm)")
        a.set_ylabel(f"{names[1]} (mm)")
    savefig(fig, out / "fragments_map.png")
    profiled = [(k, h) for k, h in rep.get("holes", {}).items() if h.get("profile")]
    if profiled:
        # cylindrical holes (3D): crushed radius and crack count along the axis, bottom to top
        fig, ax = plt.subplots(1, 2, figsize=(10, 4.5), sharey=True)
        for k, h in profiled:
            p = h["profile"]
            s = np.asarray(p["along"]) * 1e3
            has = np.asarray(p["rock_particles"]) > 0
            ax[0].plot(np.asarray(p["crushed_radius"])[has] * 1e3, s[has], "o-", label=f"hole {k}")
            ax[1].plot(np.asarray(p["crack_count"])[has], s[has], "o-", label=f"hole {k}")
        ax[0].set_xlabel("crushed radius (mm)")
        ax[1].set_xlabel("radial cracks")
        ax[0].set_ylabel("along the axis from the hole's centre (mm; + up, or + axis)")
        for a in ax:
            a.grid(True, alpha=0.3)
            a.legend()
        fig.suptitle("profile along the cylindrical holes")
        savefig(fig, out / "fragments_profile.png")
    with_ppv = [(k, h["peak_particle_velocity"]) for k, h in rep.get("holes", {}).items()
                if h.get("peak_particle_velocity")]
    if with_ppv:
        # peak particle velocity against distance (ring medians and largest), the fitted K d^-beta
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for k, p in with_ppv:
            d = np.asarray(p["distance"]) * 1e3
            line, = ax.loglog(d, p["median"], "o", ms=3, label=f"hole {k}: ring median")
            ax.loglog(d, p["max"], "+", ms=4, color=line.get_color(), alpha=0.5, label=f"hole {k}: ring largest")
            if p.get("fitted"):
                dd = np.linspace(p["fit_from"], p["fit_to"], 50)
                ax.loglog(dd * 1e3, p["coefficient"] * dd ** -p["exponent"], "k--", lw=1.5,
                          label=f"fit: PPV = {p['coefficient']:.3g} m/s (d / 1 m)^-{p['exponent']:.3g}")
        top = max(max(p["max"]) for _, p in with_ppv)
        ax.set_ylim(1e-3 * top, 2 * top)  # rings the wave has not reached fall off the bottom
        ax.set_xlabel("distance from the hole (mm)")
        ax.set_ylabel("peak particle velocity (m/s)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        savefig(fig, out / "fragments_ppv.png")
    pc = fdir / "passing.csv"
    if pc.exists():
        d = np.genfromtxt(pc, delimiter=",", names=True)
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        ax.semilogx(d["size"] * 1e3, d["passing"], "k.", ms=3, label="fragments (mass passing)")
        for col, style, name in (("rosin_rammler", "b-", "Rosin-Rammler fit"), ("swebrec", "r--", "Swebrec fit")):
            if np.isfinite(d[col]).any():  # a fit that failed is a column of NaN: no curve, no legend entry
                ax.semilogx(d["size"] * 1e3, d[col], style, label=name)
        ax.set_xlabel("equivalent diameter (mm)")
        ax.set_ylabel("mass fraction passing")
        ax.legend()
        savefig(fig, out / "fragments_passing.png")
    else:
        print("note: no passing.csv (fewer than two fragments)")
    _plot_fragments_history(Path(args.run_dir) / "fragments_history.csv", out)


def _plot_fragments_history(csv_path, out):
    """Crushed radius and radial cracks of each hole against time, from the table `blastsph
    fragments CASE RUN` writes (fragments_history.csv): open markers where the hole has not fired
    yet (its rock's damage is other holes' doing), the cracks that reach a free face dashed."""
    if not csv_path.exists():
        return
    import csv
    import matplotlib.pyplot as plt
    with open(csv_path, newline="") as f:
        table = list(csv.DictReader(f))
    if not table or "fired" not in table[0]:
        print(f"note: {csv_path.name} has no 'fired' column (written before 2026-12-21): not drawn")
        return
    table = [r for r in table if r["hole"] != ""]  # a case without a charge: rows without a hole
    if not table:
        print(f"note: {csv_path.name} has no hole rows (a case without a charge): not drawn")
        return
    d = {key: np.array([float(r[key]) for r in table])
         for key in ("time", "hole", "crushed_radius", "crack_count", "cracks_to_free_face", "fired")}
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for k in np.unique(d["hole"]).astype(int):
        rows = {key: v[d["hole"] == k] for key, v in d.items()}
        t = rows["time"] * 1e6
        fired = rows["fired"] == 1
        line, = ax[0].plot(t, rows["crushed_radius"] * 1e3, "-", label=f"hole {k}")
        ax[0].plot(t[fired], rows["crushed_radius"][fired] * 1e3, "o", color=line.get_color())
        ax[0].plot(t[~fired], rows["crushed_radius"][~fired] * 1e3, "o", mfc="none", color=line.get_color())
        ax[1].plot(t, rows["crack_count"], "-o", color=line.get_color(), label=f"hole {k}: radial cracks")
        ax[1].plot(t, rows["cracks_to_free_face"], "--", color=line.get_color(), label=f"hole {k}: to a free face")
        ax[1].plot(t[~fired], rows["crack_count"][~fired], "o", mfc="white", color=line.get_color())
    ax[0].set_xlabel("t (us)")
    ax[0].set_ylabel("crushed radius (mm)")
    ax[0].set_title("crushed radius (open: the hole has not fired yet)")
    ax[1].set_xlabel("t (us)")
    ax[1].set_ylabel("cracks")
    ax[1].set_title("radial cracks from the crushed zone (open: not fired yet)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    savefig(fig, out / "fragments_history.png")


KINDS = {"tnt_1d": plot_tnt_1d, "sod": plot_sod, "gauges": plot_gauges, "slab_2d": plot_slab_2d,
         "rock_2d": plot_rock_2d, "fragments": plot_fragments, "slice_3d": plot_slice_3d}
# The dimensions each kind draws (gauges: any; fragments draws a 3D run in a hole's mid-plane). A
# 3D run's other maps would project every layer onto the x-y plane and merge its holes: refused
# rather than drawn wrong.
KIND_DIMENSION = {"tnt_1d": (1,), "sod": (1,), "slab_2d": (2,), "rock_2d": (2,), "fragments": (2, 3), "slice_3d": (3,)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=sorted(KINDS))
    ap.add_argument("run_dir")
    ap.add_argument("case", help="the case file the run used (CASE.toml)")
    ap.add_argument("--exe", help="blastsph executable (default: <repo>/build/blastsph)")
    ap.add_argument("--out", help="output directory (default RUN_DIR/plots)")
    ap.add_argument("--times", help="comma-separated profile times to plot (s); default the case's [output] times. "
                    "slab_2d (Fig. 11) and rock_2d (Fig. 14): map times, in µs (values > 1e-3) or s, default "
                    "the paper's figure times (see the kinds above)")
    ap.add_argument("--window", type=float, default=2e-3,
                    help="tnt_1d Fig. 6: length behind the burn front whose particles are shown (m)")
    ap.add_argument("--xrange", type=float, nargs=2, default=(0.0, 1.0), help="sod: x range plotted")
    ap.add_argument("--centre-gauges", help="slab_2d: gauges on the centre line (default: the case's first three)")
    ap.add_argument("--surface-gauge", help="slab_2d: the free-surface gauge (default: the case's fourth)")
    ap.add_argument("--pmax", type=float, help="slab_2d Fig. 11: top of the pressure colour scale (GPa)")
    ap.add_argument("--map-margin", type=float, default=0.5,
                    help="slab_2d Fig. 11: view = the initial slab plus this many slab widths on each side")
    ap.add_argument("--damage-times", help="rock_2d Fig. 15: damage-map times (µs; default 124.9,167.3,213.4,340)")
    ap.add_argument("--explosive-times", help="rock_2d Fig. 13: explosive pressure-map times (µs; default 0.5,1.28)")
    ap.add_argument("--stress-lim", type=float,
                    help="rock_2d Fig. 14: fixed +- limit of the stress colour scales (MPa; default per panel, "
                         "the 99th percentile of |sigma|)")
    ap.add_argument("--plane-normal", choices=["x", "y", "z"],
                    help="slice_3d: draw the coordinate plane normal to this axis (default: the hole plane of "
                         "fragments/fragments.json)")
    ap.add_argument("--plane-at", type=float, help="slice_3d: the plane's coordinate along --plane-normal (m; default 0)")
    ap.add_argument("--line-y", type=float, help="rock_2d Fig. 16: y of the gauge line (m; default the hole centre)")
    args = ap.parse_args(argv)
    if not Path(args.run_dir).is_dir():
        raise SystemExit(f"{args.run_dir}: no such run folder (the -o of blastsph run)")
    if args.kind in KIND_DIMENSION and Path(args.case).is_file():
        dim = load_case(Path(args.case)).get("case", {}).get("dimension")
        allowed = KIND_DIMENSION[args.kind]
        if dim is not None and dim not in allowed:
            raise SystemExit(f"{args.case}: a {dim}D case; plot kind '{args.kind}' draws "
                             f"{' and '.join(f'{d}D' for d in allowed)} runs only (use 'gauges', or ParaView on the snapshots)")
    if args.out is None:
        args.out = str(Path(args.run_dir) / "plots")
    KINDS[args.kind](args)


if __name__ == "__main__":
    main()
