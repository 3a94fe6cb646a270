#!/usr/bin/python3
"""Checks of tools/interface_rule_study.py (run by CTest as `interface_rule_study`, with the
blastsph executable as its argument): its elastic-box variant, run with both rules into a
temporary folder, must report what docs/validation.md quotes from it, the paper rule's fingers
(cavity on the axes over the diagonals above 1.3 at 10 us; 1.65 measured) and the mirrored rule's
round cavity (within 5%; 1.012); and its damage-zone readout must find the end of a made-up zone.
"""
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import interface_rule_study as study  # noqa: E402

EXE = sys.argv.pop(1) if len(sys.argv) > 1 else str(study.ROOT / "build" / "blastsph")


class ElasticBox(unittest.TestCase):
    def test_paper_rule_fingers_and_mirrored_round(self):
        with tempfile.TemporaryDirectory() as out:
            text = subprocess.run([sys.executable, str(Path(study.__file__)), "--exe", EXE, "--out", out, "--only",
                                   "box_ela", "--threads", "1"], check=True, capture_output=True, text=True).stdout
        ratios = {rule: float(m) for rule, m in re.findall(r"box_ela\s+(\w+)\s+completed.*snap_0002.vtu:.*ratio ([0-9.]+)", text)}
        self.assertEqual(set(ratios), {"paper", "mirrored"}, text)
        self.assertGreater(ratios["paper"], 1.3, text)
        self.assertLess(abs(ratios["mirrored"] - 1.0), 0.05, text)


class ZoneExtent(unittest.TestCase):
    def test_finds_the_first_undamaged_ring_beyond_the_zone(self):
        import meshio
        import numpy as np
        # rock rings every 0.25 mm from 5 to 40 mm, 72 points each: damaged (D = 1) out to 20 mm on
        # the axes and to 15 mm on the diagonals, undamaged beyond; undamaged next to the hole too
        pts, damage = [], []
        for r in np.arange(5e-3, 40e-3, 0.25e-3):
            for deg in np.arange(0, 360, 5.0):
                folded = deg % 90
                edge = 20e-3 if min(folded, 90 - folded) < 10 else 15e-3
                pts.append((r * np.cos(np.radians(deg)), r * np.sin(np.radians(deg)), 0.0))
                damage.append(1.0 if 7e-3 <= r < edge else 0.0)
        with tempfile.TemporaryDirectory() as d:
            path = Path(d) / "snap.vtu"
            n = len(pts)
            meshio.write(str(path), meshio.Mesh(np.array(pts), [("vertex", np.arange(n).reshape(-1, 1))],
                                                point_data={"material": np.zeros(n), "damage": np.array(damage)}))
            axes, diagonals = study.zone_extent(path)
        self.assertAlmostEqual(axes, 20e-3, delta=0.5e-3)
        self.assertAlmostEqual(diagonals, 15e-3, delta=0.5e-3)


if __name__ == "__main__":
    unittest.main()
