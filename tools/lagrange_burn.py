#!/usr/bin/python3
"""Reference for the program-burn detonation: a 1D Lagrangian finite-difference hydrocode.

Not SPH and sharing no code with blastsph: a staggered-grid von Neumann-Richtmyer scheme in
planar, cylindrical or spherical symmetry, with the same model as physics.md section 2 (JWL
products, program burn Y = clamp((t - r0/D)/dt_b, 0, 1) lit from r = 0, p = Y p_JWL(rho, e),
unreacted explosive without pressure). With enough cells it gives the converged answer of the
*model*, so it separates what the SPH discretisation loses from what the model itself gives:
behind a diverging (cylindrical) front the Taylor wave falls with an infinite slope at the CJ
point, and a reaction zone of finite length w then caps the peak below P_CJ by an amount that
depends on w/r (docs/validation.md, 2D TNT slab).

Scheme (per step): nodal accelerations a_i = -r_i^k (P_j - P_{j-1}) / M_i with P = p + q and
M_i the nodal mass per unit area/radian/steradian (k = 0, 1, 2); u += dt a; r += dt u; cell
densities from the new volumes; viscosity q = rho (c_q du^2 + c_l c |du|) in compressed cells;
energy with the time-centred pressure e1 = e0 - ((p0 + p1)/2 + q) (1/rho1 - 1/rho0), solved in
closed form because p_JWL is linear in e. Inner boundary: free surface in planar geometry (the
paper's 1D case), the symmetry axis / centre otherwise; outer boundary free.

Usage:
    /usr/bin/python3 tools/lagrange_burn.py --geometry cylindrical [--dr 1e-5] [--cfl 0.1] \
        [--gauges 0.02,0.05,0.09] [--w 6e-4] [--length 0.1] [--explosive data/explosives/tnt.toml]
prints the peak pressure and peak material speed of the cell (node) nearest each gauge.
"""
from __future__ import annotations

import argparse
import sys
import tomllib

import numpy as np


def jwl(par, rho, e):
    """Pressure of the fully burnt products (JWL, physics.md Eq. 3) split as a(rho) + omega rho e,
    and the sound speed squared (same definition as physics.md section 1)."""
    theta = rho / par["rho0"]
    A, B, R1, R2, w = par["A"], par["B"], par["R1"], par["R2"], par["omega"]
    e1, e2 = np.exp(-R1 / theta), np.exp(-R2 / theta)
    a = A * (1 - w * theta / R1) * e1 + B * (1 - w * theta / R2) * e2
    p = a + w * rho * e
    da = (A * e1 * (-w / R1 + (1 - w * theta / R1) * R1 / theta**2)
          + B * e2 * (-w / R2 + (1 - w * theta / R2) * R2 / theta**2)) / par["rho0"]
    c2 = da + w * e + p / rho**2 * w * rho
    return a, p, np.maximum(c2, 1e-6 * (A + B) / par["rho0"])


def rayleigh_hugoniot_points(par, D):
    """Where the Rayleigh line of speed D from the unreacted state (p = 0, V = 1) meets the
    product Hugoniot (physics.md section 3): returns [(V, p)] with V = rho0/rho, weak point
    first. At D = D_CJ the two points merge into the CJ point; a program burn at D slightly above
    the set's own D_CJ (6930 against 6929.35 m/s for TNT) is overdriven, and its steady reaction
    zone ends at the weak point."""
    A, B, R1, R2, w, E0, rho0 = (par[k] for k in ("A", "B", "R1", "R2", "omega", "E0", "rho0"))
    V = np.linspace(0.55, 0.95, 400001)
    f = A * (1 - w / (R1 * V)) * np.exp(-R1 * V) + B * (1 - w / (R2 * V)) * np.exp(-R2 * V)
    pH = (f + w * E0 / V) / (1 - w * (1 - V) / (2 * V))
    g = pH - rho0 * D * D * (1 - V)
    roots = []
    for j in np.where(np.diff(np.sign(g)) != 0)[0]:
        t = g[j] / (g[j] - g[j + 1])                # linear interpolation between samples
        Vr = V[j] + t * (V[j + 1] - V[j])
        roots.append((Vr, rho0 * D * D * (1 - Vr)))
    return sorted(roots, key=lambda vp: vp[1])


