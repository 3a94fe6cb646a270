"""Readers for blastsph output files.

Run directory layout (see the solver's output writer):
    profiles/snap_NNNN.csv   1D only; first line "# t = <seconds>", then header
                             x,rho,p,v,e,Y,h,alpha,c,material,escaped
                             (escaped = 1: the particle reached the density cut-off
                             and left the calculation; runs before 2026-12-17 lack it)
    gauges/<name>.csv        header t,x,y,z,rho,p,vx,vy,vz,Y,sxx,syy,szz,sxy,damage,sxz,syz
    summary.json             run statistics and conservation checks
    snapshots/*.vtu, snapshots.pvd
"""
from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

_TIME_RE = re.compile(r"t\s*=\s*([-+0-9.eE]+)")


def read_csv(path):
    """Read a numeric CSV with optional leading '#' comment lines.

    Returns (columns, comments): columns maps each header name to a float numpy array,
    comments is the list of comment lines (without the leading '#', stripped).
    """
    path = Path(path)
    comments = []
    header = None
    with path.open() as fh:
        for line in fh:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                comments.append(s[1:].strip())
                continue
            header = [h.strip() for h in s.split(",")]
            break
        if header is None:
            raise ValueError(f"{path}: no header line")
        data = np.loadtxt(fh, delimiter=",", ndmin=2, comments="#")
    if data.size == 0:
        data = np.zeros((0, len(header)))
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} columns but header has {len(header)}")
    return {h: data[:, i].copy() for i, h in enumerate(header)}, comments


def _time_from_comments(comments):
    for c in comments:
        m = _TIME_RE.search(c)
        if m:
            return float(m.group(1))
    return None


def read_profile(path):
    """Read one 1D profile; returns (t, columns) with columns sorted by x."""
    cols, comments = read_csv(path)
    t = _time_from_comments(comments)
    if t is None:
        raise ValueError(f"{path}: no '# t = ...' line")
    order = np.argsort(cols["x"], kind="stable")
    return t, {k: v[order] for k, v in cols.items()}


def list_profiles(run_dir):
    """Sorted list of profile CSV paths of a run directory."""
    return sorted((Path(run_dir) / "profiles").glob("snap_*.csv"))


def read_profiles(run_dir):
    """All profiles of a run as a list of (t, columns), sorted by time."""
    out = [read_profile(p) for p in list_profiles(run_dir)]
    out.sort(key=lambda tc: tc[0])
    return out


def read_gauge(path):
    """Read one gauge history CSV; returns the columns dict."""
    cols, _ = read_csv(path)
    return cols


def read_gauges(run_dir):
    """All gauges of a run: {name: columns}."""
    return {p.stem: read_gauge(p) for p in sorted((Path(run_dir) / "gauges").glob("*.csv"))}


def read_summary(run_dir):
    with (Path(run_dir) / "summary.json").open() as fh:
        return json.load(fh)


def read_vtu(path, with_field_data=False):
    """Read a VTU snapshot with meshio.

    Returns (points, point_data): points is an (N, 3) float array, point_data maps each
    point-data array name (blastsph writes id, material, velocity, density, pressure,
    internal_energy, burn_fraction, smoothing_length, sound_speed, alpha, mass, damage,
    plastic_strain, stress (N, 9), principal_stress (N, 3)) to a numpy array; single-component
    arrays are squeezed to shape (N,). With with_field_data=True a third item, the field data
    dict (e.g. {"TimeValue": t}, single values as Python floats), is returned too.
    """
    import meshio  # imported lazily: only the VTU kinds need it

    mesh = meshio.read(str(path))
    points = np.asarray(mesh.points, dtype=float)
    data = {}
    for k, v in mesh.point_data.items():
        v = np.asarray(v)
        if v.ndim == 2 and v.shape[1] == 1:
            v = v[:, 0]
        data[k] = v
    if not with_field_data:
        return points, data
    fdata = {}
    for k, v in getattr(mesh, "field_data", {}).items():
        v = np.asarray(v)
        fdata[k] = float(v.ravel()[0]) if v.size == 1 else v
    return points, data, fdata


def vtu_time(path):
    """The snapshot time stored in a VTU's TimeValue field (None if absent)."""
    return read_vtu(path, with_field_data=True)[2].get("TimeValue")


def read_pvd(path):
    """Read a ParaView collection file; returns a list of (time, vtu_path) sorted by time."""
    path = Path(path)
    root = ET.parse(path).getroot()
    out = []
    for ds in root.iter("DataSet"):
        t = float(ds.get("timestep", "nan"))
        out.append((t, (path.parent / ds.get("file")).resolve()))
    out.sort(key=lambda x: x[0])
    return out
