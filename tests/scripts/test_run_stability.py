# SPDX-License-Identifier: GPL-3.0-or-later
"""scripts/run-stability: a table run alone replaces only its own part of docs/stability.md."""
import importlib.machinery
import importlib.util
import os
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
loader = importlib.machinery.SourceFileLoader("run_stability", os.path.join(TOP, "scripts", "run-stability"))
spec = importlib.util.spec_from_loader("run_stability", loader)
run_stability = importlib.util.module_from_spec(spec)
loader.exec_module(run_stability)
BEGIN, END = run_stability.BEGIN, run_stability.END

DOCUMENT = f"""# Stability

Words before.

{BEGIN}
### First

old first

### Second

old second
| a | b |
{END}

## After
"""


class WithTables(unittest.TestCase):
    def test_one_table_replaced_the_others_kept_in_order(self):
        text = run_stability.with_tables(DOCUMENT, {"Second": "new second"}, ["First", "Second", "Third"])
        self.assertEqual(text, f"# Stability\n\nWords before.\n\n{BEGIN}\n### First\n\nold first\n\n"
                               f"### Second\n\nnew second\n{END}\n\n## After\n")

    def test_a_new_table_takes_its_place_in_the_order(self):
        text = run_stability.with_tables(DOCUMENT, {"Third": "t", "Zeroth": "z"}, ["Zeroth", "First", "Second", "Third"])
        inside = text.split(BEGIN)[1].split(END)[0]
        self.assertEqual([line for line in inside.splitlines() if line.startswith("### ")],
                         ["### Zeroth", "### First", "### Second", "### Third"])
        self.assertIn("### Second\n\nold second\n| a | b |\n\n### Third\n\nt\n", inside)


class ThermoRows(unittest.TestCase):
    def test_rows_of_every_table_with_non_finite_values_kept(self):
        log = ("LIGGGHTS (Version ...)\n    Step    Time   Atoms\n       0       0      10\n     100  0.001      10\n"
               "Loop time of 0.5 on 1 procs\nWARNING: something\n    Step    Time   Atoms\n     200  0.002     -nan\n"
               "     300  0.003     inf\nin.flight: finished at t = 0.003 s\n     400  0.004      10\n")
        rows = run_stability.thermo_rows(log)
        self.assertEqual([row[0] for row in rows], [0.0, 100.0, 200.0, 300.0])  # not the line after the end
        self.assertEqual(rows[1], [100.0, 0.001, 10.0])
        self.assertTrue(all(v != v for v in rows[2][2:]))  # nan
        self.assertEqual(rows[3][2], float("inf"))


class FirstError(unittest.TestCase):
    def test_the_first_liggghts_error_or_script_error_else_the_exit_status(self):
        log = "Step Time\nWARNING: not this\nERROR: Fix sorter/nozzlebar: no file (fix_sorter_nozzlebar.cpp:80)\nERROR: later\n"
        self.assertEqual(run_stability.first_error(log, 1), "ERROR: Fix sorter/nozzlebar: no file (fix_sorter_nozzlebar.cpp:80)")
        self.assertEqual(run_stability.first_error("run-case: error: --geo belt_speed: not a number\n", 2),
                         "run-case: error: --geo belt_speed: not a number")
        self.assertEqual(run_stability.first_error("Step Time\n 0 0\n", -11), "exit -11")


class IdenticalRecords(unittest.TestCase):
    def test_records_and_frames_compared_byte_for_byte(self):
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            first, other = os.path.join(tmp, "a"), os.path.join(tmp, "b")
            for run, crossings, frame1 in ((first, "1,2\n", "x"), (other, "1,2\n", "y")):
                os.makedirs(os.path.join(run, "frames"))
                with open(os.path.join(run, "crossings.csv"), "w") as f:
                    f.write(crossings)
                with open(os.path.join(run, "frames", "frame_0.txt"), "w") as f:
                    f.write("same")
                with open(os.path.join(run, "frames", "frame_1.txt"), "w") as f:
                    f.write(frame1)
            with open(os.path.join(first, "departures.csv"), "w") as f:
                f.write("id\n")  # the other run has none: not identical
            with open(os.path.join(first, "truth.csv"), "w") as f, open(os.path.join(other, "truth.csv"), "w") as g:
                f.write("t,x\n0,1.0\n")
                g.write("t,x\n0,1.1\n")  # same size, other bytes
            records, of, frames, of_frames = run_stability.identical_records(first, other)
            self.assertEqual((records, of, frames, of_frames), (1, len(run_stability.RECORDS), 1, 2))


if __name__ == "__main__":
    unittest.main()
