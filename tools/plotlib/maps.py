"""2D particle maps and snapshot selection for the 2D kinds of tools/plot.py (slab_2d, rock_2d).

snapshot_index     (time, path) of every VTU snapshot of a run (snapshots.pvd, else the files)
pick_snapshots     the snapshot nearest each requested time, with a tolerance and a printed note
load_snapshot      points + point data of one snapshot, cached
particle_map       draw particles as discs of their own size (sqrt(m/rho) in 2D) coloured by a field
arrival_time       first time a history exceeds a fraction of its peak (linear interpolation)
fit_line           least-squares line y = a + b x with the slope's standard error
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from .io import read_pvd, read_vtu


def snapshot_index(run_dir):
    """All snapshots of a run as a sorted list of (t, path).

    Uses RUN_DIR/snapshots.pvd when present, else reads the TimeValue of every
    RUN_DIR/snapshots/*.vtu. Entries whose file is missing are dropped.
    """
    run_dir = Path(run_dir)
    pvd = run_dir / "snapshots.pvd"
    out = []
    if pvd.exists():
        out = [(t, p) for t, p in read_pvd(pvd) if Path(p).exists()]
    if not out:
        for p in sorted((run_dir / "snapshots").glob("*.vtu")):
            _, _, f = read_vtu(p, with_field_data=True)
            t = f.get("TimeValue")
            if t is not None:
                out.append((float(t), p.resolve()))
    out.sort(key=lambda x: x[0])
    return out


def pick_snapshots(index, times, rel_tol=0.05, abs_tol=5e-8, label=""):
    """For each wanted time, the nearest snapshot (t_want, t_snap, path); None when too far.

    A snapshot counts when |t_snap - t_want| <= max(rel_tol * t_want, abs_tol); otherwise a
    note is printed and the entry is None (the caller skips that panel / figure).
    """
    out = []
    for w in times:
        if not index:
            print(f"note: {label}no snapshots at all (wanted t = {w * 1e6:g} us)")
            out.append(None)
            continue
        t, p = min(index, key=lambda tp: abs(tp[0] - w))
        if abs(t - w) <= max(rel_tol * abs(w), abs_tol):
            if abs(t - w) > 1e-3 * abs(w) + 1e-12:
                print(f"note: {label}t = {w * 1e6:g} us: using the nearest snapshot, t = {t * 1e6:.4g} us")
            out.append((w, t, p))
        else:
            print(f"note: {label}no snapshot near t = {w * 1e6:g} us (nearest {t * 1e6:.4g} us): skipped")
            out.append(None)
    return out


@lru_cache(maxsize=16)
def _load(path):
    pts, data = read_vtu(path)
    return pts, data


def load_snapshot(path):
    """(points (N, 3), point_data dict) of a VTU snapshot; cached (treat as read-only)."""
    return _load(str(path))


def particle_size(data, dim=2):
    """Particle diameter estimate: (m/rho)^(1/dim); smoothing length / 1.2 if mass is absent."""
    if "mass" in data and "density" in data:
        with np.errstate(divide="ignore", invalid="ignore"):
            d = (np.asarray(data["mass"]) / np.asarray(data["density"])) ** (1.0 / dim)
        if np.all(np.isfinite(d)) and np.all(d > 0):
            return d
    return np.asarray(data["smoothing_length"]) / 1.2


def particle_map(ax, x, y, c, size, cmap="viridis", norm=None, vmin=None, vmax=None,
                 order="value", max_size=None, color=None, scale=2 / np.sqrt(np.pi)):
    """Draw particles as filled discs coloured by ``c`` (or in one ``color`` when c is None).

    Discs are drawn in data units (EllipseCollection), so the picture is resolution independent
    and expanded gas particles cover the area they represent: diameter = scale * size, with the
    default scale giving a disc of the same area as a square of side ``size`` (the particle
    spacing, e.g. from particle_size). order="value" draws high values last (on top); "abs"
    by |c|; None keeps the given order. max_size caps ``size``. Returns the collection (pass it
    to colorbar). Sets equal aspect and the data limits.
    """
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import Normalize

    x, y, size = (np.asarray(a, float) for a in (x, y, size))
    if max_size is not None:
        size = np.minimum(size, max_size)
    size = size * scale
    if c is None:
        col = EllipseCollection(size, size, np.zeros_like(size), units="xy",
                                offsets=np.column_stack([x, y]), offset_transform=ax.transData,
                                facecolors=color or "0.7", linewidths=0)
        ax.add_collection(col)
        ax.set_aspect("equal")
        ax.grid(False)
        return col
    c = np.asarray(c, float)
    if order == "value":
        k = np.argsort(c, kind="stable")
    elif order == "abs":
        k = np.argsort(np.abs(c), kind="stable")
    else:
        k = np.arange(len(c))
    x, y, c, size = x[k], y[k], c[k], size[k]
    if norm is None:
        norm = Normalize(vmin=np.nanmin(c) if vmin is None else vmin,
                         vmax=np.nanmax(c) if vmax is None else vmax)
    col = EllipseCollection(size, size, np.zeros_like(size), units="xy",
                            offsets=np.column_stack([x, y]), offset_transform=ax.transData,
                            cmap=cmap, norm=norm, linewidths=0)
    col.set_array(c)
    ax.add_collection(col)
    if len(x):
        pad = 0.5 * float(np.max(size))
        ax.set_xlim(x.min() - pad, x.max() + pad)
        ax.set_ylim(y.min() - pad, y.max() + pad)
    ax.set_aspect("equal")
    ax.grid(False)
    return col


def arrival_time(t, f, frac=0.5):
    """First time f exceeds frac * max(f), linearly interpolated between samples (nan if none)."""
    t, f = np.asarray(t, float), np.asarray(f, float)
    if f.size == 0 or not np.isfinite(f).any() or np.nanmax(f) <= 0:
        return float("nan")
    level = frac * np.nanmax(f)
    i = int(np.argmax(f >= level))
    if i == 0:
        return float(t[0])
    f0, f1 = f[i - 1], f[i]
    return float(t[i - 1] + (level - f0) / (f1 - f0) * (t[i] - t[i - 1]))


def fit_line(x, y):
    """Least-squares line y = a + b x; returns dict a, b, b_stderr, residual_rms (nan if < 2 points)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 2:
        return {"a": float("nan"), "b": float("nan"), "b_stderr": float("nan"), "residual_rms": float("nan")}
    A = np.column_stack([np.ones_like(x), x])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    res = y - A @ coef
    dof = x.size - 2
    se = float(np.sqrt(res @ res / dof / np.sum((x - x.mean()) ** 2))) if dof > 0 else float("nan")
    return {"a": float(coef[0]), "b": float(coef[1]), "b_stderr": se,
            "residual_rms": float(np.sqrt(np.mean(res ** 2)))}
