#!/usr/bin/python3
"""Checks of the 1D Lagrangian reference hydrocode (tools/lagrange_burn.py) against exact
results it does not compute the same way (run by CTest as `lagrange_burn_reference`):
  * planar program burn at D = 6930 m/s: the steady reaction zone ends at the weak point of the
    Rayleigh line on the product Hugoniot (20.627 GPa for TNT, an independent grid scan; the
    C++ overdrivenStates gives the same), so the peak must be within 0.5% of it and clearly
    below the strong point (21.384 GPa);
  * the weak and strong points themselves, and their merging at the set's own D_CJ (6929.35 m/s);
  * a cylindrical (diverging) front at the same resolution peaks lower than the planar one.
"""
import sys
import tomllib
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lagrange_burn as L  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
with open(ROOT / "data/explosives/tnt.toml", "rb") as fh:
    TNT = tomllib.load(fh)


class RayleighHugoniot(unittest.TestCase):
    def test_weak_and_strong_points_at_6930(self):
        (vw, pw), (vs, ps) = L.rayleigh_hugoniot_points(TNT, 6930.0)
        self.assertAlmostEqual(pw / 1e9, 20.627, delta=0.01)
        self.assertAlmostEqual(ps / 1e9, 21.384, delta=0.01)
        self.assertGreater(vw, vs)

    def test_points_merge_at_the_cj_speed(self):
        pts = L.rayleigh_hugoniot_points(TNT, 6929.36)
        self.assertEqual(len(pts), 2)
        self.assertAlmostEqual(pts[0][1] / 1e9, 21.0, delta=0.1)
        self.assertAlmostEqual(pts[1][1] / 1e9, 21.0, delta=0.1)
        self.assertEqual(L.rayleigh_hugoniot_points(TNT, 6900.0), [])


class ProgramBurn(unittest.TestCase):
    def test_planar_peak_is_the_weak_point(self):
        (_, pw), (_, ps) = L.rayleigh_hugoniot_points(TNT, TNT["D_cj"])
        peak, _, _ = L.run(TNT, "planar", 2e-5, 0.025, 6e-4, [0.02], cfl=0.1)
        self.assertLess(abs(peak[0] / pw - 1), 0.005, f"peak {peak[0] / 1e9:.3f} GPa")
        self.assertLess(peak[0], pw + 0.5 * (ps - pw))

    def test_diverging_front_peaks_lower(self):
        planar, _, _ = L.run(TNT, "planar", 4e-5, 0.025, 6e-4, [0.02], cfl=0.1)
        cyl, _, _ = L.run(TNT, "cylindrical", 4e-5, 0.025, 6e-4, [0.02], cfl=0.1)
        self.assertLess(cyl[0], 0.95 * planar[0])


if __name__ == "__main__":
    unittest.main()
