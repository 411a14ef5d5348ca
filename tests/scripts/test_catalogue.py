# SPDX-License-Identifier: GPL-3.0-or-later
"""scripts/sorter_cases/catalogue.py: which named case's fork serves a run (fork_home), which hooks a run
switches on (hook_variables)."""
import os
import re
import subprocess
import sys
import tempfile
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(TOP, "scripts"))
from sorter_cases.catalogue import (case_settings, fork_home, ground_truth_source, hook_variables,
                                    resumed_variables)  # noqa: E402
from sorter_cases.variables import NUMERIC, SET_BY_RUN_CASE, script_variables, variable_problem  # noqa: E402


def home_of(case, **overrides):
    """fork_home of a case's run as run-case asks it: with the packing's seeds and input folder."""
    variables, geometry, separation = case_settings(case)
    variables.update(seed=15485917, dist_seed=32452883, case_dir="/repo/cases/sorter", **overrides)
    return fork_home(variables, geometry, separation)


class ForkHome(unittest.TestCase):
    def test_table_2_variations_after_the_window_share_the_recordings_fork(self):
        # Valve opening and frame rate act only once a body is in the window; a state with
        # every sphere upstream of the 0.15 m window is upstream of the 0.10 and 0.05 m ones too.
        for case in ("base", "valve-2.5ms", "valve-10ms", "rate-100", "rate-300", "window-0.05", "window-0.15",
                     "base-recording"):
            self.assertEqual(home_of(case), ("base-recording", 0.15), case)

    def test_the_recording_serves_every_camera_and_valve_case(self):
        # The longest window of those cases and the least common multiple of 100, 200 and 300 Hz.
        variables, geometry, separation = case_settings("base-recording")
        self.assertEqual((variables["window_length"], variables["frame_rate"]), (0.15, 600))
        self.assertEqual(dict(variables, window_length=0.10, frame_rate=200), case_settings("base")[0])
        for case in ("base", "valve-2.5ms", "valve-10ms", "window-0.05", "window-0.15", "rate-100", "rate-300"):
            self.assertEqual(ground_truth_source(case, ["base-recording"], forked=True), "base-recording", case)
        for case in ("belt-0.45", "belt-0.60", "maize", "coffee", "demo"):
            self.assertIsNone(ground_truth_source(case, ["base-recording"], forked=True), case)

    def test_variations_before_the_window_have_their_own(self):
        for case in ("belt-0.45", "belt-0.60", "maize", "coffee"):
            self.assertEqual(home_of(case)[0], case)

    def test_the_reduced_study_shares_the_demo_fork_despite_its_longer_t_end(self):
        for case in ("demo", "demo-valve-10ms", "demo-rate-300", "demo-window-0.05"):
            self.assertEqual(home_of(case), ("demo", 0.10), case)
        self.assertEqual(home_of("demo-belt-0.45")[0], "demo-belt-0.45")

    def test_overrides_compare_as_settings(self):
        # --var values are strings: "0.10" is the base window, "0.0050" its valve time.
        self.assertEqual(home_of("valve-10ms", window_length="0.10", valve_duration="0.0050"), ("base-recording", 0.15))
        self.assertEqual(home_of("base", window_length="0.12"), ("base-recording", 0.15))
        # The camera's centroid error acts from the window on: the recording's fork serves it.
        self.assertEqual(home_of("base", camera_noise="0.0003", camera_noise_seed="2"), ("base-recording", 0.15))
        # A feeder amplitude or batch no named case has: no named home (the run's own case).
        self.assertIsNone(home_of("base", amplitude="0.0003"))
        self.assertIsNone(home_of("base", batch_mass="0.01"))
        self.assertIsNone(home_of("base", window_length="0.2"))

    def test_geometry_and_separation_count(self):
        variables, geometry, separation = case_settings("demo")
        self.assertIsNone(fork_home(variables, dict(geometry, feeder_length=0.2), separation))
        variables, geometry, _ = case_settings("base")
        self.assertIsNone(fork_home(variables, geometry, False))


class GroundTruthSource(unittest.TestCase):
    def test_crops_of_one_flow(self):
        # No jet opens in a ground truth; a shorter window or a dividing rate is a crop.
        for case in ("valve-2.5ms", "valve-10ms", "window-0.05", "rate-100"):
            self.assertEqual(ground_truth_source(case, ["base"], forked=True), "base", case)
        self.assertEqual(ground_truth_source("rate-100", ["rate-300"], forked=True), "rate-300")

    def test_what_a_crop_cannot_give(self):
        self.assertIsNone(ground_truth_source("window-0.15", ["base"], forked=False))   # a longer window
        self.assertIsNone(ground_truth_source("rate-300", ["base"], forked=False))      # 200 Hz holds no 300 Hz
        self.assertIsNone(ground_truth_source("base", ["rate-300"], forked=False))      # nor 200 Hz in 300 Hz
        for case in ("maize", "belt-0.45"):
            self.assertIsNone(ground_truth_source(case, ["base"], forked=False), case)
        self.assertIsNone(ground_truth_source("base", ["base"], forked=False))
        # The demo stops at 4.5 s, its variations at 6 s: another run.
        self.assertIsNone(ground_truth_source("demo-valve-10ms", ["demo"], forked=True))

    def test_the_same_start(self):
        # belt-0.45 continues a fork of its own, which its shorter window shares; from t = 0 the
        # demo's variations are one flow, but each longer window has its own fork.
        self.assertEqual(ground_truth_source("window-0.05", ["window-0.15"], forked=True), "window-0.15")
        self.assertIsNone(ground_truth_source("demo", ["demo-window-0.15"], forked=True))
        self.assertIsNone(ground_truth_source("demo-window-0.05", ["demo-window-0.15"], forked=True))


