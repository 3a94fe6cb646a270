#!/usr/bin/python3
"""Checks of tools/bench.py's --record (run by CTest as `bench_record`): the result row goes into
the table of the '## `make bench` log' section of a markdown file, which is started at the end of
the file the first time; the rest of the file stays byte for byte as it was, and a table with other
columns is refused without touching the file.
The machine's capacity (two one-thread runs at once against one alone) is checked on made-up
timings, and the repository's own log must take a row (its table has this version's columns).
"""
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench  # noqa: E402

ROW1 = "| 2026-12-20 11:40 | f3fc33d | tnt_slab_2d | 64000 | 310 (2 µs) | 7.55 / 4.18 | 1.80 | 1.96 | a | b | 59.7 | 932 | yes | m |"
ROW2 = "| 2026-12-20 11:45 | e95979f | tnt_slab_2d | 64000 | 310 (2 µs) | 7.64 / 4.29 | 1.78 | 1.95 | a | b | 59.6 | 931 | yes | m |"
REPO_LOG = Path(__file__).resolve().parent.parent / "docs" / "benchmarks.md"


class RecordRow(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = Path(self.dir.name) / "benchmarks.md"

    def tearDown(self):
        self.dir.cleanup()

    def leftovers(self):
        return sorted(p.name for p in Path(self.dir.name).iterdir() if p.name != "benchmarks.md")

    def test_starts_the_section_at_the_end_and_keeps_the_rest(self):
        before = "# Benchmarks\n\nSome text.\n\n## Other\n\n| a | b |\n|---|---|\n| 1 | 2 |\n"
        self.path.write_text(before)
        bench.record_row(self.path, ROW1)
        text = self.path.read_text()
        self.assertTrue(text.startswith(before), "the existing text must stay as it was")
        tail = text[len(before):].split("\n")
        self.assertEqual(tail[1], bench.LOG_HEADING)
        self.assertIn(bench.MARKDOWN_HEADER, tail)
        self.assertEqual(tail[-2], ROW1)
        self.assertEqual(self.leftovers(), [])

    def test_a_missing_file_gets_the_section(self):
        bench.record_row(self.path, ROW1)
        lines = self.path.read_text().split("\n")
        self.assertEqual(lines[0], bench.LOG_HEADING)
        self.assertEqual(lines.count(bench.MARKDOWN_HEADER), 1)
        self.assertEqual(lines[-2], ROW1)

    def test_appends_after_the_last_row_of_the_section_only(self):
        bench.record_row(self.path, ROW1)
        after = "\n## Later section\n\n| x | y |\n|---|---|\n| 3 | 4 |\n"
        self.path.write_text(self.path.read_text() + after)
        bench.record_row(self.path, ROW2)
        text = self.path.read_text()
        lines = text.split("\n")
        self.assertEqual(lines.count(bench.MARKDOWN_HEADER), 1, "one table header, not one per row")
        self.assertEqual(lines.index(ROW2), lines.index(ROW1) + 1)
        self.assertTrue(text.endswith(after), "the section after the log must stay as it was")
        self.assertEqual(self.leftovers(), [])

    def test_a_table_with_other_columns_is_refused_untouched(self):
        old = f"# B\n\n{bench.LOG_HEADING}\n\n| date | case |\n|---|---|\n| 2026-12-01 | slab |\n"
        self.path.write_text(old)
        with self.assertRaises(SystemExit) as e:
            bench.record_row(self.path, ROW1)
        self.assertIn("other columns", str(e.exception))
        self.assertEqual(self.path.read_text(), old)
        self.assertEqual(self.leftovers(), [])


    def test_the_repositorys_log_takes_a_row(self):
        self.path.write_text(REPO_LOG.read_text())
        bench.record_row(self.path, ROW1)
        lines = self.path.read_text().split("\n")
        self.assertEqual(lines.count(bench.MARKDOWN_HEADER), 1)
        self.assertIn(ROW1, lines)
        self.assertEqual(ROW1.count("|"), bench.MARKDOWN_HEADER.count("|"))


class MachineCapacity(unittest.TestCase):
    def test_two_independent_cores_give_two(self):
        c = bench.machine_capacity(7.6, [[7.6, 7.6]])
        self.assertAlmostEqual(c["best"], 2.0)

    def test_two_vcpus_sharing_a_core_give_what_they_share(self):
        # docs/benchmarks.md, 2026-12-20 (night): 7.67 s alone, 12.62 and 12.48 s together
        c = bench.machine_capacity(7.67, [[12.62, 12.48], [8.0, 8.0]])
        self.assertAlmostEqual(c["per_round"][0], 7.67 / 12.62 + 7.67 / 12.48)
        self.assertAlmostEqual(c["per_round"][0], 1.22, places=2)
        self.assertAlmostEqual(c["best"], 2 * 7.67 / 8.0)


if __name__ == "__main__":
    unittest.main()