def run(par, geometry, dr, length, w, gauges, t_end=None, cfl=0.1, cq=2.0, cl=0.3, return_profile=False):
    """Lights the explosive at r = 0, t = 0 and runs until the front is 4 w past the last gauge.
    Returns the peak pressure and peak speed at each gauge and the step count; with
    return_profile also the initial cell centres and every cell's peak pressure (until t_end)."""
    k = {"planar": 0, "cylindrical": 1, "spherical": 2}[geometry]
    D, rho0 = par["D_cj"], par["rho0"]
    n = int(round(length / dr))
    r = np.linspace(0.0, length, n + 1)
    vol = lambda x: x ** (k + 1) / (k + 1)
    m = rho0 * np.diff(vol(r))                     # cell masses (per unit area / radian / sr)
    M = np.zeros(n + 1)
    M[:-1] += 0.5 * m
    M[1:] += 0.5 * m
    rc0 = 0.5 * (r[:-1] + r[1:])
    t_burn = rc0 / D
    dtb = w / D
    rho = np.full(n, rho0)
    e = np.full(n, par["E0"] / rho0)
    u = np.zeros(n + 1)
    p = np.zeros(n)
    q = np.zeros(n)
    Y = np.zeros(n)
    cells = [int(np.argmin(abs(rc0 - g))) for g in gauges]
    nodes = [int(np.argmin(abs(r - g))) for g in gauges]
    peak_all = np.zeros(n)                          # peak pressure of every cell
    peak_p = np.zeros(len(gauges))
    peak_u = np.zeros(len(gauges))
    if t_end is None:
        t_end = (max(gauges) + 4 * w) / D + 0.3e-6
    t = 0.0
    _, _, c2 = jwl(par, rho, e)
    steps = 0
    while t < t_end:
        drc = np.diff(r)
        du = np.diff(u)
        dt = cfl * np.min(drc / (np.sqrt(c2) + 2 * cq * np.maximum(-du, 0.0) + 1e-30))
        dt = min(dt, t_end - t)
        P = p + q
        f = np.zeros(n + 1)
        f[1:-1] = -(r[1:-1] ** k) * (P[1:] - P[:-1])
        f[-1] = (r[-1] ** k) * P[-1]               # free outer surface
        f[0] = -P[0] if k == 0 else 0.0            # planar: free; curved: centre / axis
        u += dt * f / M
        if k > 0:
            u[0] = 0.0
        r += dt * u
        t += dt
        rho_new = m / np.diff(vol(r))
        du = np.diff(u)
        a_new, _, c2 = jwl(par, rho_new, e)         # a(rho) does not depend on e
        q = np.where(du < 0, rho_new * (cq * du * du + cl * np.sqrt(c2) * np.abs(du)), 0.0)
        Y = np.maximum(Y, np.clip((t - t_burn) / dtb, 0.0, 1.0))
        dv = 1.0 / rho_new - 1.0 / rho
        e_new = (e - (0.5 * p + q + 0.5 * Y * a_new) * dv) / (1 + 0.5 * Y * par["omega"] * rho_new * dv)
        p_new = Y * (a_new + par["omega"] * rho_new * e_new)
        neg = p_new < 0                             # gas carries no tension: floor at 0
        e_new = np.where(neg, e - (0.5 * p + q) * dv, e_new)
        p_new = np.maximum(p_new, 0.0)
        rho, e, p = rho_new, e_new, p_new
        _, _, c2 = jwl(par, rho, e)
        np.maximum(peak_all, p, out=peak_all)
        peak_p = np.maximum(peak_p, p[cells])
        peak_u = np.maximum(peak_u, u[nodes])
        steps += 1
    if return_profile:
        return peak_p, peak_u, steps, rc0, peak_all
    return peak_p, peak_u, steps


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--explosive", default="data/explosives/tnt.toml")
    ap.add_argument("--geometry", choices=["planar", "cylindrical", "spherical"], default="cylindrical")
    ap.add_argument("--dr", type=float, default=1e-5)
    ap.add_argument("--length", type=float, default=0.1)
    ap.add_argument("--w", type=float, default=6e-4, help="reaction-zone length (m)")
    ap.add_argument("--gauges", default="0.02,0.05,0.09")
    ap.add_argument("--cfl", type=float, default=0.1)
    args = ap.parse_args(argv)
    with open(args.explosive, "rb") as fh:
        par = tomllib.load(fh)
    gauges = [float(g) for g in args.gauges.split(",")]
    peak_p, peak_u, steps = run(par, args.geometry, args.dr, args.length, args.w, gauges, cfl=args.cfl)
    print(f"{args.geometry}, dr = {args.dr:g} m, w = {args.w:g} m, cfl = {args.cfl:g}, {steps} steps")
    pts = rayleigh_hugoniot_points(par, par["D_cj"])
    print("  Rayleigh line at D = {:g} m/s meets the product Hugoniot at ".format(par["D_cj"])
          + ", ".join(f"p = {p / 1e9:.3f} GPa (V = {v:.4f})" for v, p in pts)
          + " (the weak point is the planar steady end state)")
    for g, pp, uu in zip(gauges, peak_p, peak_u):
        print(f"  r = {g:g} m: peak p {pp / 1e9:.3f} GPa, peak u {uu:.1f} m/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
