# SPDX-License-Identifier: GPL-3.0-or-later
"""scripts/crop-frames: a shorter window and a lower frame rate from recorded frames, checked
against frames and truth lines written out by hand."""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CROP = os.path.join(TOP, "scripts", "crop-frames")

# Four frames at 200 Hz; body 7 crosses x = -0.05 between frames 1 and 2, body 8 is always
# downstream of it, body 9 only in frame 3; two lines have the optional extents (5 columns).
FRAMES = {
    0: "frame 0\ntime 1.000000000\ncount 2\n-0.0700000 0.0100000 1\n-0.0200000 -0.0300000 0\n",
    1: "frame 1\ntime 1.005000000\ncount 2\n-0.0200000 -0.0300000 0\n-0.0550000 0.0100000 1\n",
    2: "frame 2\ntime 1.010000000\ncount 2\n-0.0450000 0.0100000 1\n-0.0100000 -0.0300000 0 0.0040 0.0040\n",
    3: "frame 3\ntime 1.015000000\ncount 3\n-0.0050000 -0.0300000 0\n-0.0900000 0.0500000 0 0.0040 0.0040\n"
       "-0.0350000 0.0100000 1\n",
}
TRUTH = """frame,row,id,x,y,vx,vy
0,0,7,-0.0700000,0.0100000,3.0,0
0,1,8,-0.0200000,-0.0300000,1.0,0
1,0,8,-0.0200000,-0.0300000,0.0,0
1,1,7,-0.0550000,0.0100000,3.0,0
2,0,7,-0.0450000,0.0100000,2.0,0
2,1,8,-0.0100000,-0.0300000,2.0,0
3,0,8,-0.0050000,-0.0300000,1.0,0
3,1,9,-0.0900000,0.0500000,1.0,0.1
3,2,7,-0.0350000,0.0100000,2.0,0
"""


