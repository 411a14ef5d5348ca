# SPDX-License-Identifier: GPL-3.0-or-later
"""Scoring against values worked out by hand (scripts/sorter_eval)."""
import os
import subprocess
import sys
import tempfile
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(TOP, "scripts"))
from sorter_eval import scoring  # noqa: E402
from sorter_eval.tables import InputError  # noqa: E402

CROSSINGS = """id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz
1,1,2,1,x,0,+1,1.0,0,0.01,0.002,1.0,0.1,0
1,1,2,1,x,0.075,+1,1.08,0.075,0.0185,-0.02,0.9,0.1,-0.5
2,1,1,0,x,0,+1,2.0,0,-0.02,0.002,1.5,0.0,0
2,1,1,0,x,0.075,+1,2.06,0.075,-0.0199,-0.02,1.4,0,-0.5
3,1,1,0,x,0,+1,3.0,0,0.0,0.002,1.2,0.0,0
"""
TRUTH = """frame,row,id,x,y,vx,vy
10,0,1,-0.01,0.009,1.0,0.1
10,1,2,-0.03,-0.02,1.5,0
11,0,2,-0.022,-0.02,1.5,0
"""
TRACKS = """track,color,t_exit,x_exit,y_exit,vx,vy,t_bar,y_bar,nozzle,last_frame,last_row
7,1,1.0,0,0.01,1,0.1,1.077,0.0180,8,10,0
8,0,2.0,0,-0.02,1.5,0,2.061,-0.0200,6,11,0
9,0,2.0,0,0.05,1.5,0,2.5,0.05,12,99,3
"""
SEPARATION = """id,color,mass,compartment,ejected
1,1,2.7e-5,reject,1
2,1,2.7e-5,accept,0
3,0,2.7e-5,reject,1
4,0,2.7e-5,accept,0
5,0,2.7e-5,accept,0
6,0,2.7e-5,machine,0
7,1,2.7e-5,lost,0
8,0,2.7e-5,lost,0
9,0,2.7e-5,lost,0
"""


def write(directory, name, text):
    path = os.path.join(directory, name)
    with open(path, "w") as f:
        f.write(text)
    return path


class Scoring(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.crossings = write(self.tmp.name, "crossings.csv", CROSSINGS)

    def tearDown(self):
        self.tmp.cleanup()

    def test_models_against_hand_values(self):
        belt_end = scoring.first_crossings(self.crossings, 0.0)
        at_bar = scoring.first_crossings(self.crossings, 0.075)
        self.assertEqual(sorted(belt_end), [1, 2, 3])
        self.assertEqual(sorted(at_bar), [1, 2])
        self.assertAlmostEqual(scoring.mean_belt_end_speed(belt_end), (1.0 + 1.5 + 1.2) / 3)
        # line scan with v_pr = 1.25: particle 1 predicted at 1.06 s, y 10 mm -> +20 ms, +8.5 mm
        d = scoring.deviations(scoring.line_scan_predictions(belt_end, 1.25, 0.075), at_bar)
        self.assertEqual(list(d.ids), [1, 2])
        self.assertAlmostEqual(d.time_ms[0], 20.0)
        self.assertAlmostEqual(d.y_mm[0], 8.5)
        self.assertEqual(d.without_truth, 1)  # particle 3 never reached the bar
        # ideal CV: 1.0 + 0.075/1.0 = 1.075 s, 0.01 + 0.1*0.075 = 0.0175 m -> +5 ms, +1 mm
        d = scoring.deviations(scoring.ideal_cv_predictions(belt_end, 0.075), at_bar)
        self.assertAlmostEqual(d.time_ms[0], 5.0)
        self.assertAlmostEqual(d.y_mm[0], 1.0)
        self.assertAlmostEqual(d.time_ms[1], 10.0)  # 2.06 - (2 + 0.05)

    def test_tracking_attributed_through_the_truth_file(self):
        tracks = write(self.tmp.name, "p.csv", TRACKS)
        truth = write(self.tmp.name, "t.csv", TRUTH)
        predicted, unattributed = scoring.tracker_predictions(tracks, truth)
        self.assertEqual(unattributed, 1)  # frame 99 row 3 is not in the truth file
        d = scoring.deviations(predicted, scoring.first_crossings(self.crossings, 0.075))
        self.assertAlmostEqual(d.time_ms[0], 3.0)   # 1.080 - 1.077
        self.assertAlmostEqual(d.y_mm[0], 0.5)      # 18.5 - 18.0
        self.assertAlmostEqual(d.time_ms[1], -1.0)  # 2.060 - 2.061

    def test_box_stats_follow_the_papers_whisker_rule(self):
        s = scoring.box_stats([4.0, 1.0, 3.0, 100.0, 2.0])
        self.assertEqual((s.q1, s.median, s.q3), (2.0, 3.0, 4.0))
        self.assertEqual((s.whisker_low, s.whisker_high, s.outliers), (1.0, 4.0, 1))
        with self.assertRaises(InputError):
            scoring.box_stats([])

    def test_sorting_quality(self):
        q = scoring.sorting_quality(write(self.tmp.name, "s.csv", SEPARATION))
        self.assertEqual((q.red, q.blue, q.in_machine, q.red_lost, q.blue_lost), (2, 3, 1, 1, 2))
        self.assertAlmostEqual(q.correctly_ejected, 50.0)
        self.assertAlmostEqual(q.falsely_ejected, 100.0 / 3)

    def test_unknown_compartment_is_an_error(self):
        bad = write(self.tmp.name, "s.csv", SEPARATION.replace("5,0,2.7e-5,accept,0", "5,0,2.7e-5,bin,0"))
        with self.assertRaisesRegex(InputError, r"s\.csv:6: expected compartment accept, reject, lost or machine, found 'bin'"):
            scoring.sorting_quality(bad)

    def test_bad_input_names_file_and_line(self):
        bad = write(self.tmp.name, "bad.csv", CROSSINGS.replace("1.08,", "soon,"))
        with self.assertRaisesRegex(InputError, r"bad\.csv:3: expected a number in column t, found 'soon'"):
            scoring.first_crossings(bad, 0.075)
        with self.assertRaisesRegex(InputError, r"short\.csv:1: expected columns"):
            scoring.first_crossings(write(self.tmp.name, "short.csv", "id,t\n1,2\n"), 0.0)
        with self.assertRaisesRegex(InputError, r"nan\.csv:2: expected a finite number"):
            scoring.first_crossings(write(self.tmp.name, "nan.csv", CROSSINGS.replace("1.0,0,0.01", "nan,0,0.01")), 0.0)

    def test_command_line_writes_report_and_plot(self):
        out = os.path.join(self.tmp.name, "eval")
        tracks = write(self.tmp.name, "p.csv", TRACKS)
        truth = write(self.tmp.name, "t.csv", TRUTH)
        run = subprocess.run([sys.executable, os.path.join(TOP, "scripts", "evaluate"), "accuracy", "--crossings",
                              self.crossings, "--tracking", tracks, "--truth", truth, "--out", out],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("| tracking | 2 |", run.stdout)
        for name in ("deviations.csv", "accuracy.md", "deviations.png"):
            self.assertTrue(os.path.getsize(os.path.join(out, name)) > 0, name)
        run = subprocess.run([sys.executable, os.path.join(TOP, "scripts", "evaluate"), "sorting",
                              os.path.join(self.tmp.name, "missing.csv")], capture_output=True, text=True)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("missing.csv: cannot open", run.stderr)


if __name__ == "__main__":
    unittest.main()
