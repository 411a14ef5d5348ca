# SPDX-License-Identifier: GPL-3.0-or-later
"""The variables a user may set with `run-case --var NAME VALUE`: those that cases/sorter's
scripts (in.sorter, in.flight, material.liggghts, the hooks) define with `variable NAME index`,
less those run-case sets itself, each checked against its type and range before anything
runs, so that a typing error is a clear message instead of a LIGGGHTS run with a default."""
import glob
import math
import os
import re

DEFINITION = re.compile(r"^variable\s+(\w+)\s+index\b")

# Set by run-case from its own options: a --var would be overwritten or contradict them.
SET_BY_RUN_CASE = {"seed": "--seed", "dist_seed": "--seed", "case_dir": "the repository", "geometry_dir": "--geo",
                   "out_dir": "--results", "fork": "--fork", "fork_file": "--fork", "departures": "--staged",
                   "valves": "--staged and --model"}


def at_least(low, unit=""):
    return (lambda v: v >= low), f"a number >= {low:g}{unit}"


def above(low, high, unit=""):
    return (lambda v: low < v <= high), f"a number above {low:g} and at most {high:g}{unit}"


def within(low, high, unit=""):
    return (lambda v: low <= v <= high), f"a number from {low:g} to {high:g}{unit}"


# (test, what is expected) of the numeric variables; whole numbers in WHOLE. belt_length's
# range is checked with the geometry (scripts/sorter_cases/geometry.py), batch_mass against the
# container; these are the bounds of what the scripts can run at all.
NUMERIC = {
    "belt_length": (lambda v: True, "a belt length in m"),
    "valve_duration": above(0, 0.1, " s"),
    "valve_neighbor_radius": within(0, 0.05, " m"),
    "window_length": above(0, 0.6, " m"),
    "frame_rate": above(0, 1e5, " Hz"),
    "camera_noise": within(0, 0.01, " m"),
    "camera_noise_seed": at_least(1),
    "amplitude": within(0, 0.005, " m"),
    "batch_mass": within(0, 10, " kg (0: the material's batch)"),
    "t_end": above(0, 1e4, " s"),
    "settle_time": within(0, 100, " s"),
    "lift_speed": above(0, 10, " m/s"),
    "lift_height": within(0, 1, " m (0: the container's height)"),
    "template_ntry": at_least(1),
    "record_flight": within(0, 1, " (0 or 1)"),
    "dt": within(0, 1e-3, " s (0: the material's step)"),
    "skin": above(0, 0.05, " m"),
    "checkpoint_every": within(0, 1e4, " s (0: none)"),
    "sort_chunk": above(0, 10, " s"),
    "overlap_every": at_least(0),
    "binsize": above(0, 1, " m"),
    "vtk_every": above(0, 1e3, " s"),
}
WHOLE = {"camera_noise_seed", "template_ntry", "record_flight", "overlap_every"}


def script_variables(case_dir):
    """The names cases/sorter's scripts define with `variable NAME index` (what -var can set)."""
    paths = [os.path.join(case_dir, name) for name in ("in.sorter", "in.flight", "material.liggghts")]
    paths += glob.glob(os.path.join(case_dir, "hooks", "*", "*.liggghts"))
    names = set()
    for path in paths:
        with open(path) as f:
            names.update(m.group(1) for line in f if (m := DEFINITION.match(line)))
    return names


def variable_problem(name, value, case_dir, known):
    """None if `--var name value` is acceptable, else what is wrong and what was expected."""
    if name in SET_BY_RUN_CASE:
        return f"--var {name}: set by run-case itself (use {SET_BY_RUN_CASE[name]})"
    if name not in known:
        return (f"--var {name}: not a variable of cases/sorter's scripts (expected one of: "
                f"{', '.join(sorted(known - set(SET_BY_RUN_CASE)))})")
    if name.startswith("hook_"):
        hook = os.path.join(case_dir, "hooks", name[5:])
        choices = sorted(os.path.splitext(f)[0] for f in os.listdir(hook) if f.endswith(".liggghts"))
        return None if value in choices else f"--var {name} {value}: expected one of {', '.join(choices)}"
    if name not in NUMERIC:
        return None
    accepts, expected = NUMERIC[name]
    try:
        number = float(value)
    except ValueError:
        return f"--var {name} {value}: expected {expected}"
    if not math.isfinite(number) or not accepts(number) or (name in WHOLE and number != int(number)):
        return f"--var {name} {value}: expected {'a whole number: ' if name in WHOLE else ''}{expected}"
    return None
