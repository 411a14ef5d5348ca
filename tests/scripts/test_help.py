# SPDX-License-Identifier: GPL-3.0-or-later
"""Every executable in scripts/ answers --help and -h with its usage and exit status 0, within a few
seconds and without side effects: run in an empty working directory with an empty HOME, it leaves
the working directory empty and the repository's results/ as it was."""
import os
import signal
import subprocess
import tempfile
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(TOP, "scripts")
RESULTS = os.path.join(TOP, "results")
TIMEOUT = 10  # s: a Python script that imports matplotlib needs about 1 s on a busy machine


def executables():
    """The executable files in scripts/ (not the Python packages beside them)."""
    return sorted(name for name in os.listdir(SCRIPTS)
                  if os.path.isfile(os.path.join(SCRIPTS, name)) and os.access(os.path.join(SCRIPTS, name), os.X_OK))


def results_entries():
    """{path: inode} of results/ and of what lies in it two levels deep: where run-case, run-study and
    the demo create or move a run's folder (deeper, simulations running beside the test write)."""
    entries = {}
    if os.path.isdir(RESULTS):
        entries[RESULTS] = os.stat(RESULTS).st_ino
        for name in os.listdir(RESULTS):
            path = os.path.join(RESULTS, name)
            entries[path] = os.stat(path, follow_symlinks=False).st_ino
            if os.path.isdir(path) and not os.path.islink(path):
                for inner in os.listdir(path):
                    entries[os.path.join(path, inner)] = os.stat(os.path.join(path, inner), follow_symlinks=False).st_ino
    return entries


class HelpOption(unittest.TestCase):
    def test_every_script(self):
        names = executables()
        self.assertIn("run-case", names)
        for name in names:
            for option in ("--help", "-h"):
                with self.subTest(script=name, option=option):
                    self.check(name, option)

    def check(self, name, option):
        with tempfile.TemporaryDirectory() as tmp:
            work, home = os.path.join(tmp, "work"), os.path.join(tmp, "home")
            os.makedirs(work)
            os.makedirs(home)
            # Should a script not stop at --help, these keep it away from the build, the results and the
            # package manager: what it writes then lands in the working directory (and fails the test).
            env = dict(os.environ, HOME=home, PYTHONDONTWRITEBYTECODE="1", SORTER_SKIP_APT="1",
                       SORTER_BUILD_DIR=os.path.join(work, "build"), SORTER_RESULTS=os.path.join(work, "results"))
            before = results_entries()
            process = subprocess.Popen([os.path.join(SCRIPTS, name), option], cwd=work, env=env,
                                       stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                       start_new_session=True)
            try:
                output = process.communicate(timeout=TIMEOUT)[0].decode(errors="replace")
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)  # its own session: the script and what it started
                process.communicate()
                self.fail(f"scripts/{name} {option} still running after {TIMEOUT} s")
            self.assertEqual(process.returncode, 0, f"scripts/{name} {option} exited with {process.returncode}:\n{output}")
            self.assertTrue(output.strip(), f"scripts/{name} {option} printed nothing")
            self.assertTrue("usage" in output.lower() or name in output,
                            f"scripts/{name} {option} printed neither a usage nor its name:\n{output}")
            self.assertEqual(sorted(os.listdir(work)), [], f"scripts/{name} {option} wrote into its working directory")
            after = results_entries()
            changed = sorted({path for path, _ in set(before.items()) ^ set(after.items())})
            self.assertEqual(changed, [], f"scripts/{name} {option} changed results/: {changed}")


if __name__ == "__main__":
    unittest.main()
