"""Shared helpers for the blastsph plotting scripts (tools/plot.py, tools/fig7_reaction_zone.py).

Modules
-------
io      reading solver output: 1D profiles, gauge histories, summary.json, VTU snapshots (meshio)
case    reading case files and the explosive data files they reference; writing modified copies
solver  locating the blastsph executable, running cases and ``blastsph exact``
jwl     JWL product equation of state: Hugoniot, Rayleigh line, CJ state, Taylor wave
style   matplotlib set-up (Agg backend) and common styling

Only numpy, matplotlib and (for VTU) meshio are needed; run with /usr/bin/python3 (>= 3.11, tomllib).
"""
from .io import (read_csv, read_profile, list_profiles, read_profiles, read_gauge, read_gauges,
                 read_summary, read_vtu, vtu_time, read_pvd)
from .case import (repo_root, load_case, resolve_data_file, material_table, jwl_params,
                   dump_toml, write_case)
from .solver import find_exe, run_case, run_exact
from .jwl import JWL

__all__ = [
    "read_csv", "read_profile", "list_profiles", "read_profiles", "read_gauge", "read_gauges",
    "read_summary", "read_vtu", "vtu_time", "read_pvd",
    "repo_root", "load_case", "resolve_data_file", "material_table", "jwl_params", "dump_toml",
    "write_case", "find_exe", "run_case", "run_exact", "JWL",
]