class RunCaseForkFolder(unittest.TestCase):
    # run-case itself, with the variables it adds to every run (run-case --check-only --fork).
    def fork_of(self, case, results):
        r = subprocess.run([os.path.join(TOP, "scripts", "run-case"), case, "--seed", "2", "--fork", "--check-only",
                            "--launcher", "sorter-liggghts", "--results", results],
                           capture_output=True, text=True, check=True)
        return r.stdout.strip().rsplit(" ", 1)[-1]

    def test_variations_after_the_window_continue_from_the_recordings_fork(self):
        with tempfile.TemporaryDirectory() as results:
            for case in ("base", "valve-10ms", "rate-100", "window-0.05", "window-0.15", "base-recording"):
                self.assertEqual(self.fork_of(case, results), os.path.join(results, "base-recording-fork", "2"), case)
            self.assertEqual(self.fork_of("maize", results), os.path.join(results, "maize-fork", "2"))
            self.assertEqual(self.fork_of("demo", results), os.path.join(results, "demo-fork", "2"))


class Hooks(unittest.TestCase):
    def hooks(self, case, model, plugin=True):
        return hook_variables(model, case_settings(case)[2], plugin)

    def test_ground_truth_records_what_the_replay_and_scoring_read(self):
        # ... and what flight stages release and open: departures, line-scan and ideal-CV openings.
        self.assertEqual(self.hooks("base", "none"), dict(hook_crossings="on", hook_camera="record",
                                                          hook_separation="on", hook_nozzlebar="on",
                                                          hook_predict="record", hook_departures="on"))
        # Debian's liggghts knows none of the fix styles: a bare DEM run.
        self.assertEqual(self.hooks("base", "none", plugin=False), {})

    def test_sorting_models(self):
        self.assertEqual(self.hooks("demo", "tracking")["hook_camera"], "on")
        self.assertNotIn("hook_predict", self.hooks("demo", "tracking"))
        for model in ("linescan", "idealcv"):
            hooks = self.hooks("belt-0.45", model)
            self.assertEqual(hooks["hook_predict"], model)
            self.assertNotIn("hook_camera", hooks)
            self.assertEqual(hooks["hook_nozzlebar"], "on")

    def test_scenes_without_separation_stage_switch_on_nothing(self):
        # No bar, no splitter: no frames, crossings or still air to pay for.
        for case in ("massflow-a1", "massflow-a3", "preliminary-0.45-maize"):
            self.assertEqual(self.hooks(case, "none"), {}, case)


class RunCaseVariables(unittest.TestCase):
    """The table of --var ranges against the scripts it guards."""
    case_dir = os.path.join(TOP, "cases", "sorter")

    def test_every_checked_variable_is_one_of_the_scripts(self):
        known = script_variables(self.case_dir)
        self.assertLessEqual(set(NUMERIC) | set(SET_BY_RUN_CASE), known)

    def test_the_scripts_defaults_pass_their_own_checks(self):
        known = script_variables(self.case_dir)
        for path in ("in.sorter", "in.flight"):
            with open(os.path.join(self.case_dir, path)) as f:
                for name, value in re.findall(r"^variable\s+(\w+)\s+index\s+(\S+)", f.read(), re.M):
                    if name not in SET_BY_RUN_CASE and not value.startswith(("$", '"')):
                        self.assertIsNone(variable_problem(name, value, self.case_dir, known), f"{path}: {name}")

    def test_bounds_and_whole_numbers(self):
        known = script_variables(self.case_dir)
        self.assertIsNone(variable_problem("valve_duration", "0.1", self.case_dir, known))
        self.assertIn("above 0", variable_problem("valve_duration", "0", self.case_dir, known))
        self.assertIn("whole number", variable_problem("template_ntry", "2.5", self.case_dir, known))
        self.assertIn("expected", variable_problem("camera_noise", "inf", self.case_dir, known))


class ResumedVariables(unittest.TestCase):
    def test_a_run_keeps_its_own_settings_and_reads_the_checkpoint(self):
        recorded = dict(material="peppercorns", t_end="4.5", fork="read", fork_file="/r/base-fork/3/fork.restart")
        self.assertEqual(resumed_variables(recorded, {}, "/r/base/3/checkpoint.1.restart"),
                         dict(material="peppercorns", t_end="4.5", fork="resume",
                              fork_file="/r/base/3/checkpoint.1.restart"))

    def test_a_given_t_end_replaces_the_recorded_one(self):
        self.assertEqual(resumed_variables(dict(t_end="4.5"), dict(t_end="6"), "c")["t_end"], "6")

    def test_a_run_to_in_sorters_own_t_end_keeps_it(self):
        # The base case sets no t_end (in.sorter's default): its resume failed with a KeyError.
        self.assertNotIn("t_end", resumed_variables(dict(material="peppercorns"), {}, "c"))


if __name__ == "__main__":
    unittest.main()
