# SPDX-License-Identifier: GPL-3.0-or-later
"""The CPU time of a running process tree (sorter_cases.processes) against the operating
system's own accounting of the same processes once they have ended, and run-case keeping it in
run.json as a run goes, so that a part killed outright still has its CPU time."""
import importlib.machinery
import json
import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
import types
import unittest

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(TOP, "scripts"))
from sorter_cases.processes import descendants, tree_cpu  # noqa: E402
from sorter_cases.records import recorded_cpu  # noqa: E402

# Burns `seconds` of its own CPU (after a child that burns as much and is waited for, given a
# program for it), says "burnt" and waits for its standard input to close.
BURN = """
import subprocess, sys, time
def burn(seconds):
    start = time.process_time()
    while time.process_time() - start < seconds:
        pass
seconds = float(sys.argv[1])
if len(sys.argv) > 2:
    subprocess.run([sys.executable, "-c", sys.argv[2], sys.argv[1]], stdin=subprocess.DEVNULL, check=True)
burn(seconds)
print("burnt", flush=True)
sys.stdin.read()
"""


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


class TreeCpu(unittest.TestCase):
    def test_a_tree_of_two_generations_against_their_accounting_once_ended(self):
        before = children_cpu()
        tree = subprocess.Popen([sys.executable, "-c", BURN, "0.4", BURN], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, text=True)
        self.assertEqual(tree.stdout.readline().strip(), "burnt")  # the grandchild's burnt and waited for
        self.assertEqual(tree.stdout.readline().strip(), "burnt")
        running = tree_cpu(tree.pid)
        tree.communicate("")
        ended = children_cpu() - before
        # Both burnt 0.4 s; the interpreters' start-up adds some. What the tree spent after the
        # sample (closing its input, exiting) is a few milliseconds.
        self.assertGreater(running, 0.8)
        self.assertAlmostEqual(running, ended, delta=0.05)

    def test_descendants_of_a_process_without_children_and_of_one_gone(self):
        self.assertEqual(descendants(os.getpid())[0], os.getpid())
        gone = subprocess.Popen([sys.executable, "-c", "pass"])
        gone.wait()
        self.assertEqual(tree_cpu(gone.pid), 0.0)


def load_run_case():
    path = os.path.join(TOP, "scripts", "run-case")
    loader = importlib.machinery.SourceFileLoader("run_case", path)
    module = types.ModuleType(loader.name)
    module.__file__ = path
    loader.exec_module(module)
    return module


class RunRecordCpu(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run_case = load_run_case()

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_killed_part_keeps_the_cpu_time_sampled_before_it_was_killed(self):
        out = self.tmp.name
        record = dict(status="running", wall_time_s=None, cpu_time_s=None, variables=dict(fork="read", fork_file="f"))
        victim = subprocess.Popen([sys.executable, "-c", BURN, "0.6"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                  text=True)
        done = threading.Event()
        sampler = threading.Thread(target=self.run_case.sample_cpu,
                                   args=(record, out, [victim], self.run_case.children_cpu(), done, 0.05))
        sampler.start()
        self.assertEqual(victim.stdout.readline().strip(), "burnt")
        time.sleep(0.2)  # a sample or more after the burn
        with open(os.path.join(out, "run.json")) as f:
            sampled = json.load(f)["cpu_time_s_so_far"]
        victim.kill()
        victim.wait()
        done.set()
        sampler.join()
        self.assertGreaterEqual(sampled, 0.6)  # rounded to 0.1 s
        self.assertLess(sampled, 2.0)
        # The next part: the killed one counts with its sampled CPU, and says so.
        (part,) = self.run_case.set_aside_stopped_part(out, json.load(open(os.path.join(out, "run.json"))), 100, 0.5)
        self.assertEqual((part["status"], part["cpu_time_s"], part["cpu_time_s_sampled"], part["fork"]),
                         ("killed", sampled, True, "read"))
        self.assertEqual(recorded_cpu(dict(cpu_time_s=10.0, parts=[part])), (10.0 + sampled, True))


if __name__ == "__main__":
    unittest.main()
