#!/usr/bin/env python3
"""Continuity-equation density against the kernel-summed density, particle by particle.

blastsph integrates the density (Eq. 19, or the volume form); SPH's other estimate is the kernel
sum rho_a = sum_b m_b W(r_ab, h_ab) with h_ab = (h_a + h_b)/2 (Eq. 18's cubic spline, the solver's
normalisation). For the particles of each snapshot inside a box, this prints the particle of
largest pressure with both densities, and the mean ratio over burnt (Y = 1) and unburnt
(Y = 0) particles of the box. Used for docs/validation.md (2D slab, gauge 3):

    /usr/bin/python3 tools/kernel_density_check.py RUN/snapshots/snap_000*.vtu \
        --box=-1e-4,1e-4,0.086,0.094
"""
import argparse
import math

import meshio
import numpy as np


def kernel(r, h, dim):
    s = r / h
    g = {1: 1.0, 2: 15.0 / (7.0 * math.pi), 3: 3.0 / (2.0 * math.pi)}[dim] / h ** dim
    w = np.where(s < 1, 2.0 / 3.0 - s * s + 0.5 * s ** 3, np.where(s < 2, (2.0 - s) ** 3 / 6.0, 0.0))
    return g * w


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("snapshots", nargs="+")
    ap.add_argument("--box", required=True,
                    help="xmin,xmax[,ymin,ymax[,zmin,zmax]] (m): the particles examined")
    ap.add_argument("--dim", type=int, default=0, help="dimension (default: from the box)")
    a = ap.parse_args()
    a.box = [float(v) for v in a.box.split(",")]
    dim = a.dim or len(a.box) // 2
    if len(a.box) != 2 * dim:
        raise SystemExit("--box needs 2 numbers per dimension")
    for f in a.snapshots:
        m = meshio.read(f)
        n = len(m.points)
        pd = {k: np.asarray(v).reshape(n, -1) for k, v in m.point_data.items()}
        x = m.points[:, :dim]
        rho, h, mass = pd["density"][:, 0], pd["smoothing_length"][:, 0], pd["mass"][:, 0]
        p, Y = pd["pressure"][:, 0], pd["burn_fraction"][:, 0]
        inside = np.all([(x[:, k] >= a.box[2 * k]) & (x[:, k] <= a.box[2 * k + 1]) for k in range(dim)], axis=0)
        rows = []
        for i in np.flatnonzero(inside):
            r = np.linalg.norm(x - x[i], axis=1)
            hab = 0.5 * (h + h[i])
            near = r < 2 * hab
            rows.append((i, rho[i], float(np.sum(mass[near] * kernel(r[near], hab[near], dim)))))
        if not rows:
            print(f"{f}: no particle in the box")
            continue
        i, r_int, r_sum = max(rows, key=lambda t: p[t[0]])
        print(f"{f}: largest p {p[i]:.5g} (Y {Y[i]:.2f}) at {np.array2string(x[i], precision=6)}: "
              f"rho {r_int:.6g}, kernel sum {r_sum:.6g}, ratio {r_int / r_sum:.4f}")
        for label, keep in (("burnt (Y = 1)", lambda j: Y[j] >= 1.0),
                            ("unburnt (Y = 0)", lambda j: Y[j] == 0.0)):
            ratios = [ri / rs for j, ri, rs in rows if keep(j)]
            if ratios:
                print(f"    {label}: mean rho / kernel sum {np.mean(ratios):.4f} over {len(ratios)}")


if __name__ == "__main__":
    main()
