"""Self-checks of the plotting helpers: ``/usr/bin/python3 -m plotlib.selftest [RUN_DIR]`` from tools/.

Checks the CJ state and Taylor-wave values of the TNT set against docs/physics.md section 2-3,
the TOML writer (round trip through tomllib) and, given a 1D run directory with VTU snapshots,
that read_vtu agrees with the profile CSVs.
"""
from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import numpy as np

from . import JWL, dump_toml, jwl_params, list_profiles, load_case, read_profile, read_pvd, read_vtu, repo_root


def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg)
    return bool(cond)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ok = True
    case_path = repo_root() / "cases" / "tnt_1d.toml"
    case = load_case(case_path)
    eos = JWL.from_table(jwl_params(case, case_path))
    cj = eos.cj()
    ok &= check(abs(cj["V"] - 0.7317) < 2e-4, f"V_CJ = {cj['V']:.5f} (0.7317)")
    ok &= check(abs(cj["p"] / 1e9 - 21.00) < 0.01, f"P_CJ = {cj['p'] / 1e9:.3f} GPa (21.00)")
    ok &= check(abs(cj["D"] - 6929) < 2, f"D = {cj['D']:.1f} m/s (6929)")
    ok &= check(abs(cj["u"] - 1859) < 2, f"u_CJ = {cj['u']:.1f} m/s (1859)")
    ok &= check(abs(cj["c"] - 5070) < 2, f"c_CJ = {cj['c']:.1f} m/s (5070)")
    ok &= check(abs(eos.pressure(eos.rho0, eos.E0 / eos.rho0) / 1e9 - 8.38) < 0.01, "constant-volume burn 8.38 GPa")
    tab = eos.taylor_table(cj)
    for V, p, u, xi in [(0.9, 11.43, 870, 0.768), (1.0, 8.15, 422, 0.646), (1.6, 1.76, -1042, 0.170),
                        (3.0, 0.44, -2045, -0.112)]:
        pp = np.interp(V, tab["V"], tab["p"]) / 1e9
        uu = np.interp(V, tab["V"], tab["u"])
        xx = np.interp(V, tab["V"], tab["xi"]) / cj["D"]
        ok &= check(abs(pp - p) < 0.01 and abs(uu - u) < 2 and abs(xx - xi) < 2e-3,
                    f"Taylor wave V = {V}: p = {pp:.3f} GPa, u = {uu:.1f} m/s, x/Dt = {xx:.4f}")
    doc = {"case": {"name": "x", "dimension": 1, "end_time": 1.44e-05, "flag": True},
           "material": [{"name": "tnt", "file": "data/explosives/tnt.toml"}],
           "region": [{"shape": {"type": "segment", "min": 0.0, "max": 0.1}, "spacing": 2.5e-5}],
           "output": {"times": [5e-7, 1e-6], "vtu": False}, "burn": {"reaction_zone": 0.0}}
    ok &= check(tomllib.loads(dump_toml(doc)) == doc, "TOML writer round trip")
    ok &= check(tomllib.loads(dump_toml(case)) == case, "TOML writer round trip of cases/tnt_1d.toml")
    if argv:
        run = Path(argv[0])
        for t, vtu in read_pvd(run / "snapshots.pvd"):
            pts, d = read_vtu(vtu)
            tp, prof = read_profile(run / "profiles" / (vtu.stem + ".csv"))
            o = np.argsort(pts[:, 0], kind="stable")
            same = (abs(tp - t) <= 1e-12 + 1e-9 * t and np.array_equal(pts[o, 0], prof["x"])
                    and np.array_equal(d["pressure"][o], prof["p"]) and np.array_equal(d["density"][o], prof["rho"])
                    and np.array_equal(d["velocity"][o, 0], prof["v"]) and np.array_equal(d["burn_fraction"][o], prof["Y"]))
            ok &= check(same, f"read_vtu({vtu.name}) matches profile at t = {t:g} ({len(pts)} points, "
                              f"{len(d)} arrays)")
        ok &= check(len(list_profiles(run)) > 0, "profiles listed")
    print("all ok" if ok else "SOME CHECKS FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
