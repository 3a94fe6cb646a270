"""Running the blastsph executable: cases and ``blastsph exact``."""
from __future__ import annotations

import io
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from .case import repo_root


def find_exe(exe=None):
    """The blastsph executable: the given path, $BLASTSPH, <repo>/build/blastsph, or PATH."""
    cands = []
    if exe:
        cands.append(Path(exe))
    if os.environ.get("BLASTSPH"):
        cands.append(Path(os.environ["BLASTSPH"]))
    cands += [repo_root() / "build" / "blastsph", repo_root() / "build-plots" / "blastsph"]
    for c in cands:
        if c.is_file() and os.access(c, os.X_OK):
            return c.resolve()
    w = shutil.which("blastsph")
    if w:
        return Path(w)
    if exe:
        raise FileNotFoundError(f"blastsph executable {exe} not found")
    raise FileNotFoundError("blastsph executable not found; pass --exe")


def run_case(exe, case_path, out_dir, threads=None, quiet=True, log=None):
    """Run ``blastsph run CASE -o OUT [-q] [--threads N]``; raises on a non-zero exit status."""
    cmd = [str(find_exe(exe)), "run", str(case_path), "-o", str(out_dir)]
    if quiet:
        cmd.append("-q")
    if threads:
        cmd += ["--threads", str(threads)]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if log is not None:
        Path(log).write_text(" ".join(cmd) + "\n" + res.stdout + res.stderr)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stdout}{res.stderr}")
    return Path(out_dir)


def run_exact(exe, case_path, time, points=None):
    """Exact 1D solution of the case's [exact] section at ``time`` (``blastsph exact``).

    Returns a dict of numpy arrays (x, rho, p, v, Y), sorted by x.
    """
    cmd = [str(find_exe(exe)), "exact", str(case_path), "--time", repr(float(time))]
    if points:
        cmd += ["-n", str(int(points))]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stdout}{res.stderr}")
    lines = [l for l in res.stdout.splitlines() if l.strip() and not l.lstrip().startswith("#")]
    header = [h.strip() for h in lines[0].split(",")]
    data = np.loadtxt(io.StringIO("\n".join(lines[1:])), delimiter=",", ndmin=2)
    cols = {h: data[:, i] for i, h in enumerate(header)}
    order = np.argsort(cols["x"], kind="stable")
    return {k: v[order] for k, v in cols.items()}
