# SPDX-License-Identifier: GPL-3.0-or-later
"""How the scripts find the project's programs (scripts/sorter_cases/programs.py), and the build
tree's bin/ and sorter-env.sh that make them callable by name."""
import os
import subprocess
import sys
import tempfile
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(TOP, "scripts"))
from sorter_cases.programs import known_noise_options, project_program  # noqa: E402


class ProgramRule(unittest.TestCase):
    def setUp(self):
        self.saved = {k: os.environ.pop(k, None) for k in ("SORTER_TRACKER", "SORTER_BUILD_DIR")}
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        os.environ.update({k: v for k, v in self.saved.items() if v is not None})
        self.tmp.cleanup()

    def test_variable_then_build_tree_then_path(self):
        build = self.tmp.name
        os.environ["SORTER_BUILD_DIR"] = build
        self.assertEqual(project_program("sorter-tracker"), "sorter-tracker")  # nothing built: the PATH's
        os.makedirs(os.path.join(build, "bin"))
        built = os.path.join(build, "bin", "sorter-tracker")
        with open(built, "w") as f:
            f.write("#!/bin/sh\n")
        os.chmod(built, 0o755)
        self.assertEqual(project_program("sorter-tracker"), built)
        os.environ["SORTER_TRACKER"] = "/opt/tracker"
        self.assertEqual(project_program("sorter-tracker"), "/opt/tracker")


class KnownNoise(unittest.TestCase):
    def test_a_known_camera_error_is_told_exact_centres_are_left_to_the_estimate(self):
        self.assertEqual(known_noise_options(0.0003), ["--measurement-sigma", "0.0003"])
        self.assertEqual(known_noise_options(1e-3), ["--measurement-sigma", "0.001"])
        self.assertEqual(known_noise_options(0.0), [])

    def test_run_case_passes_it_unless_the_user_gave_a_sigma(self):
        import importlib.machinery
        import types
        path = os.path.join(TOP, "scripts", "run-case")
        loader = importlib.machinery.SourceFileLoader("run_case", path)
        run_case = types.ModuleType(loader.name)
        run_case.__file__ = path
        loader.exec_module(run_case)
        args = types.SimpleNamespace(tracker_option=[("duration", "0.01")])
        self.assertEqual(run_case.tracker_options(args, {"camera_noise": "0.0003"}),
                         ["--duration", "0.01", "--measurement-sigma", "0.0003"])
        self.assertEqual(run_case.tracker_options(args, {"camera_noise": "0"}), ["--duration", "0.01"])
        told = types.SimpleNamespace(tracker_option=[("measurement-sigma", "1e-5")])
        self.assertEqual(run_case.tracker_options(told, {"camera_noise": "0.0003"}), ["--measurement-sigma", "1e-5"])


@unittest.skipUnless(os.environ.get("SORTER_TEST_BUILD_DIR"), "the build tree is named by CTest")
class BuildTree(unittest.TestCase):
    def test_sourcing_the_environment_finds_the_build_and_the_scripts(self):
        build = os.environ["SORTER_TEST_BUILD_DIR"]
        # A tracker-only build (-DSORTER_BUILD_PLUGIN=OFF) has no launcher.
        with_launcher = os.environ.get("SORTER_TEST_HAS_LAUNCHER", "1") == "1"
        programs = "sorter-tracker sorter-liggghts run-case" if with_launcher else "sorter-tracker run-case"
        found = subprocess.run(["bash", "-c", f". {build}/sorter-env.sh && command -v {programs} "
                               "&& sorter-tracker --help >/dev/null"],
                               capture_output=True, text=True, env={"PATH": "/usr/bin:/bin"})
        self.assertEqual(found.returncode, 0, found.stderr)
        paths = found.stdout.split()
        self.assertEqual(len(paths), len(programs.split()), found.stdout)
        tracker, run_case = paths[0], paths[-1]
        self.assertEqual(tracker, os.path.join(build, "bin", "sorter-tracker"))
        if with_launcher:
            self.assertEqual(paths[1], os.path.join(build, "bin", "sorter-liggghts"))
        self.assertEqual(os.path.realpath(run_case), os.path.join(TOP, "scripts", "run-case"))
        self.assertTrue(os.path.samefile(tracker, os.path.join(build, "tracker", "tracking", "sorter-tracker")))


if __name__ == "__main__":
    unittest.main()
