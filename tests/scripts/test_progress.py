# SPDX-License-Identifier: GPL-3.0-or-later
"""run-case's progress line, from a LIGGGHTS log fed as the run writes it; values by hand."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "scripts"))
from sorter_cases.progress import Progress, format_duration  # noqa: E402


class ProgressFromLog(unittest.TestCase):
    def test_phase_time_spheres_and_time_left(self):
        p = Progress(window_s=120.0)
        self.assertEqual(p.status(), "starting")
        p.feed("in.sorter: phase 3: sorting until t = 10 s or no particle is left\n"
               "    Step           Time    Atoms            rke            CPU \n"
               "  100000            1.0     1000            0.5             12 \n", now=0.0)
        self.assertIsNone(p.seconds_left())  # one sample: no rate yet
        p.feed("  110000            1.1      900            0.5             24 \n", now=60.0)
        p.feed("  120000            1.2      800            0.5             36 \n", now=120.0)
        # 200 spheres left in 120 s: 800 more take 480 s; the limit t = 10 s is 8.8 s of
        # simulated time at 0.2 s per 120 s, 5280 s: the spheres decide.
        self.assertAlmostEqual(p.seconds_left(), 480.0)
        self.assertEqual(p.status(), "phase 3: sorting, t = 1.200 s of at most 10, 800 spheres in the box, "
                                     "about 8 min left at the recent rate")

    def test_a_line_written_in_two_pieces_counts_once_complete(self):
        p = Progress()
        p.feed("in.flight: releasing until every body is released and gone, or t = 4.5 s\n  2000  0.02  1", now=0.0)
        self.assertEqual(p.samples, [])
        p.feed("5  0 0.5\n", now=1.0)
        self.assertEqual(p.samples, [(1.0, 0.02, 15)])
        self.assertEqual((p.phase, p.t_end), ("flight stage", 4.5))

    def test_rates_come_from_the_recent_window_only(self):
        p = Progress(window_s=100.0)
        p.feed("  1  0.0  1000  0 0\n", now=0.0)     # old, fast: dropped once out of the window
        p.feed("  2  1.0  100  0 0\n", now=500.0)
        p.feed("  3  1.1  90  0 0\n", now=550.0)
        p.feed("  4  1.2  80  0 0\n", now=600.0)
        sim_rate, leaving = p.rates()
        self.assertAlmostEqual(sim_rate, 0.2 / 100.0)
        self.assertAlmostEqual(leaving, 20 / 100.0)
        self.assertAlmostEqual(p.seconds_left(), 80 / 0.2)  # no time limit printed: the spheres alone

    def test_no_estimate_without_a_rate_that_ends_the_run(self):
        p = Progress()
        p.feed("  1  1.0  50  0 0\n", now=0.0)
        p.feed("  2  1.0  60  0 0\n", now=10.0)  # spheres arriving, time standing: nothing to extrapolate
        self.assertIsNone(p.seconds_left())

    def test_durations(self):
        self.assertEqual([format_duration(s) for s in (5, 89.4, 480, 5399, 9000)], ["5 s", "89 s", "8 min", "90 min", "2.5 h"])


if __name__ == "__main__":
    unittest.main()
