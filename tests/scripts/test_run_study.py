# SPDX-License-Identifier: GPL-3.0-or-later
"""scripts/run-study: the chain of runs per case and seed, and its refusal of bad input."""
import importlib.machinery
import importlib.util
import json
import os
import shlex
import subprocess
import sys
import tempfile
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STUDY = os.path.join(TOP, "scripts", "run-study")
sys.path.insert(0, os.path.join(TOP, "scripts"))
from sorter_cases.catalogue import table2_factors  # noqa: E402
from sorter_cases.programs import project_program  # noqa: E402

TRACKER = project_program("sorter-tracker")  # what run-study calls the tracker here
# A ground truth is continued if it ran before (kept or resumed), with a checkpoint every 0.5 s.
TRUTH = " --continue --var checkpoint_every 0.5 --model none"


def load_run_study():
    loader = importlib.machinery.SourceFileLoader("run_study", STUDY)
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader("run_study", loader))
    loader.exec_module(module)
    return module


def run(*args):
    return subprocess.run(["/usr/bin/python3", STUDY, *args], capture_output=True, text=True)


class RunStudy(unittest.TestCase):
    def test_each_seed_is_one_chain_in_order(self):
        r = run("base", "maize", "--seeds", "2", "--models", "tracking", "linescan", "--dry-run", "--results", "/r")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        self.assertEqual(len(lines), 2 * 2 * 5)  # cases x seeds x (truth, replay, accuracy, 2 models)
        first = lines[:5]
        self.assertTrue(first[0].endswith("run-case base --seed 1 --results /r --fork" + TRUTH))
        # The tracker and the scoring fly to the jets of the ground truth's own geometry.
        self.assertIn("replay /r/base/1/frames @/r/base/1/geometry/tracker.args --predictions /r/base/1/tracker-replay.csv",
                      first[1])
        self.assertIn("accuracy --crossings /r/base/1/crossings.csv --geometry /r/base/1/geometry/geometry.liggghts",
                      first[2])
        # Sorting runs are flight stages of the ground truth's bodies, after it.
        self.assertTrue(first[3].endswith("--model tracking --staged") and first[4].endswith("--model linescan --staged"))
        self.assertTrue(lines[5].endswith("run-case base --seed 2 --results /r --fork" + TRUTH))
        self.assertTrue(lines[10].endswith("run-case maize --seed 1 --results /r --fork" + TRUTH))

    def test_ground_truths_keep_checkpoints_as_asked(self):
        r = run("base", "--seeds", "1", "--models", "idealcv", "--checkpoint-every", "0", "--dry-run", "--results", "/r")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(r.stdout.splitlines()[0].endswith("--fork --continue --model none"))
        for bad in ("-1", "nan", "1e5"):
            r = run("base", "--checkpoint-every", bad, "--dry-run")
            self.assertEqual(r.returncode, 1)
            self.assertIn("--checkpoint-every expects simulated seconds", r.stderr)

    def test_a_chain_shares_its_fork_unless_told_not_to(self):
        r = run("base", "--seeds", "1", "--models", "tracking", "--dry-run", "--results", "/r")
        runs = [line for line in r.stdout.splitlines() if "run-case" in line]
        self.assertEqual(len(runs), 2)
        self.assertTrue(all("--fork" in line for line in runs))
        r = run("base", "--seeds", "1", "--models", "tracking", "--no-fork", "--dry-run", "--results", "/r")
        self.assertFalse(any("--fork" in line for line in r.stdout.splitlines()))

    def test_default_is_the_whole_table_2_with_three_seeds(self):
        r = run("--dry-run", "--results", "/r")
        lines = r.stdout.splitlines()
        recorded = {line.split("run-case ")[1].split()[0] for line in lines if line.endswith("--model none")}
        cropped = {line.split("/r/")[3].split("/")[0] for line in lines if "crop-frames" in line}
        # The base case, the valve openings, the windows and the frame rates are crops of one
        # recording per packing (0.15 m, 600 Hz); the belts and the materials record their own.
        self.assertEqual(cropped, {"base", "valve-2.5ms", "valve-10ms", "window-0.05", "window-0.15", "rate-100",
                                   "rate-300"})
        self.assertEqual(recorded, {"base-recording", "belt-0.45", "belt-0.60", "maize", "coffee"})
        self.assertEqual(sum(line.endswith("--model none") for line in lines), 5 * 3)
        self.assertEqual(sum("crop-frames" in line for line in lines), 7 * 3)
        self.assertEqual(sum("--model tracking" in line for line in lines), 11 * 3)

    def test_a_crop_is_scored_on_the_source_crossings_and_sorts_after_it(self):
        # Named before its source: the source's chains still come first.
        r = run("rate-100", "base", "--seeds", "2", "--models", "tracking", "--dry-run", "--results", "/r")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        self.assertTrue(lines[0].endswith("run-case base --seed 1 --results /r --fork" + TRUTH))
        mine = [line for line in lines if "rate-100" in line]
        self.assertEqual(len(mine), 2 * 4)  # crop, replay, accuracy, sorting run per seed
        self.assertIn("crop-frames /r/base/1/frames /r/base/1/truth.csv /r/rate-100/1 --x-min -0.1 --rate 100 "
                      "--replace", mine[0])
        self.assertIn("replay /r/rate-100/1/frames @/r/base/1/geometry/tracker.args", mine[1])
        self.assertIn("accuracy --crossings /r/base/1/crossings.csv --geometry /r/base/1/geometry/geometry.liggghts "
                      "--tracking /r/rate-100/1/tracker-replay.csv --truth /r/rate-100/1/truth.csv", mine[2])
        # The flight stage replays the crop's frames: it follows the crop.
        self.assertTrue(mine[3].endswith("run-case rate-100 --seed 1 --results /r --fork --model tracking --staged"))
        # Whole sorting runs (--live) need no ground truth: they run first, the crop after them.
        r = run("rate-100", "base", "--seeds", "1", "--models", "tracking", "--live", "--dry-run", "--results", "/r")
        mine = [line for line in r.stdout.splitlines() if "rate-100" in line]
        self.assertTrue(mine[0].endswith("run-case rate-100 --seed 1 --results /r --fork --model tracking"))
        self.assertIn("crop-frames /r/base/1/frames", mine[1])
        self.assertNotIn("run-case rate-100 --seed 1 --results /r --fork" + TRUTH, r.stdout)
        # Alone, or without forks against a longer window, a case records what it needs.
        r = run("rate-100", "--seeds", "1", "--models", "tracking", "--dry-run", "--results", "/r")
        self.assertIn("run-case rate-100 --seed 1 --results /r --fork" + TRUTH, r.stdout)
        # The longer window records for the shorter one: both continue the recording's fork.
        r = run("base", "window-0.15", "--seeds", "1", "--models", "tracking", "--dry-run", "--results", "/r")
        self.assertIn("crop-frames /r/window-0.15/1/frames /r/window-0.15/1/truth.csv /r/base/1 --x-min -0.1", r.stdout)
        self.assertNotIn("base-recording", r.stdout)
        # Two that no one of them serves (0.15 m and 300 Hz): the recording records for all three.
        r = run("base", "window-0.15", "rate-300", "--seeds", "1", "--models", "tracking", "--dry-run", "--results", "/r")
        lines = r.stdout.splitlines()
        self.assertTrue(lines[0].endswith("run-case base-recording --seed 1 --results /r --fork" + TRUTH))
        self.assertEqual(sum(line.endswith(TRUTH) for line in lines), 1)
        for case, window, rate in (("base", "0.1", "200"), ("window-0.15", "0.15", "200"), ("rate-300", "0.1", "300")):
            self.assertIn(f"crop-frames /r/base-recording/1/frames /r/base-recording/1/truth.csv /r/{case}/1 "
                          f"--x-min -{window} --rate {rate} --replace", r.stdout)
        self.assertNotIn("run-case base-recording --seed 1 --results /r --fork --model", r.stdout)  # sorted by nobody

    def test_bad_input_is_refused_before_anything_runs(self):
        r = run("nonsense", "--dry-run")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("unknown case nonsense", r.stderr)
        for seeds in ("0", "3-2", "x", "1-"):
            r = run("base", "--seeds", seeds, "--dry-run")
            self.assertNotEqual(r.returncode, 0, seeds)
            self.assertIn("--seeds expects N or A-B with whole numbers 1 <= A <= B", r.stderr)
        r = run("base", "--np", "0", "--dry-run")
        self.assertIn("--jobs and --np a whole number >= 1", r.stderr)

    def test_a_range_of_seeds_runs_those_packings_only(self):
        # A study split over two sessions: seeds 1 and 2, then 3 (their tables joined by --merge).
        r = run("maize", "--seeds", "3-3", "--models", "tracking", "--dry-run", "--results", "/r")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual([line.split("--seed ")[1].split()[0] for line in r.stdout.splitlines() if "run-case" in line],
                         ["3", "3"])

    def test_slurm_jobs_hold_the_chains_and_queue_crops_after_their_sources(self):
        with tempfile.TemporaryDirectory() as tmp:
            jobs, results = os.path.join(tmp, "jobs"), os.path.join(tmp, "results")
            r = run("base", "valve-10ms", "--seeds", "2", "--models", "tracking", "--results", results,
                    "--slurm", jobs, "--slurm-time", "02:00:00")
            self.assertEqual(r.returncode, 0, r.stderr)
            dry = run("base", "valve-10ms", "--seeds", "2", "--models", "tracking", "--results", results, "--dry-run")
            # Each chain's job holds exactly its commands, in the order the dry run prints them.
            commands = []
            for case, seed in (("base", 1), ("base", 2), ("valve-10ms", 1), ("valve-10ms", 2)):
                with open(os.path.join(jobs, f"{case}-seed{seed}.sbatch")) as f:
                    text = f.read()
                self.assertIn("#SBATCH --time=02:00:00", text)
                self.assertIn("set -euo pipefail", text)  # a chain stops at its first failure
                # Commands start with a path, or with the tracker's name where no build holds one.
                commands += [" ".join(shlex.split(line)) for line in text.splitlines()
                             if line.startswith("/") or line.startswith(TRACKER + " ")]
            self.assertEqual(commands, dry.stdout.splitlines())
            # submit.sh with a stand-in for sbatch: the order, the dependencies and the report.
            fake = os.path.join(tmp, "sbatch")
            with open(fake, "w") as f:
                f.write('#!/bin/sh\necho "$@" >> "$(dirname "$0")/queued"\nwc -l < "$(dirname "$0")/queued"\n')
            os.chmod(fake, 0o755)
            r = subprocess.run([os.path.join(jobs, "submit.sh")], capture_output=True, text=True,
                               env=dict(os.environ, PATH=tmp + ":" + os.environ["PATH"]))
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "queued")) as f:
                queued = [line.split() for line in f.read().splitlines()]
            self.assertEqual(queued[:4], [["--parsable", "base-seed1.sbatch"], ["--parsable", "base-seed2.sbatch"],
                                          ["--parsable", "--dependency=afterok:1", "valve-10ms-seed1.sbatch"],
                                          ["--parsable", "--dependency=afterok:2", "valve-10ms-seed2.sbatch"]])
            self.assertEqual(queued[4][0].split(":")[0], "--dependency=afterany")
            self.assertEqual(sorted(queued[4][0].split(":")[1:]), ["1", "2", "3", "4"])
            self.assertEqual(queued[4][1], "summary.sbatch")

    def test_more_ranks_than_cores_are_warned_of(self):
        cores = os.cpu_count()
        r = run("base", "--jobs", str(cores), "--np", "2", "--dry-run", "--results", "/r")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(f"{cores} chains x 2 ranks on {cores} cores", r.stderr)
        r = run("base", "--jobs", str(cores), "--dry-run", "--results", "/r")
        self.assertNotIn("warning", r.stderr)

    def test_reduced_study_is_every_variation_at_the_demo_size(self):
        r = run("--reduced", "--seeds", "1", "--models", "tracking", "--dry-run", "--results", "/r")
        self.assertEqual(r.returncode, 0, r.stderr)
        truth = [line.split("run-case ")[1].split()[0] for line in r.stdout.splitlines() if line.endswith("--model none")]
        sorting = [line.split("run-case ")[1].split()[0] for line in r.stdout.splitlines()
                   if line.endswith("tracking --staged")]
        self.assertEqual(truth[0], "demo")
        self.assertEqual(len(sorting), 11)  # the demo (reduced base case) and the ten variations
        self.assertIn("demo-belt-0.60", truth)
        self.assertIn("demo-coffee", truth)
        # The demo's shorter t_end is another flow; the variations at 6 s share the 2.5 ms one's
        # record, 100 Hz the 300 Hz one's.
        self.assertEqual(len(truth), 8)
        self.assertEqual(r.stdout.count("crop-frames /r/demo-valve-2.5ms/1/frames"), 2)
        self.assertIn("crop-frames /r/demo-rate-300/1/frames /r/demo-rate-300/1/truth.csv /r/demo-rate-100/1", r.stdout)
        r = run("--reduced", "base", "--dry-run")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("give either cases or --reduced", r.stderr)

    def test_a_crop_waits_for_its_source_and_fails_with_it(self):
        # The chains' order and hand-over only: a stand-in for LIGGGHTS whose ground truth (the
        # run whose camera records) fails and whose sorting runs succeed at once.
        with tempfile.TemporaryDirectory() as tmp:
            launcher = os.path.join(tmp, "sorter-liggghts")
            with open(launcher, "w") as f:
                f.write('#!/bin/sh\ncase "$*" in *"hook_camera record"*) exit 1;; esac\nexit 0\n')
            os.chmod(launcher, 0o755)
            results = os.path.join(tmp, "results")
            r = subprocess.run(["/usr/bin/python3", STUDY, "valve-10ms", "base", "--seeds", "1", "--models", "tracking",
                                "--no-fork", "--live", "--jobs", "2", "--results", results, "--tracker", "/bin/true"],
                               capture_output=True, text=True, env=dict(os.environ, SORTER_LIGGGHTS=launcher))
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("| base | 1 | failed: ", r.stdout)
            self.assertIn("| valve-10ms | 1 | the ground truth of base, seed 1, that this case's is cropped from, "
                          "failed |", r.stdout)
            # A line as each chain finishes, and the report written after the first already.
            self.assertRegex(r.stdout, r"run-study: 1 of 2 chains done \(1 failed\), 1 running; about [0-9.]+ h left")
            self.assertIn("run-study: 2 of 2 chains done (2 failed)\n", r.stdout)
            self.assertTrue(os.path.exists(os.path.join(results, "table2.csv")))
            with open(os.path.join(results, "valve-10ms-seed1.log")) as f:
                log = f.read()
            self.assertIn("--model tracking", log)     # its sorting run ran
            self.assertNotIn("crop-frames", log)       # and nothing was cropped
            # Staged, its flight stage needs the ground truth's bodies: nothing of it runs.
            r = subprocess.run(["/usr/bin/python3", STUDY, "valve-10ms", "base", "--seeds", "1", "--models", "tracking",
                                "--no-fork", "--jobs", "2", "--results", os.path.join(tmp, "staged"),
                                "--tracker", "/bin/true"],
                               capture_output=True, text=True, env=dict(os.environ, SORTER_LIGGGHTS=launcher))
            self.assertNotEqual(r.returncode, 0)
            with open(os.path.join(tmp, "staged", "valve-10ms-seed1.log")) as f:
                self.assertEqual(f.read(), "")

    def test_summary_overview_is_computed_from_the_result_files(self):
        with tempfile.TemporaryDirectory() as results:
            accuracy = os.path.join(results, "demo", "1", "accuracy")
            os.makedirs(accuracy)
            with open(os.path.join(accuracy, "deviations.csv"), "w") as f:
                f.write("model,id,time_ms,y_mm\n")
                for i, t in enumerate([1, 2, 3, 4, 5]):  # quartiles 2 and 4: IQR 2
                    f.write(f"line scan,{i},{t},0\n")
                for i, t in enumerate([0, 0, 1, 1]):  # quartiles 0 and 1: IQR 1
                    f.write(f"tracking,{i},{t},0\n")
            sorting = os.path.join(results, "demo-tracking", "1")
            os.makedirs(sorting)
            with open(os.path.join(sorting, "separation.csv"), "w") as f:
                f.write("id,color,compartment\n")
                rows = [(1, "reject")] * 3 + [(1, "accept"), (1, "lost")] + [(0, "reject")] + [(0, "accept")] * 3
                for i, (colour, where) in enumerate(rows):
                    f.write(f"{i},{colour},{where}\n")
            def summary_with(status):
                with open(os.path.join(sorting, "run.json"), "w") as f:
                    json.dump({"status": status, "wall_time_s": None, "cpu_time_s": None, "returncode": None}, f)
                r = run("demo", "--seeds", "1", "--models", "tracking", "--results", results, "--summary")
                self.assertEqual(r.returncode, 0, r.stderr)
                overview = r.stdout.split("## Overview", 1)[1]
                return r.stdout, next(line for line in overview.splitlines() if line.startswith("| demo | 1 |"))
            _, row = summary_with("finished")
            # IQRs line scan, tracking, ideal CV (none); 3 of 4 caught red ejected, 1 of 4 blue.
            self.assertEqual(row, "| demo | 1 | 2.000 | 1.000 | - | 75.0 | 25.0 |")
            # A run killed on the way (run.json still "running") is scored as far as it got, and marked.
            out, row = summary_with("running")
            self.assertEqual(row, "| demo | 1 | 2.000 | 1.000 | - | 75.0 (partial) | 25.0 (partial) |")
            self.assertIn("## demo, tracking: sorting over 1 of 1 seeds (1 not finished: partial records)", out)
            self.assertIn("| demo-tracking | 1 | running | - | - |", out)

    def test_summary_lists_a_shared_fork_once(self):
        with tempfile.TemporaryDirectory() as results:
            fork = os.path.join(results, "base-recording-fork", "1")
            os.makedirs(fork)
            with open(os.path.join(fork, "run.json"), "w") as f:
                json.dump({"status": "finished", "wall_time_s": 9.0, "cpu_time_s": 8.0, "returncode": 0}, f)
            r = run("valve-2.5ms", "rate-100", "--seeds", "1", "--models", "tracking", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stdout.count("| base-recording-fork | 1 | finished | 9.0 | 8.0 |"), 1)
            self.assertNotIn("valve-2.5ms-fork", r.stdout)

    def test_summary_sums_the_cpu_time_by_stage(self):
        with tempfile.TemporaryDirectory() as results:
            records = {("demo-fork", 1): (36.0, []), ("demo", 1): (100.0, [30.0, 70.0]),  # resumed twice
                       ("demo-tracking", 1): (12.0, []), ("demo-tracking", 2): (6.0, []),
                       ("demo", 2): (50.0, None)}  # killed: not counted
            for (run_name, seed), (cpu, parts) in records.items():
                os.makedirs(os.path.join(results, run_name, str(seed)))
                record = {"status": "finished" if parts is not None else "running", "wall_time_s": 1.0,
                          "cpu_time_s": cpu, "returncode": 0}
                if parts:
                    record["parts"] = [{"status": "killed", "cpu_time_s": c} for c in parts]
                with open(os.path.join(results, run_name, str(seed), "run.json"), "w") as f:
                    json.dump(record, f)
            r = run("demo", "--seeds", "2", "--models", "tracking", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| fork | 1 | 0.01 | 36 |", r.stdout)
            self.assertIn("| ground truth | 1 | 0.06 | 200 |", r.stdout)       # 100 + 30 + 70 s
            self.assertIn("| sorting: tracking | 2 | 0.01 | 9 |", r.stdout)
            self.assertIn("| all | 4 | 0.07 | |", r.stdout)                    # 254 s

    def test_summary_names_a_cropped_ground_truth_and_its_recording(self):
        with tempfile.TemporaryDirectory() as results:
            crop = os.path.join(results, "rate-100", "1")
            os.makedirs(crop)
            with open(os.path.join(crop, "crop.json"), "w") as f:
                json.dump({"frames": os.path.join(results, "base", "1", "frames"), "rate": 100.0}, f)
            r = run("rate-100", "--seeds", "1", "--models", "tracking", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| rate-100 | 1 | ground truth cropped from base/1 | - | - |", r.stdout)

    def test_run_records_old_and_broken(self):
        with tempfile.TemporaryDirectory() as results:
            sorting = os.path.join(results, "demo-tracking", "1")
            os.makedirs(sorting)
            with open(os.path.join(sorting, "separation.csv"), "w") as f:
                f.write("id,color,compartment\n0,1,reject\n")
            record = os.path.join(sorting, "run.json")
            with open(record, "w") as f:  # written before run-case kept a status: its exit code says
                json.dump({"wall_time_s": 5.0, "cpu_time_s": 4.0, "returncode": 0}, f)
            r = run("demo", "--seeds", "1", "--models", "tracking", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| demo-tracking | 1 | finished | 5.0 | 4.0 |", r.stdout)
            with open(record, "w") as f:
                f.write('{\n "status": "runn')
            r = run("demo", "--seeds", "1", "--models", "tracking", "--results", results, "--summary")
            self.assertNotEqual(r.returncode, 0)
            self.assertIn(f"run-study: error: {record}:2: expected the JSON record run-case writes", r.stderr)

    def test_a_bad_separation_file_spoils_only_its_own_table(self):
        with tempfile.TemporaryDirectory() as results:
            for model, compartment in (("tracking", "reject"), ("linescan", "nowhere")):
                sorting = os.path.join(results, f"demo-{model}", "1")
                os.makedirs(sorting)
                with open(os.path.join(sorting, "separation.csv"), "w") as f:
                    f.write(f"id,color,compartment\n0,1,reject\n1,1,{compartment}\n")
            r = run("demo", "--seeds", "1", "--models", "tracking", "linescan", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            tracking = r.stdout.split("## demo, tracking", 1)[1].split("## ", 1)[0]
            self.assertIn("| 2 | 0 | 100.0 (34 .. 100) |", tracking)  # both red caught, both ejected
            self.assertTrue(os.path.exists(os.path.join(results, "demo-tracking", "sorting.md")))
            linescan = r.stdout.split("## demo, linescan", 1)[1]
            self.assertIn("evaluation failed", linescan)
            self.assertIn("demo-linescan/1/separation.csv:3: expected compartment accept, reject, lost or machine", linescan)
            self.assertFalse(os.path.exists(os.path.join(results, "demo-linescan", "sorting.md")))

    def test_figures_group_table_2_one_parameter_at_a_time(self):
        # Table 2 of the paper, each parameter's levels with the base case among them.
        expected = {"belt_length": [("base", "0.30 m"), ("belt-0.45", "0.45 m"), ("belt-0.60", "0.60 m")],
                    "valve_duration": [("valve-2.5ms", "2.5 ms"), ("base", "5 ms"), ("valve-10ms", "10 ms")],
                    "material": [("base", "peppercorns"), ("maize", "maize"), ("coffee", "coffee")],
                    "window_length": [("window-0.05", "0.05 m"), ("base", "0.10 m"), ("window-0.15", "0.15 m")],
                    "frame_rate": [("rate-100", "100 Hz"), ("base", "200 Hz"), ("rate-300", "300 Hz")]}
        self.assertEqual({variable: levels for variable, _, levels in table2_factors()}, expected)
        reduced = {variable: [case for case, _ in levels] for variable, _, levels in table2_factors(reduced=True)}
        self.assertEqual(reduced["material"], ["demo", "demo-maize", "demo-coffee"])

        def sorting_run(results, case, seed, rows):
            folder = os.path.join(results, f"{case}-tracking", str(seed))
            os.makedirs(folder)
            with open(os.path.join(folder, "separation.csv"), "w") as f:
                f.write("id,color,compartment\n" + "".join(f"{i},1,{c}\n" for i, c in enumerate(rows)))
            with open(os.path.join(folder, "run.json"), "w") as f:  # the figures show finished runs only
                json.dump(dict(status="finished", cpu_time_s=1.0), f)
        with tempfile.TemporaryDirectory() as results:
            sorting_run(results, "demo", 1, ["reject", "accept"])
            r = run("demo", "--seeds", "1", "--models", "tracking", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("(sorting-demo.png)", r.stdout)  # the base case alone: no parameter varied
            self.assertTrue(os.path.getsize(os.path.join(results, "sorting-demo.png")) > 0)
            self.assertTrue(os.path.getsize(os.path.join(results, "sorting-demo.svg")) > 0)  # and as a vector file
            sorting_run(results, "demo-belt-0.60", 1, ["reject"])
            r = run("--reduced", "--seeds", "1", "--models", "tracking", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            figures = [line for line in r.stdout.splitlines() if line.startswith("![")]
            self.assertEqual(figures, ["![sorting over the belt length](sorting-demo-belt_length.png)"])

    def test_deviation_box_plots_pool_the_seeds_of_each_level(self):
        def deviations(results, case, seed, times):
            folder = os.path.join(results, case, str(seed), "accuracy")
            os.makedirs(folder)
            with open(os.path.join(folder, "deviations.csv"), "w") as f:
                f.write("model,id,time_ms,y_mm\n" + "".join(f"line scan,{i},{t},{-t}\n" for i, t in enumerate(times)))
        with tempfile.TemporaryDirectory() as results:
            deviations(results, "demo", 1, [0, 0, 1, 1])
            deviations(results, "demo", 2, [1, 2, 3, 4, 5])
            deviations(results, "demo-belt-0.60", 1, [0, 0, 0, 0, 10])  # 10 lies beyond 1.5 IQR (0)
            deviations(results, "demo-maize", 1, [1, 2])  # not in this study: no level of its own
            r = run("demo", "demo-belt-0.60", "--seeds", "2", "--models", "linescan", "--results", results, "--summary")
            self.assertEqual(r.returncode, 0, r.stderr)
            figures = [line for line in r.stdout.splitlines() if line.startswith("![deviation")]
            self.assertEqual(figures, ["![deviation at the jets over the belt length](deviation-demo-belt_length.png)"])
            with open(os.path.join(results, "deviation-demo-belt_length.svg")) as f:
                svg = f.read()
            self.assertEqual(svg.count("n 9, 0 out"), 2)  # both seeds of demo, in time and in y
            self.assertEqual(svg.count("n 5, 1 out"), 2)
            self.assertNotIn("n 2,", svg)
            self.assertTrue(os.path.getsize(os.path.join(results, "deviation-demo-belt_length.png")) > 0)

    def test_a_camera_with_a_centroid_error_records_and_sorts_and_crops_as_without(self):
        r = run("base", "rate-100", "--seeds", "1", "--models", "tracking", "--camera-noise", "0.0003",
                "--dry-run", "--results", "/r")
        self.assertEqual(r.returncode, 0, r.stderr)
        runs = [line for line in r.stdout.splitlines() if "run-case" in line]
        self.assertEqual(len(runs), 3)  # base: ground truth and tracking; rate-100: tracking (a crop of base's)
        for line in runs:
            self.assertIn("--fork --var camera_noise 0.0003 " + ("--continue" if line.endswith("none") else "--model"),
                          line)
        self.assertIn("crop-frames /r/base/1/frames", r.stdout)
        self.assertNotIn("--noise", r.stdout)  # the recording's own errors, not a second draw
        # The replay is told the camera's noise the study knows (without it, it estimates it).
        self.assertIn("replay /r/base/1/frames @/r/base/1/geometry/tracker.args --measurement-sigma 0.0003 ", r.stdout)
        r = run("base", "--seeds", "1", "--models", "tracking", "--dry-run", "--results", "/r")
        self.assertNotIn("--measurement-sigma", r.stdout)
        for bad in ("-0.001", "nan", "0.5"):
            r = run("base", "--camera-noise", bad, "--dry-run")
            self.assertIn("--camera-noise expects an SD in m", r.stderr, bad)

    def test_every_run_of_a_chain_gets_the_same_ranks(self):
        r = run("base", "--seeds", "1", "--models", "tracking", "--np", "2", "--dry-run", "--results", "/r")
        runs = [line for line in r.stdout.splitlines() if "run-case" in line]
        self.assertEqual(len(runs), 2)
        for line in runs:
            self.assertIn("run-case base --seed 1 --results /r --np 2 --fork " +
                          ("--continue" if line.endswith("none") else "--model"), line)

    def test_a_variable_reaches_every_run_and_a_bad_one_is_refused(self):
        r = run("maize", "--seeds", "1", "--models", "tracking", "idealcv", "--var", "dt", "1e-5", "--var",
                "skin", "0.003", "--dry-run", "--results", "/r")
        runs = [line for line in r.stdout.splitlines() if "run-case" in line]
        self.assertEqual(len(runs), 3)  # the ground truth and two flight stages
        for line in runs:
            self.assertIn(" --var dt 1e-5 --var skin 0.003 ", line)
        for bad, expected in ((("dt", "-1"), "--var dt -1: expected a number from 0 to 0.001 s"),
                              (("nosuchvar", "1"), "--var nosuchvar: not a variable of cases/sorter's scripts"),
                              (("camera_noise", "0.001"), "--var camera_noise: run-study sets it (use --camera-noise)")):
            r = run("maize", "--var", *bad, "--dry-run")
            self.assertNotEqual(r.returncode, 0)
            self.assertIn(expected, r.stderr)


class TimeLeft(unittest.TestCase):
    """The estimate of the time left, against schedules worked out by hand."""

    @classmethod
    def setUpClass(cls):
        cls.progress = staticmethod(load_run_study().chain_progress)

    def test_chains_that_ran_as_long_as_the_finished_one_are_nearly_done(self):
        # One chain of 3600 s done, two started with it still going (3500 s in): 100 s left,
        # not the 1.4 h of three chains' worth that the count alone would give.
        text = self.progress([("maize", 1, None, 3600.0)], 3, 2, running=[3500.0, 3500.0])
        self.assertIn("1 of 3 chains done, 2 running; about 0.0 h left", text)

    def test_chains_not_started_follow_on_the_first_free_job(self):
        # mean 3600 s; running 1800 s in (free at 1800) and 0 s in (free at 3600); 3 to start:
        # 1800 -> 5400, 3600 -> 7200, 5400 -> 9000 s: 2.5 h.
        text = self.progress([("a", 1, None, 3600.0)], 6, 2, running=[1800.0, 0.0])
        self.assertIn("1 of 6 chains done, 2 running; about 2.5 h left", text)

    def test_a_chain_past_the_mean_counts_as_free(self):
        text = self.progress([("a", 1, None, 600.0), ("a", 2, "failed", 600.0)], 4, 2, running=[5000.0])
        self.assertIn("2 of 4 chains done (1 failed), 1 running; about 0.2 h left", text)  # 600 s on a free job

    def test_nothing_left_says_so_without_an_estimate(self):
        self.assertEqual(self.progress([("a", 1, None, 60.0)], 1, 2), "run-study: 1 of 1 chains done")


if __name__ == "__main__":
    unittest.main()
