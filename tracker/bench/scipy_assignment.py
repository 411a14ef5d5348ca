#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The scipy side of sorter-bench-tracker's assignment benchmark.

usage: scipy_assignment.py REPEATS N FILE...
Each FILE holds an N x N row-major float64 cost matrix. For every file, prints one line
"best_wall_seconds best_cpu_seconds optimal_cost": the fastest of REPEATS calls of
scipy.optimize.linear_sum_assignment (only the call is timed; CPU time is the thread's, which
a loaded machine disturbs less than wall time) and the cost it found.
"""
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment


def main():
    repeats, n = int(sys.argv[1]), int(sys.argv[2])
    for path in sys.argv[3:]:
        costs = np.fromfile(path, dtype=np.float64).reshape(n, n)
        best_wall = best_cpu = float("inf")
        for _ in range(repeats):
            wall, cpu = time.perf_counter(), time.thread_time()
            rows, cols = linear_sum_assignment(costs)
            best_cpu = min(best_cpu, time.thread_time() - cpu)
            best_wall = min(best_wall, time.perf_counter() - wall)
        print(f"{best_wall:.9f} {best_cpu:.9f} {costs[rows, cols].sum():.17g}", flush=True)


if __name__ == "__main__":
    main()
