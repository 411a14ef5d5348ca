#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The scipy side of sorter-bench-tracker's assignment benchmark.

usage: scipy_assignment.py REPEATS N FILE...
Each FILE holds an N x N row-major float64 cost matrix. For every file, prints one line
"best_seconds optimal_cost": the fastest of REPEATS calls of
scipy.optimize.linear_sum_assignment (only the call is timed) and the cost it found.
"""
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment


def main():
    repeats, n = int(sys.argv[1]), int(sys.argv[2])
    for path in sys.argv[3:]:
        costs = np.fromfile(path, dtype=np.float64).reshape(n, n)
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            rows, cols = linear_sum_assignment(costs)
            best = min(best, time.perf_counter() - start)
        print(f"{best:.9f} {costs[rows, cols].sum():.17g}", flush=True)


if __name__ == "__main__":
    main()
