# SPDX-License-Identifier: GPL-3.0-or-later
"""scripts/sweep-tracker on a recording written here: bodies at constant velocity, whose crossing
of the bar plane is known in closed form, tracked by the real sorter-tracker."""
import csv
import os
import subprocess
import tempfile
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = os.path.join(TOP, "scripts", "sweep-tracker")
BUILD = os.environ.get("SORTER_TEST_BUILD_DIR", os.path.join(TOP, "build"))
TRACKER = os.path.join(BUILD, "bin", "sorter-tracker")

BAR_X = 0.075
RATE = 200.0
# (id, entry time at x = -0.1 m, y, vx): 12 bodies, one after the other, 16 frames each.
BODIES = [(k + 1, 0.05 * k, -0.06 + 0.01 * k, 1.0 + 0.01 * k) for k in range(12)]
SETTINGS = ("--bar-x 0.075 --aim-z -0.02 --jet-dir-x 0.6 --jet-dir-z 0.8\n"
            "--belt-end-x 0 --release-z 0 --nozzles 16 --y-min -0.09 --y-max 0.09 --belt-speed 1.05\n")


def write_run(directory):
    """frames/, truth.csv, crossings.csv (belt end and bar plane) and geometry/tracker.args."""
    frames = os.path.join(directory, "frames")
    os.makedirs(frames)
    os.makedirs(os.path.join(directory, "geometry"))
    with open(os.path.join(directory, "geometry", "tracker.args"), "w") as f:
        f.write(SETTINGS)
    truth = ["frame,row,id,x,y,vx,vy"]
    last_entry = max(t for _, t, _, _ in BODIES)
    for k in range(int((last_entry + 0.2) * RATE)):
        t = k / RATE
        rows = [(body, -0.1 + vx * (t - t0), y, vx) for body, t0, y, vx in BODIES if -0.1 <= -0.1 + vx * (t - t0) <= 0]
        lines = [f"frame {k}", f"time {t:.9f}", f"count {len(rows)}"]
        for row, (body, x, y, vx) in enumerate(rows):
            lines.append(f"{x:.7f} {y:.7f} {1 if body % 2 else 0}")
            truth.append(f"{k},{row},{body},{x:.7f},{y:.7f},{vx},0")
        with open(os.path.join(frames, f"frame_{k:08d}.txt"), "w") as f:
            f.write("\n".join(lines) + "\n")
    with open(os.path.join(frames, "end"), "w") as f:
        f.write("end\n")
    with open(os.path.join(directory, "truth.csv"), "w") as f:
        f.write("\n".join(truth) + "\n")
    crossings = ["id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz"]
    for body, t0, y, vx in BODIES:
        for plane in (0.0, BAR_X):
            t = t0 + (plane + 0.1) / vx  # no vertical motion on the vertical plane's side of things
            crossings.append(f"{body},1,1,{body % 2},x,{plane},+1,{t:.9f},{plane},{y},0,{vx},0,0")
    with open(os.path.join(directory, "crossings.csv"), "w") as f:
        f.write("\n".join(crossings) + "\n")


@unittest.skipUnless(os.access(TRACKER, os.X_OK), f"no sorter-tracker at {TRACKER}")
class SweepTracker(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run_dir = os.path.join(self.tmp.name, "run")
        write_run(self.run_dir)

    def tearDown(self):
        self.tmp.cleanup()

    def sweep(self, *options):
        out = os.path.join(self.tmp.name, "out")
        done = subprocess.run([SWEEP, self.run_dir, *options, "--out", out], capture_output=True, text=True,
                              env={**os.environ, "SORTER_TRACKER": TRACKER})
        return out, done

    def test_every_set_and_noise_is_scored_at_the_vertical_plane(self):
        out, done = self.sweep("--noise", "0", "0.001", "--set", "cv, fixed", "--motion-model cv --measurement-sigma 1e-6",
                               "--set", "imm", "", "--plane", "vertical")
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(os.path.join(out, "sweep.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["set"], float(r["noise_m"])) for r in rows],
                         [("cv, fixed", 0.0), ("imm", 0.0), ("cv, fixed", 0.001), ("imm", 0.001)])
        exact = [r for r in rows if float(r["noise_m"]) == 0.0]
        for r in exact:
            # Straight lines measured to 0.1 um: every body once, its bar time to well under 1 us.
            self.assertEqual(int(r["bodies"]), 12)
            self.assertEqual(float(r["coverage"]), 1.0)
            self.assertEqual(int(r["repeated"]), 0)
            self.assertLess(abs(float(r["time_median_ms"])), 1e-3)
            self.assertLess(float(r["time_iqr_ms"]), 1e-3)
        self.assertEqual(float(exact[0]["sigma_m"]), 1e-6)  # fixed as told
        told_wrong, estimated = [r for r in rows if float(r["noise_m"]) == 0.001]
        # A filter told a 1 um camera confirms no track of a 1 mm one: a row, not an abort.
        self.assertEqual(float(told_wrong["coverage"]), 0.0)
        self.assertEqual(told_wrong["time_iqr_ms"], "nan")
        # The default estimates the camera's noise and tracks every body; the error shows.
        self.assertEqual(float(estimated["coverage"]), 1.0)
        self.assertGreater(float(estimated["time_iqr_ms"]), 0.05)
        self.assertGreater(float(estimated["sigma_m"]), 0.0005)
        self.assertTrue(os.path.isfile(os.path.join(out, "frames", os.listdir(os.path.join(out, "frames"))[0],
                                                    "0.001", "crop.json")))
        with open(os.path.join(out, "sweep.md")) as f:
            self.assertIn("| cv, fixed | 0 | 1.0000 | 0.0 |", f.read())

    def test_bad_input_is_refused_naming_it(self):
        _, done = self.sweep("--set", "x", "--no-such-option 1", "--plane", "vertical")
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("--no-such-option", done.stderr)
        os.remove(os.path.join(self.run_dir, "geometry", "tracker.args"))
        _, done = self.sweep("--set", "x", "")
        self.assertIn("tracker.args", done.stderr)
        _, done = self.sweep("--set", "x", "", "--noise", "0.5")
        self.assertIn("--noise: expected 0 <= SD < 0.01 m", done.stderr)