class CropFrames(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.frames = os.path.join(self.tmp.name, "frames")
        os.makedirs(self.frames)
        for k, text in FRAMES.items():
            self.write(os.path.join(self.frames, f"frame_{k:08d}.txt"), text)
        self.write(os.path.join(self.frames, "end"), "end\n")
        self.truth = self.write(os.path.join(self.tmp.name, "truth.csv"), TRUTH)

    def tearDown(self):
        self.tmp.cleanup()

    @staticmethod
    def write(path, text):
        with open(path, "w") as f:
            f.write(text)
        return path

    @staticmethod
    def read(path):
        with open(path) as f:
            return f.read()

    def crop(self, name, *options):
        out = os.path.join(self.tmp.name, name)
        return out, subprocess.run([CROP, self.frames, self.truth, out, *options], capture_output=True, text=True)

    def test_shorter_window(self):
        out, r = self.crop("short", "--x-min", "-0.05")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 frames, 6 detections", r.stdout)
        self.assertEqual(self.read(os.path.join(out, "frames", "frame_00000000.txt")),
                         "frame 0\ntime 1.000000000\ncount 1\n-0.0200000 -0.0300000 0\n")
        self.assertEqual(self.read(os.path.join(out, "frames", "frame_00000003.txt")),
                         "frame 3\ntime 1.015000000\ncount 2\n-0.0050000 -0.0300000 0\n-0.0350000 0.0100000 1\n")
        self.assertEqual(self.read(os.path.join(out, "truth.csv")),
                         "frame,row,id,x,y,vx,vy\n0,0,8,-0.0200000,-0.0300000,1.0,0\n"
                         "1,0,8,-0.0200000,-0.0300000,0.0,0\n2,0,7,-0.0450000,0.0100000,2.0,0\n"
                         "2,1,8,-0.0100000,-0.0300000,2.0,0\n"
                         "3,0,8,-0.0050000,-0.0300000,1.0,0\n3,1,7,-0.0350000,0.0100000,2.0,0\n")
        self.assertEqual(self.read(os.path.join(out, "frames", "end")), "end\n")

    def test_lower_rate_keeps_the_frames_of_its_camera(self):
        out, r = self.crop("100Hz", "--rate", "100")   # frame times 1.000 and 1.010 s
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(out, "frames"))),
                         ["end", "frame_00000000.txt", "frame_00000001.txt"])
        self.assertEqual(self.read(os.path.join(out, "frames", "frame_00000001.txt")),
                         "frame 1\ntime 1.010000000\ncount 2\n-0.0450000 0.0100000 1\n"
                         "-0.0100000 -0.0300000 0 0.0040 0.0040\n")
        self.assertEqual(self.read(os.path.join(out, "truth.csv")),
                         "frame,row,id,x,y,vx,vy\n0,0,7,-0.0700000,0.0100000,3.0,0\n"
                         "0,1,8,-0.0200000,-0.0300000,1.0,0\n1,0,7,-0.0450000,0.0100000,2.0,0\n"
                         "1,1,8,-0.0100000,-0.0300000,2.0,0\n")
        _, r = self.crop("300Hz", "--rate", "300")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("recorded at 200 Hz: a crop keeps rates that divide it, not 300 Hz", r.stderr)

    def test_centroid_error(self):
        # 4000 detections of one frame at x = -0.05, y = 0: the errors' sample mean and SD.
        n, sigma = 4000, 0.0003
        self.write(os.path.join(self.frames, "frame_00000000.txt"),
                   "frame 0\ntime 1.000000000\ncount %d\n" % n + "-0.0500000 0.0000000 0\n" * n)
        others = [line + "\n" for line in TRUTH.splitlines()[1:] if not line.startswith("0,")]
        self.write(self.truth, "frame,row,id,x,y,vx,vy\n" + "".join(f"0,{i},{i},-0.05,0,1.0,0\n" for i in range(n))
                   + "".join(others))
        out, r = self.crop("noisy", "--noise", str(sigma), "--noise-seed", "7")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = self.read(os.path.join(out, "frames", "frame_00000000.txt")).splitlines()[3:]
        x = np.array([float(line.split()[0]) for line in lines]) + 0.05
        y = np.array([float(line.split()[1]) for line in lines])
        for e in (x, y):   # mean within 4 standard errors, SD within 5 % (4.5 standard errors of an SD)
            self.assertLess(abs(e.mean()), 4 * sigma / n ** 0.5)
            self.assertLess(abs(e.std() / sigma - 1), 0.05)
        self.assertLess(abs(np.corrcoef(x, y)[0, 1]), 4 / n ** 0.5)
        self.assertTrue(all(line.endswith(" 0") for line in lines))
        truth = self.read(os.path.join(out, "truth.csv")).splitlines()
        self.assertEqual(truth[1], f"0,0,0,{lines[0].split()[0]},{lines[0].split()[1]},1.0,0")  # as in the frame
        # Other frames' lines keep their colour and extents; a seed gives the same errors again.
        self.assertEqual(self.read(os.path.join(out, "frames", "frame_00000002.txt")).splitlines()[4].split()[2:],
                         ["0", "0.0040", "0.0040"])
        again, _ = self.crop("noisy-again", "--noise", str(sigma), "--noise-seed", "7")
        self.assertEqual(self.read(os.path.join(again, "truth.csv")), self.read(os.path.join(out, "truth.csv")))
        other, _ = self.crop("noisy-other", "--noise", str(sigma), "--noise-seed", "8")
        self.assertNotEqual(self.read(os.path.join(other, "truth.csv")), self.read(os.path.join(out, "truth.csv")))

    def test_bad_input_names_file_and_line(self):
        self.write(os.path.join(self.frames, "frame_00000002.txt"), FRAMES[2].replace("count 2", "count 3"))
        _, r = self.crop("bad-count")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("frame_00000002.txt:3: count 3, but the frame has 2 detection lines", r.stderr)
        self.write(os.path.join(self.frames, "frame_00000002.txt"), FRAMES[2].replace("-0.0450000 0.0100000 1", "x 1"))
        _, r = self.crop("bad-line")
        self.assertIn("frame_00000002.txt:4: expected x y colour [extent_x extent_y], found 'x 1'", r.stderr)
        self.write(os.path.join(self.frames, "frame_00000002.txt"), FRAMES[2])
        self.write(self.truth, TRUTH.replace("2,1,8,-0.0100000,-0.0300000,2.0,0\n", ""))
        _, r = self.crop("no-truth")
        self.assertIn("truth.csv: no line for frame 2, row 1", r.stderr)
        out, r = self.crop("bad-rate", "--rate", "-100")
        self.assertIn("--rate expects a frame rate in Hz > 0", r.stderr)
        self.assertFalse(os.path.exists(out))
        self.frames = os.path.join(self.tmp.name, "nowhere")
        _, r = self.crop("no-frames")
        self.assertIn("nowhere: no such directory of frames", r.stderr)

    def test_a_crop_is_made_again_only_with_replace(self):
        out, r = self.crop("again", "--x-min", "-0.05")
        self.assertEqual(r.returncode, 0, r.stderr)
        record = json.loads(self.read(os.path.join(out, "crop.json")))
        self.assertEqual((record["frames"], record["x_min"], record["rate"], record["complete"], record["detections"]),
                         (self.frames, -0.05, None, True, 6))
        _, r = self.crop("again")
        self.assertIn("holds frames and truth.csv (a crop: give --replace to make it again)", r.stderr)
        _, r = self.crop("again", "--replace")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(self.read(os.path.join(out, "truth.csv")).splitlines()), 1 + 9)
        # A recording that is not a crop is never replaced.
        recording = os.path.join(self.tmp.name, "recording")
        os.makedirs(os.path.join(recording, "frames"))
        _, r = self.crop("recording", "--replace")
        self.assertIn("holds frames, not of a crop: give a new directory", r.stderr)


if __name__ == "__main__":
    unittest.main()
