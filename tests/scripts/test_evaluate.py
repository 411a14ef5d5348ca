# SPDX-License-Identifier: GPL-3.0-or-later
"""Scoring against values worked out by hand (scripts/sorter_eval)."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(TOP, "scripts"))
from sorter_eval import compare  # noqa: E402
from sorter_eval import cost  # noqa: E402
from sorter_eval import errors  # noqa: E402
from sorter_eval import plots  # noqa: E402
from sorter_eval import scoring  # noqa: E402
from sorter_eval import study_table  # noqa: E402
from sorter_eval import window  # noqa: E402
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


# The base case's bar: 16 valves of 11.25 mm from y = -0.09 m.
BASE_BAR = errors.NozzleBar(y_min=-0.09, pitch=0.01125, valves=16)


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

    def test_binomial_intervals(self):
        # Wilson score intervals worked out by hand: 0 of n reaches up to z^2 / (n + z^2), 5 of 10
        # spans 0.2366 .. 0.7634 (the textbook value), n of n reaches down to n / (n + z^2).
        z2 = 1.959964 ** 2
        low, high = scoring.wilson_interval(0, 10)
        self.assertEqual(low, 0.0)
        self.assertAlmostEqual(high, 100 * z2 / (10 + z2), places=6)
        low, high = scoring.wilson_interval(5, 10)
        self.assertAlmostEqual(low, 23.66, places=2)
        self.assertAlmostEqual(high, 76.34, places=2)
        low, high = scoring.wilson_interval(13, 13)
        self.assertAlmostEqual(low, 100 * 13 / (13 + z2), places=6)
        self.assertEqual(high, 100.0)
        text = scoring.separation_verdicts({"a": (12, 13, 0, 40), "b": (1, 13, 0, 40), "c": (9, 13, 2, 40)})
        self.assertIn("| a | 92.3 (12 of 13) |", text)
        self.assertIn("- a and b: told apart", text)
        self.assertIn("- a and c: not told apart", text)

    def test_unknown_compartment_is_an_error(self):
        bad = write(self.tmp.name, "s.csv", SEPARATION.replace("5,0,2.7e-5,accept,0", "5,0,2.7e-5,bin,0"))
        with self.assertRaisesRegex(InputError, r"s\.csv:6: expected compartment accept, reject, lost or machine, found 'bin'"):
            scoring.sorting_quality(bad)

    def test_record_that_ended_early_reads_up_to_its_marker(self):
        # The last line of a fix's record when the run stopped on an error (fix_sorter_crossings.md).
        marker = "# ended early: the run stopped on an error at step 3900 (t = 0.039 s)\n"
        ended = write(self.tmp.name, "ended.csv", CROSSINGS + marker)
        self.assertEqual(scoring.first_crossings(ended, 0.0), scoring.first_crossings(self.crossings, 0.0))
        bad = write(self.tmp.name, "bad.csv", CROSSINGS.replace("3,1,1,0", marker + "3,1,1,0,soon"))
        with self.assertRaisesRegex(InputError, r"bad\.csv:7: expected 14 fields like the header, found 15"):
            scoring.first_crossings(bad, 0.0)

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
        for name in ("deviations.csv", "accuracy.md", "deviations.png", "deviations.svg"):
            self.assertTrue(os.path.getsize(os.path.join(out, name)) > 0, name)
        run = subprocess.run([sys.executable, os.path.join(TOP, "scripts", "evaluate"), "sorting",
                              os.path.join(self.tmp.name, "missing.csv")], capture_output=True, text=True)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("missing.csv: cannot open", run.stderr)


# A run's records for `evaluate errors`: five bodies, one for each class (see the test).
ERROR_CROSSINGS = """id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz
1,1,2,1,x,0,+1,1.0,0,0.0,0.006,1.0,0.0,0.0
2,1,1,0,x,0,+1,2.0,0,-0.02,0.006,1.5,0.0,0.0
3,1,1,0,x,0,+1,3.0,0,0.05,0.006,1.0,0.0,0.0
4,1,2,1,x,0,+1,4.0,0,0.0,0.006,1.0,0.0,0.0
"""
ERROR_SEPARATION = """id,color,compartment
1,1,accept
2,0,accept
3,0,reject
4,1,reject
5,1,accept
6,0,lost
"""
ERROR_COMMANDS = """frame,nozzle,t_open,t_close
10,8,1.073,1.078
20,7,2.056,2.060
30,12,3.080,3.085
"""
ERROR_GEOMETRY = """variable geo_bar_x equal 0.075
variable geo_jet_dir_x equal 0.608063
variable geo_jet_dir_z equal 0.793889
variable geo_outlet_x equal 0.0628387
variable geo_outlet_z equal -0.0423407
"""


class WronglySorted(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run = self.tmp.name
        write(self.run, "crossings.csv", ERROR_CROSSINGS)
        write(self.run, "separation.csv", ERROR_SEPARATION)
        write(self.run, "tracker-commands.csv", ERROR_COMMANDS)
        os.makedirs(os.path.join(self.run, "geometry"))
        write(os.path.join(self.run, "geometry"), "geometry.liggghts", ERROR_GEOMETRY)
        self.jet = errors.jet_axis_from_geometry(os.path.join(self.run, "geometry", "geometry.liggghts"))

    def tearDown(self):
        self.tmp.cleanup()

    def test_ballistic_crossing_of_a_horizontal_axis_is_free_fall(self):
        # from 4.9 mm above a horizontal axis, at rest vertically: t = sqrt(2 h / g)
        axis = errors.JetAxis(0.0, 0.0, 1.0, 0.0)
        self.assertAlmostEqual(axis.ballistic_crossing(0.0, 0.0049, 1.0, 0.0), (2 * 0.0049 / 9.81) ** 0.5, places=12)
        # a vertical axis 75 mm ahead is met after 75 mm of flight whatever the fall
        self.assertAlmostEqual(errors.JetAxis(0.075, 0.0, 0.0, 1.0).ballistic_crossing(0.0, 0.0, 1.5, 0.3), 0.05)
        # a falling path never reaches a horizontal axis 1 m above it
        self.assertIsNone(errors.JetAxis(0.0, 1.0, 1.0, 0.0).ballistic_crossing(0.0, 0.0, 1.0, 0.0))

    def test_ballistic_crossing_against_bisection(self):
        x0, z0, vx, vz = 0.0, 0.006, 1.0, 0.2
        t = self.jet.ballistic_crossing(x0, z0, vx, vz)
        side = lambda s: ((x0 + vx * s - self.jet.outlet_x) * self.jet.dir_z  # noqa: E731
                          - (z0 + vz * s - 0.5 * 9.81 * s * s - self.jet.outlet_z) * self.jet.dir_x)
        low, high = 0.0, 0.2
        self.assertLess(side(low) * side(high), 0.0)
        for _ in range(60):
            mid = 0.5 * (low + high)
            low, high = (mid, high) if side(low) * side(mid) > 0.0 else (low, mid)
        self.assertAlmostEqual(t, low, places=12)

    def test_valves_and_openings(self):
        bar = BASE_BAR
        self.assertEqual([bar.valve(y) for y in (-0.09, -0.09 + 3.5 * 0.01125, 0.0, 0.2, -1.0)], [0, 3, 8, 15, 0])
        intervals = [(1.0, 1.005), (2.0, 2.005)]
        self.assertEqual(errors.offset_to_opening(intervals, 1.002), 0.0)
        self.assertAlmostEqual(errors.offset_to_opening(intervals, 1.01), -0.005)
        self.assertAlmostEqual(errors.offset_to_opening(intervals, 1.99), 0.01)
        self.assertIsNone(errors.offset_to_opening([], 1.0))

    def test_each_body_in_its_class(self):
        openings = errors.valve_openings(os.path.join(self.run, "tracker-commands.csv"))
        found = {d.id: d for d in errors.diagnose(os.path.join(self.run, "separation.csv"),
                                                  os.path.join(self.run, "crossings.csv"), openings, self.jet,
                                                  BASE_BAR)}
        self.assertEqual(sorted(found), [1, 2, 3, 4, 5])  # 6 was lost, not caught
        # body 1 meets the jets' plane at t = 1 + s, s = (-b + sqrt(b^2 - 4ac)) / 2a after the belt end,
        # a = 9.81 / 2 * 0.608063, b = 0.793889, c = -0.0628387 * 0.793889 - 0.0483407 * 0.608063:
        # s = 0.077374 s; y = 0: valve floor(0.09 / 0.01125) = 8, open 1.073 .. 1.078
        self.assertAlmostEqual(self.jet.ballistic_crossing(0.0, 0.006, 1.0, 0.0), 0.077374, places=5)
        self.assertEqual((found[1].valve, found[1].cls, found[1].offset_ms), (8, errors.OWN_OPEN, 0.0))
        self.assertTrue(found[1].wrong)
        # its path at the bar: z = 0.006 - 9.81 / 2 * 0.075^2 = -0.021590625; the jet axis there:
        # -0.0423407 + (0.075 - 0.0628387) * 0.793889 / 0.608063 = -0.0264629
        self.assertAlmostEqual(found[1].aim_offset_mm, (-0.021590625 + 0.0264629) * 1e3, places=3)
        # where it meets the plane: x = 0.077374, z = 0.006 - 4.905 s^2 = -0.0233647, from the
        # outlets along the jets (0.077374 - 0.0628387) 0.608063 + (-0.0233647 + 0.0423407) 0.793889
        # = 23.90 mm; y = 0 is valve 8's border: it met the jets beside its band
        self.assertAlmostEqual(found[1].along_jet_mm, 23.90, places=1)
        self.assertEqual((found[1].border_mm, found[1].met), (0.0, errors.BESIDE_BAND))
        # body 2: vx = 1.5, s = 0.058117: t = 2.058, y = -0.02 -> valve 6 (6.22), only valve 7 open
        # then (2.056 .. 2.060; at the bar-plane time 2.05 it was not: the jets' plane decides)
        self.assertEqual((found[2].valve, found[2].cls, found[2].met), (6, errors.NEIGHBOUR_OPEN, ""))
        self.assertFalse(found[2].wrong)
        # body 3: t = 3.077374, y = 0.05 -> valve 12 (12.44), which opens 2.627 ms later
        self.assertEqual((found[3].valve, found[3].cls), (12, errors.OWN_NEAR))
        self.assertAlmostEqual(found[3].offset_ms, 2.627, places=3)
        # body 4: valve 8 closed at 1.078, 2999.373 ms before its crossing at 4.077373; body 5 has no
        # belt-end crossing
        self.assertEqual(found[4].cls, errors.NONE_NEAR)
        self.assertAlmostEqual(found[4].offset_ms, -2999.373, places=3)
        self.assertEqual(found[5].cls, errors.NO_CROSSING)
        # a body at y = 0.095 (5 mm beyond the bar's end) is valve 15's, met beyond the bar
        off = write(self.run, "off.csv", ERROR_CROSSINGS.replace("4,1,2,1,x,0,+1,4.0,0,0.0,", "4,1,2,1,x,0,+1,4.0,0,0.095,"))
        late = errors.valve_openings(write(self.run, "late.csv", ERROR_COMMANDS + "40,15,4.07,4.08\n"))
        beyond = {d.id: d for d in errors.diagnose(os.path.join(self.run, "separation.csv"), off, late, self.jet,
                                                   BASE_BAR)}[4]
        self.assertEqual((beyond.valve, beyond.cls, beyond.met), (15, errors.OWN_OPEN, errors.OFF_BAR))
        self.assertAlmostEqual(beyond.border_mm, -5.0, places=6)
        text = errors.report(list(found.values()), "tracker-commands.csv", 0.01)
        self.assertIn("| own valve open at the jets | 0 | 1 | 0 | 0 |", text)
        self.assertIn("| own valve open within the margin, not at the jets | 0 | 0 | 1 | 0 |", text)
        self.assertIn("| red, missed | 1 | 0 | 0 | 1 | 0 | 23.9 |", text)
        self.assertIn("| all | 1 | 2 | 1 | 1 |", text)

    def test_bad_records(self):
        bad = write(self.run, "tracker-commands.csv", ERROR_COMMANDS.replace("2.056,2.060", "2.060,2.056"))
        with self.assertRaisesRegex(InputError, r"tracker-commands\.csv:3: expected t_close >= t_open"):
            errors.valve_openings(bad)
        geometry = write(self.run, "g.liggghts", "variable geo_bar_x equal 0.075\n")
        with self.assertRaisesRegex(InputError, r"g\.liggghts: expected the jet's variables geo_outlet_x"):
            errors.jet_axis_from_geometry(geometry)
        separation = write(self.run, "s.csv", ERROR_SEPARATION.replace("3,0,reject", "3,blue,reject"))
        with self.assertRaisesRegex(InputError, r"s\.csv:4: expected whole numbers in id and color, found '3', 'blue'"):
            errors.diagnose(separation, os.path.join(self.run, "crossings.csv"), {}, self.jet, BASE_BAR)
        empty = os.path.join(self.run, "ground-truth")
        os.makedirs(empty)
        with self.assertRaisesRegex(InputError, r"ground-truth: expected a valve record"):
            errors.run_files(empty)

    def test_command_line(self):
        run = subprocess.run([sys.executable, os.path.join(TOP, "scripts", "evaluate"), "errors", self.run],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("| all | 1 | 2 | 1 | 1 |", run.stdout)
        with open(os.path.join(self.run, "errors.csv")) as f:
            rows = f.read().splitlines()
        self.assertEqual(rows[0], "id,color,compartment,valve,class,offset_ms,aim_offset_mm,along_jet_mm,border_mm,met")
        parsed = list(csv.reader(rows))
        self.assertTrue(all(len(row) == 10 for row in parsed), parsed)
        self.assertEqual(parsed[3][:6], ["3", "blue", "reject", "12", "own_near", "2.6268"])
        self.assertEqual(parsed[4][:6], ["4", "red", "reject", "8", "none_near", "-2999.3732"])
        self.assertEqual(parsed[5][4:7], ["no_crossing", "", ""])


# Camera truth for `evaluate window`: body 1 at constant velocity in four frames, body 2 whose
# velocity jumps between its second and third frame, body 3 seen once, body 4 seen in frames
# 2 and 4 (not consecutive: no step). x values lie inside the 10 mm bands, away from edges.
WINDOW_TRUTH = """frame,row,id,x,y,vx,vy
0,0,1,-0.035,0,1.0,0
0,1,3,-0.035,0.02,0.5,-0.2
1,0,1,-0.033,0,1.0,0
2,0,1,-0.025,0,1.0,0
2,1,4,-0.025,0.04,0.9,0
3,0,1,-0.023,0,1.0,0
4,0,4,-0.015,0.04,0.7,0
5,0,2,-0.015,-0.02,0.8,0.1
6,0,2,-0.013,-0.02,0.8,0.1
7,0,2,-0.005,-0.03,1.0,-0.1
"""


class ValvesFromGeometry(unittest.TestCase):
    def test_the_geometry_names_the_valves_and_an_older_one_gets_the_base_bar(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = write(tmp, "geometry.liggghts", "variable geo_valves equal 8\nvariable geo_valve_y0 equal -0.05\n"
                                                   "variable geo_valve_pitch equal 0.0125\n")
            bar = errors.nozzle_bar_from_geometry(path)
            # y = 0 is 0.05 m from the first border: valve floor(0.05 / 0.0125) = 4; beyond the ends, 0 and 7.
            self.assertEqual((bar.valves, bar.valve(0.0), bar.valve(-1.0), bar.valve(1.0)), (8, 4, 0, 7))
            older = errors.nozzle_bar_from_geometry(write(tmp, "old.liggghts", "variable geo_bar_x equal 0.075\n"))
            self.assertEqual(older, BASE_BAR)


class WindowMotion(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.truth = write(self.tmp.name, "truth.csv", WINDOW_TRUTH)

    def tearDown(self):
        self.tmp.cleanup()

    def test_bands_and_changes_against_hand_values(self):
        m = window.window_motion(self.truth, 0.01)
        # Band by band: the detections' vx (population sd) and |vy|, worked out by hand.
        expected = [(-0.04, 3, (1 + 1 + 0.5) / 3, (1 / 18) ** 0.5, 0.2 / 3),
                    (-0.03, 3, (1 + 1 + 0.9) / 3, (0.02 / 9) ** 0.5, 0.0),
                    (-0.02, 3, (0.8 + 0.8 + 0.7) / 3, (0.02 / 9) ** 0.5, 0.2 / 3),
                    (-0.01, 1, 1.0, 0.0, 0.1)]
        self.assertEqual(len(m.bands), len(expected))
        for band, (x_low, n, vx, sd, vy) in zip(m.bands, expected):
            self.assertAlmostEqual(band.x_low, x_low, places=12)
            self.assertEqual(band.detections, n)
            self.assertAlmostEqual(band.mean_vx, vx, places=12)
            self.assertAlmostEqual(band.sd_vx, sd, places=12)
            self.assertAlmostEqual(band.mean_abs_vy, vy, places=12)
        self.assertEqual(m.bodies, 3)                       # body 3 was seen once
        self.assertEqual(sorted(m.dvx.round(12)), [-0.2, 0.0, 0.2])
        self.assertEqual(sorted(m.dvy.round(12)), [-0.2, 0.0, 0.0])
        self.assertEqual((m.changed_steps, m.steps), (1, 5))

    def test_detections_since_the_last_change_by_hand(self):
        # Body 1 never changes (3 detections after its first), body 2 changes at its last, body 4
        # changes between its two (non-consecutive) detections; body 3 was seen once.
        self.assertEqual(sorted(window.window_motion(self.truth, 0.01).settled), [0, 0, 3])

    def write_frames(self, times):
        frames = os.path.join(self.tmp.name, "frames")
        os.makedirs(frames, exist_ok=True)
        for k, t in enumerate(times):
            write(frames, f"frame_{k:08d}.txt", f"frame {k}\ntime {t!r}\ncount 0\n")
        return frames

    def test_told_jumps_with_exact_centres_predicts_exactly_after_a_jump(self):
        # One body at 1.0 m/s whose velocity jumps to 1.2 m/s at t = 0.0125 s (inside the step
        # from frame 2 to 3); positions and the crossing of x = 0.075 m worked out by hand.
        dt, jump_at = 0.005, 0.0125

        def x_at(t):
            return -0.05 + (t if t < jump_at else jump_at + 1.2 * (t - jump_at))
        times = [k * dt for k in range(7)]
        rows = "".join(f"{k},0,7,{x_at(t)!r},0,{1.0 if t < jump_at else 1.2},0\n" for k, t in enumerate(times))
        truth = write(self.tmp.name, "jump.csv", "frame,row,id,x,y,vx,vy\n" + rows)
        t_bar = jump_at + (0.075 - x_at(jump_at)) / 1.2
        at_plane = {7: scoring.Crossing(t_bar, 0.0, 1.2, 0.0, 1, 0.0, 0.0)}
        ids, deviation = window.told_jumps_deviations(truth, self.frame_times(times), at_plane, 0.075, 0.0)
        self.assertEqual(ids, [7])
        self.assertLess(abs(deviation[0]), 1e-6)  # ms

    def frame_times(self, times):
        return window.frame_times(self.write_frames(times))

    def test_told_jumps_without_a_jump_is_the_least_squares_line(self):
        # Started diffuse with no process noise, the filter is the least-squares fit of a line
        # to all the noisy centres (numpy's polyfit, independent): both predict the same time.
        times = [0.1 + k * 0.005 for k in range(12)]
        truth = write(self.tmp.name, "steady.csv", "frame,row,id,x,y,vx,vy\n" +
                      "".join(f"{k},0,3,{-0.08 + 1.1 * (t - 0.1)!r},0,1.1,0\n" for k, t in enumerate(times)))
        at_plane = {3: scoring.Crossing(0.2, 0.0, 1.1, 0.0, 0, 0.0, 0.0)}
        noise = 0.0003
        ids, deviation = window.told_jumps_deviations(truth, self.frame_times(times), at_plane, 0.075, noise, seed=5)
        rng = np.random.default_rng(5)
        measured = np.array([-0.08 + 1.1 * (t - 0.1) for t in times]) + rng.normal(0.0, noise, len(times))
        slope, at_last = np.polyfit(np.array(times) - times[-1], measured, 1)
        expected = (0.2 - (times[-1] + (0.075 - at_last) / slope)) * 1e3
        self.assertEqual(ids, [3])
        self.assertAlmostEqual(deviation[0], expected, delta=1e-6 * abs(expected) + 1e-9)

    def test_frame_times_bad_input(self):
        frames = self.write_frames([0.0])
        write(frames, "frame_00000001.txt", "frame 1\nwhen 0.005\n")
        with self.assertRaisesRegex(InputError, r"frame_00000001.txt:1: expected 'frame N' and 'time T'"):
            window.frame_times(frames)
        with self.assertRaisesRegex(InputError, "cannot list the frames"):
            window.frame_times(os.path.join(self.tmp.name, "nowhere"))

    def test_bad_input(self):
        bad = write(self.tmp.name, "bad.csv", WINDOW_TRUTH.replace("0.7,0", "fast,0"))
        with self.assertRaisesRegex(InputError, r"bad.csv:8: expected a number in column vx, found 'fast'"):
            window.window_motion(bad)
        empty = write(self.tmp.name, "empty.csv", "frame,row,id,x,y,vx,vy\n")
        with self.assertRaisesRegex(InputError, "no detections"):
            window.window_motion(empty)
        with self.assertRaisesRegex(InputError, "band width must be positive"):
            window.window_motion(self.truth, 0.0)

    def test_command_line(self):
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "window", self.truth, "--out", self.tmp.name],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.tmp.name, "window.md")) as f:
            text = f.read()
        self.assertIn("| -0.040 | 3 | 0.8333 | 0.2357 | 0.0667 |", text)
        self.assertIn("Velocity changed between consecutive frames in 1 of 5 steps (20.0 %).", text)
        missing = os.path.join(self.tmp.name, "none.csv")
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "window", missing], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("none.csv: cannot open", r.stderr)


class SortingFigureTitle(unittest.TestCase):
    """What a bar of the sorting figures stands for, said with the seeds behind the bars."""
    def test_the_title_gives_the_range_of_seeds_when_levels_differ(self):
        three, two = [object()] * 3, [object()] * 2
        levels = [("200 Hz", {"tracking": three, "line scan": three}), ("300 Hz", {"tracking": two})]
        self.assertEqual(plots.bars_title("T", levels, ["tracking", "line scan"]),
                         "T (bars: mean over 2 to 3 seeds, error bars: sd, dots: seeds)")
        self.assertEqual(plots.bars_title("T", levels[:1], ["tracking"]),
                         "T (bars: mean over 3 seeds, error bars: sd, dots: seeds)")
        self.assertEqual(plots.bars_title("T", [("a", {"tracking": [object()]})], ["tracking"]),
                         "T (one seed: each bar is one run)")


class StudyTable(unittest.TestCase):
    """`evaluate table` on a results folder laid out as run-study leaves it: a flight stage of
    tracking (its replay's options from an @FILE), a failed line-scan run, the seed's ground
    truth and its fork; values worked out by hand."""
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.results = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def run_folder(self, name, record, files=None):
        folder = os.path.join(self.results, name, "1")
        os.makedirs(os.path.join(folder, "accuracy"), exist_ok=True)
        with open(os.path.join(folder, "run.json"), "w") as f:
            json.dump(record, f)
        for file_name, text in (files or {}).items():
            write(folder, file_name, text)
        return folder

    def test_rows_against_hand_values(self):
        fork = self.run_folder("base-fork", dict(status="finished", cpu_time_s=40.0))
        deviations = "model,id,time_ms,y_mm\n" + "".join(f"tracking,{i},{i}.0,{10 * i}.0\nline scan,{i},{2 * i}.0,0.5\n"
                                                         for i in range(1, 6))
        truth = self.run_folder("base", dict(status="finished", cpu_time_s=100.0,
                                             variables=dict(fork="read", fork_file=os.path.join(fork, "fork.restart"))),
                                {"accuracy/deviations.csv": deviations})
        args = write(self.results, "tracker.args", "# the jets' plane\n--bar-x 0.075  # at the bar\n--aim-z -0.02\n")
        replay = (f"/opt/sorter-tracker replay {truth}/frames @{args} --duration 0.005 --neighbor-radius 0 "
                  f"--predictions {self.results}/p.csv --commands {self.results}/c.csv")
        self.run_folder("base-tracking", dict(status="finished", cpu_time_s=10.0, belt_stage=truth,
                                              tracker=dict(command=replay, cpu_time_s=0.5)),
                        {"separation.csv": SEPARATION})
        self.run_folder("base-linescan", dict(status="failed", cpu_time_s=3.0))
        out = os.path.join(self.results, "docs", "table2.csv")
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "table", self.results, "--cases", "base",
                            "--seeds", "1", "--out", out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 runs, 1 finished, 1 missing scores", r.stdout)
        with open(out) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(list(rows[0])[:10], ["case", "model", "seed", "red_total", "red_ejected_pct", "blue_total",
                                              "blue_ejected_pct", "time_iqr_ms", "y_iqr_mm", "cpu_s"])
        tracking, linescan = rows
        # SEPARATION: red 1 reject, 2 accept (7 lost: not caught); blue 3 reject, 4 and 5 accept.
        # Deviations 1..5 ms and 10..50 mm: quartiles 2 and 4 ms, 20 and 40 mm. CPU: the flight
        # 10 s and its replay 0.5 s; shared: the ground truth 100 s and its fork 40 s.
        self.assertEqual({k: tracking[k] for k in ("case", "model", "seed", "red_total", "red_ejected_pct",
                                                   "blue_total", "blue_ejected_pct", "time_iqr_ms", "y_iqr_mm",
                                                   "cpu_s", "shared_cpu_s", "stage", "status")},
                         dict(case="base", model="tracking", seed="1", red_total="2", red_ejected_pct="50.00",
                              blue_total="3", blue_ejected_pct="33.33", time_iqr_ms="2.0000", y_iqr_mm="20.0000",
                              cpu_s="10.5", shared_cpu_s="140.0", stage="staged", status="finished"))
        self.assertEqual(tracking["tracker"], "replay --bar-x 0.075 --aim-z -0.02 --duration 0.005 --neighbor-radius 0")
        # The failed run is listed, without scores; its prediction spread is the ground truth's.
        self.assertEqual((linescan["status"], linescan["red_ejected_pct"], linescan["cpu_s"], linescan["time_iqr_ms"]),
                         ("failed", "", "", "4.0000"))

    def test_a_resumed_ground_truth_shares_every_part_and_the_fork_its_first_part_read(self):
        fork = self.run_folder("base-fork", dict(status="finished", cpu_time_s=40.0,
                                                 parts=[dict(status="interrupted", cpu_time_s=5.0)]))
        fork_file = os.path.join(fork, "fork.restart")
        resumed = dict(fork="resume", fork_file="checkpoint.0.restart")
        truth = self.run_folder("base", dict(status="finished", cpu_time_s=100.0, variables=resumed,
                                             parts=[dict(status="interrupted", cpu_time_s=30.0, fork="read",
                                                         fork_file=fork_file, log="log.liggghts.1")]))
        flight = dict(status="finished", cpu_time_s=10.0, belt_stage=truth)
        # 100 + 30 (the ground truth's two parts) + 40 + 5 (the fork's two parts), worked out by hand.
        self.assertEqual(study_table.shared_cpu(flight, None), 175.0)
        # A record of before parts kept their start: the first part's log names the fork.
        self.run_folder("base", dict(status="finished", cpu_time_s=100.0, variables=resumed,
                                     parts=[dict(status="interrupted", cpu_time_s=30.0, log="log.liggghts.1")]),
                        {"log.liggghts.1": f"in.sorter: phase 3\nin.sorter: continuing from the fork {fork_file} at t = 2.5 s\n"})
        self.assertEqual(study_table.shared_cpu(flight, None), 175.0)
        # A part killed before it could record its CPU time: the shared cost is unknown, not a lower bound.
        self.run_folder("base", dict(status="finished", cpu_time_s=100.0, variables=resumed,
                                     parts=[dict(status="killed", cpu_time_s=None, fork="read", fork_file=fork_file)]))
        self.assertIsNone(study_table.shared_cpu(flight, None))
        # A run from the start shares nothing; a live run from the fork shares the fork.
        self.assertEqual(study_table.shared_cpu(dict(status="finished", cpu_time_s=10.0, variables={}), None), 0)
        self.assertEqual(study_table.shared_cpu(dict(status="finished", cpu_time_s=10.0,
                                                     variables=dict(fork="read", fork_file=fork_file)), None), 45.0)

    def test_a_tracking_flight_stage_is_scored_on_its_own_replay(self):
        # The ground truth's crossings of the jets' plane (bar x = 0.075) for bodies 1 and 2,
        # its camera truth and the flight stage's own tracker predictions (TRUTH, TRACKS):
        # track 7 is body 1 (t 1.080 - 1.077 = 3 ms, y 18.5 - 18.0 = 0.5 mm), track 8 body 2
        # (-1 ms, 0.1 mm), track 9 nobody. Quartiles of two values: 0 and 2 ms, 0.2 and 0.4 mm.
        jets = ("id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz\n"
                "1,1,2,1,jets,0.075,+1,1.08,0.075,0.0185,-0.02,0.9,0.1,-0.5\n"
                "2,1,1,0,jets,0.075,+1,2.06,0.075,-0.0199,-0.02,1.4,0,-0.5\n")
        truth = self.run_folder("base", dict(status="finished", cpu_time_s=100.0),
                                {"crossings.csv": jets, "truth.csv": TRUTH,
                                 "accuracy/deviations.csv": "model,id,time_ms,y_mm\ntracking,1,9.0,9.0\n"})
        self.run_folder("base-tracking", dict(status="finished", cpu_time_s=10.0, belt_stage=truth),
                        {"separation.csv": SEPARATION, "tracker-predictions.csv": TRACKS})
        rows = study_table.study_rows(self.results, ["base"], ["tracking"], [1])
        self.assertEqual(len(rows), 1)
        self.assertAlmostEqual(rows[0]["time_iqr_ms"], 2.0, places=9)
        self.assertAlmostEqual(rows[0]["y_iqr_mm"], 0.2, places=9)


class StudyTableFile(unittest.TestCase):
    """The committed table read back, merged with a study run in parts, and the paper's sorting
    figures drawn from it alone."""
    ROW = dict(red_total=100, blue_total=400, time_iqr_ms=1.5, y_iqr_mm=0.5, cpu_s=90.0, shared_cpu_s=7000.0,
               stage="staged", status="finished", tracker="")

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.table = os.path.join(self.tmp.name, "table2.csv")

    def tearDown(self):
        self.tmp.cleanup()

    def row(self, case, model, seed, red_pct, blue_pct=5.0, **changes):
        return dict(self.ROW, case=case, model=model, seed=seed, red_ejected_pct=red_pct, blue_ejected_pct=blue_pct,
                    **changes)

    def test_rows_read_back_as_written(self):
        rows = [self.row("base", "tracking", 1, 70.57), dict(case="base", model="linescan", seed=1, status="failed",
                                                              time_iqr_ms=4.0, stage="staged", tracker="")]
        study_table.write_table(rows, self.table)
        self.assertEqual(study_table.read_rows(self.table), rows)

    def test_a_bad_cell_is_named_by_file_and_line(self):
        study_table.write_table([self.row("base", "tracking", 1, 70.0), self.row("base", "tracking", 2, 71.0)],
                                self.table)
        with open(self.table) as f:
            text = f.read().replace("base,tracking,2,100,", "base,tracking,2,many,")
        write(self.tmp.name, "table2.csv", text)
        with self.assertRaises(InputError) as e:
            study_table.read_rows(self.table)
        self.assertIn("table2.csv:3: expected a whole number or nothing in column red_total, found 'many'",
                      str(e.exception))
        write(self.tmp.name, "table2.csv", text.replace("many", "100").replace("tracking,2", "kalman,2"))
        with self.assertRaises(InputError) as e:
            study_table.read_rows(self.table)
        self.assertIn("table2.csv:3: expected model tracking, linescan, idealcv, found 'kalman'", str(e.exception))

    def test_merge_replaces_the_same_run_and_keeps_the_others_in_the_catalogues_order(self):
        kept = [self.row("maize", "tracking", 1, 90.0), self.row("base", "tracking", 1, 60.0),
                self.row("base", "idealcv", 1, 92.0)]
        new = [self.row("base", "tracking", 1, 70.0), self.row("base", "tracking", 2, 72.0)]
        merged = study_table.merged_rows(kept, new)
        self.assertEqual([(r["case"], r["model"], r["seed"], r["red_ejected_pct"]) for r in merged],
                         [("base", "tracking", 1, 70.0), ("base", "tracking", 2, 72.0), ("base", "idealcv", 1, 92.0),
                          ("maize", "tracking", 1, 90.0)])

    def test_status_tables_by_hand(self):
        rows = [self.row("base", "tracking", 1, 60.0, 4.0), self.row("base", "tracking", 2, 70.0, 6.0),
                self.row("base", "linescan", 1, 40.0), self.row("base", "linescan", 2, 0.0, status="failed")]
        table = study_table.status_table(rows)
        # sd of 60 and 70 over n - 1: sqrt(50) = 7.07; the failed seed is missing, not a zero.
        self.assertEqual(table[2], "| base | 1, 2 | 65.0 ± 7.1 | 40.0 | - | 5.0 |")
        self.assertEqual(table[3], "| belt-0.45 | - | not run yet | | | |")
        self.assertEqual(len(table), 2 + 11)
        self.assertEqual(study_table.seed_table(rows)[2:],
                         ["| base | tracking | 1, 2 | 60.0, 70.0 (65.0 ± 7.1) | 4.0, 6.0 |",
                          "| base | line scan | 1 | 40.0 (40.0) | 5.0 |"])

    def test_command_line_merge_and_figures(self):
        study_table.write_table([self.row("valve-10ms", "tracking", 1, 60.0, 9.0),
                                 self.row("valve-10ms", "tracking", 2, 0.0, status="failed")], self.table)
        results = os.path.join(self.tmp.name, "results")  # a results folder with base's tracking seed 1
        folder = os.path.join(results, "base-tracking", "1")
        os.makedirs(folder)
        write(folder, "separation.csv", SEPARATION)
        with open(os.path.join(folder, "run.json"), "w") as f:
            json.dump(dict(status="finished", cpu_time_s=10.0), f)
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "table", results, "--cases", "base", "--seeds",
                            "1", "--out", self.table, "--merge"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 runs, 1 finished, 0 missing scores; with the 2 rows it held, 3", r.stdout)
        rows = study_table.read_rows(self.table)
        self.assertEqual([(r["case"], r["seed"]) for r in rows], [("base", 1), ("valve-10ms", 1), ("valve-10ms", 2)])
        # The failed seed is left out of the figure: valve-10ms is one run of 60 % red and 9 % blue.
        runs = study_table.sorting_runs(rows)
        self.assertEqual(runs("valve-10ms"), {"tracking": [study_table.RowShares(60.0, 9.0)]})
        # SEPARATION: red 1 of 2 and blue 1 of 3 ejected, as the table writes them (2 decimals).
        self.assertEqual(runs("base"), {"tracking": [study_table.RowShares(50.0, 33.33)]})
        self.assertEqual(runs("maize"), {})
        out = os.path.join(self.tmp.name, "figures")
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "figures", self.table, "--out", out,
                            "--prefix", "full-"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("full-sorting-valve_duration.png (and .svg): 5 ms, 10 ms", r.stdout)
        with open(os.path.join(out, "full-sorting-valve_duration.svg")) as f:
            svg = f.read()
        self.assertIn("one seed: each bar is one run", svg)
        self.assertEqual(sorted(os.listdir(out)), ["full-sorting-valve_duration.png", "full-sorting-valve_duration.svg"])

CROSSING_HEADER = "id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz\n"


def belt_end_row(body, color, t, y):
    return f"{body},1,1,{color},x,0,+1,{t!r},0,{y!r},0.002,1.1,0,0\n"


class Compare(unittest.TestCase):
    """`evaluate compare` on a staged run (a flight stage whose ids map to its ground truth's through
    release.csv) and a whole run of the same seed: five bodies, red but body 2; the whole run
    crossed the belt end as the ground truth did for bodies 1, 2 and 5, body 3 later, body 4
    not at all."""
    colors = {1: 1, 2: 0, 3: 1, 4: 1, 5: 1}
    staged_compartments = {1: "reject", 2: "accept", 3: "reject", 4: "reject", 5: "reject"}
    whole_compartments = {1: "accept", 2: "reject", 3: "accept", 4: "accept", 5: "reject"}

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        top = self.tmp.name
        truth, flight, whole = (os.path.join(top, *p) for p in (("a", "base", "1"), ("a", "base-idealcv", "1"),
                                                                 ("b", "base-idealcv", "1")))
        for d in (truth, flight, whole):
            os.makedirs(d)
        times = {b: 3.0 + 0.1 * b for b in self.colors}
        write(truth, "crossings.csv", CROSSING_HEADER + "".join(belt_end_row(b, c, times[b], 0.01 * b)
                                                                for b, c in self.colors.items()))
        write(whole, "crossings.csv", CROSSING_HEADER + "".join(
            belt_end_row(b, c, times[b] + (1e-3 if b == 3 else 0.0), 0.01 * b) for b, c in self.colors.items() if b != 4)
            + "2,1,1,0,x,0,-1,3.9,0,0.02,0.002,-0.5,0,0\n")  # body 2 blown back over the belt end
        # The flight stage released the bodies in another order: its id 10 + k is the ground truth's 5 - k.
        write(flight, "release.csv", "id,source_id,step,t\n" + "".join(f"{10 + k},{5 - k},0,0\n" for k in range(5)))
        write(flight, "separation.csv", "id,color,compartment\n" + "".join(
            f"{10 + k},{self.colors[5 - k]},{self.staged_compartments[5 - k]}\n" for k in range(5)))
        write(whole, "separation.csv", "id,color,compartment\n" + "".join(
            f"{b},{c},{self.whole_compartments[b]}\n" for b, c in self.colors.items()))
        write(flight, "run.json", json.dumps(dict(status="finished", cpu_time_s=10.0, belt_stage=truth)))
        write(whole, "run.json", json.dumps(dict(status="finished", cpu_time_s=200.0)))
        self.results = [os.path.join(top, "a"), os.path.join(top, "b")]
        self.last_shared = times[5]

    def tearDown(self):
        self.tmp.cleanup()

    def test_counts_fisher_and_the_shared_belt_stage_by_hand(self):
        (c,) = compare.compare(self.results, "base", ["tracking", "idealcv"], [1, 2])
        self.assertEqual((c.model, c.seeds), ("idealcv", [1]))
        self.assertEqual(c.counts, ((4, 4, 0, 1), (1, 4, 1, 1)))
        # Red 4 of 4 against 1 of 4: the hypergeometric tables with row sums 4, 4 and column sums
        # 5, 3 have probabilities 5, 30, 30, 5 (in 70) for 1 .. 4 in the first cell; two-sided,
        # those as unlikely as the observed one (4): 10 / 70.
        self.assertAlmostEqual(c.p_red, 10.0 / 70.0, places=12)
        self.assertAlmostEqual(c.p_blue, 1.0, places=12)
        (s,) = c.per_seed
        # Bodies 1, 2 and 5 share the belt stage; only body 5 ended in the same compartment.
        self.assertEqual((s.seed, s.shared, s.same_compartment, s.cpu), (1, 3, 1, ((10.0, True), (200.0, True))))
        # Of the shared red bodies (1 and 5) only body 1 is ejected by one run alone, the staged:
        # one discordant pair, exact McNemar p = 1.
        self.assertEqual(s.red_only, (1, 0))
        self.assertAlmostEqual(c.p_paired, 1.0, places=12)
        self.assertAlmostEqual(s.last_shared, self.last_shared, places=12)

    def test_command_line(self):
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "compare", *self.results, "--labels", "staged",
                            "whole", "--out", self.tmp.name], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.tmp.name, "compare.md")) as f:
            text = f.read()
        self.assertIn("| idealcv | 1 | 4 of 4, 100.0 % (51.0 .. 100.0) | 1 of 4, 25.0 % (4.6 .. 69.9) | 0.14 |", text)
        self.assertIn("| 1.00 | 1 / 0 (1.00) |", text)
        # After the divergence the whole run has one body at the belt end (3; 4 never crossed it):
        # too few to compare distributions.
        self.assertIn("| idealcv | 1 | 3 | 1 | 3.500 | -, -, - | -, - | 0 / 1 | 10 / 200 = 0.050 |", text)

    def test_the_bodies_after_the_divergence_against_the_exact_two_sample_test(self):
        # Two whole runs of three bodies that share nothing (other belt-end times): the same
        # heights and vz, vx 1 m/s higher in the second. Kolmogorov-Smirnov, exact for 3 against 3:
        # identical samples p = 1; fully separated ones 2 of the C(6, 3) = 20 orderings, p = 0.1.
        results = [os.path.join(self.tmp.name, r) for r in ("c", "d")]
        for k, top in enumerate(results):
            run_dir = os.path.join(top, "base-linescan", "1")
            os.makedirs(run_dir)
            write(run_dir, "crossings.csv", CROSSING_HEADER + "".join(
                f"{b},1,1,1,x,0,+1,{3.0 + 0.1 * b + 0.01 * k!r},0,0.01,0.002,{1.0 + 0.1 * b + k!r},0,-0.1\n"
                for b in (1, 2, 3)))
            write(run_dir, "separation.csv", "id,color,compartment\n1,1,reject\n2,1,reject\n3,1,accept\n")
            write(run_dir, "run.json", json.dumps(dict(status="finished", cpu_time_s=1.0)))
        (c,) = compare.compare(results, "base", ["linescan"], [1])
        (s,) = c.per_seed
        self.assertEqual(s.shared, 0)
        z, vx, vz = s.after_divergence_p
        self.assertAlmostEqual(z, 1.0, places=12)
        self.assertAlmostEqual(vx, 0.1, places=12)
        self.assertAlmostEqual(vz, 1.0, places=12)
        self.assertAlmostEqual(s.after_divergence_dvx, 1.0, places=12)
        self.assertAlmostEqual(s.after_divergence_median_dvx, 1.0, places=12)

    def test_a_resumed_run_counts_its_parts_and_a_killed_part_makes_a_lower_bound(self):
        whole = os.path.join(self.results[1], "base-idealcv", "1", "run.json")
        write(os.path.dirname(whole), "run.json", json.dumps(dict(
            status="finished", cpu_time_s=200.0, parts=[dict(status="interrupted", cpu_time_s=50.0)])))
        self.assertEqual(compare.run_cpu(os.path.dirname(whole)), (250.0, True))
        write(os.path.dirname(whole), "run.json", json.dumps(dict(
            status="finished", cpu_time_s=200.0, parts=[dict(status="killed", cpu_time_s=None)])))
        self.assertEqual(compare.run_cpu(os.path.dirname(whole)), (200.0, False))
        text = compare.report(compare.compare(self.results, "base", ["idealcv"], [1]), self.results, ("a", "b"), "base")
        self.assertIn("| 0 / 1 | 10 / >= 200 |", text)  # no ratio of a lower bound

    def test_a_flight_stage_without_its_release_map_is_refused(self):
        os.remove(os.path.join(self.results[0], "base-idealcv", "1", "release.csv"))
        with self.assertRaisesRegex(InputError, "release.csv: cannot open"):
            compare.compare(self.results, "base", ["idealcv"], [1])


class Cost(unittest.TestCase):
    """`evaluate cost` on two settings of one case, one seed each: a fork, a ground truth with
    three bodies at the belt end and its deviations, an ideal-CV flight stage (SEPARATION);
    values by hand."""
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.folders = []
        for name, cpu, vx_offset, spread in (("fine", (300.0, 120.0, 12.0), 0.0, 1.0), ("coarse", (80.0, 30.0, 9.0), 1.0, 3.0)):
            top = os.path.join(self.tmp.name, name)
            fork, truth, flight = (os.path.join(top, p, "1") for p in ("base-fork", "base", "base-idealcv"))
            for d in (fork, truth, flight, os.path.join(truth, "accuracy")):
                os.makedirs(d, exist_ok=True)
            write(fork, "run.json", json.dumps(dict(status="finished", cpu_time_s=cpu[1])))
            write(truth, "run.json", json.dumps(dict(status="finished", cpu_time_s=cpu[0], variables=dict(
                fork="read", fork_file=os.path.join(fork, "fork.restart")))))
            write(truth, "crossings.csv", CROSSING_HEADER + "".join(
                f"{b},1,1,1,x,0,+1,{1.0 + b},0,0.01,0.002,{1.0 + 0.1 * b + vx_offset},0,{-0.1 * b}\n" for b in (1, 2, 3)))
            write(truth, "accuracy/deviations.csv", "model,id,time_ms,y_mm\n" + "".join(
                f"ideal CV,{i},{spread * i},0.5\n" for i in range(1, 6)))
            write(flight, "run.json", json.dumps(dict(status="finished", cpu_time_s=cpu[2], belt_stage=truth)))
            write(flight, "separation.csv", SEPARATION)
            self.folders.append(top)

    def tearDown(self):
        self.tmp.cleanup()

    def test_cost_and_error_of_each_setting_by_hand(self):
        fine, coarse = (cost.setting(f, "base", ["idealcv"], [1], label) for f, label in zip(self.folders, ("1x", "2x")))
        # Belt stage: ground truth + fork; flight stage its own CPU.
        self.assertEqual((fine.belt_cpu, coarse.belt_cpu), (420.0, 110.0))
        self.assertEqual((fine.flight_cpu, coarse.flight_cpu), ({"idealcv": 12.0}, {"idealcv": 9.0}))
        # Deviations i and 3 i ms (i = 1 .. 5): quartiles 2 and 4, 6 and 12.
        self.assertAlmostEqual(fine.time_iqr["idealcv"], 2.0, places=9)
        self.assertAlmostEqual(coarse.time_iqr["idealcv"], 6.0, places=9)
        # SEPARATION: red 1 of 2 ejected, blue 1 of 3.
        self.assertEqual(fine.sorting["idealcv"], (1, 2, 1, 3))
        # The same heights and vz, vx 1 m/s higher: KS p 1, 1 for those and 0.1 (2 of C(6, 3)) for vx.
        p = cost.ks_against(fine.belt_end, coarse.belt_end)
        self.assertEqual((p[0], p[2]), (1.0, 1.0))
        self.assertAlmostEqual(p[1], 0.1, places=12)

    def test_command_line(self):
        out = os.path.join(self.tmp.name, "out")
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "cost", *self.folders, "--case", "base",
                            "--models", "idealcv", "--seeds", "1", "--labels", "1x", "2x", "--out", out],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "cost.md")) as f:
            text = f.read()
        self.assertIn("| 2x | 1 | 110 | 9 | 3 | 2.2000 | 1.00, 0.10, 1.00 | 6.000 |", text)
        self.assertIn("| 1x | 1 of 2, 50.0 % (9.5 .. 90.5) | 1 of 3, 33.3 % (6.1 .. 79.2) |", text)
        self.assertTrue(os.path.exists(os.path.join(out, "cost.svg")))
        r = subprocess.run([os.path.join(TOP, "scripts", "evaluate"), "cost", *self.folders, "--labels", "only one"],
                           capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--labels: expected 2 labels", r.stderr)


if __name__ == "__main__":
    unittest.main()
