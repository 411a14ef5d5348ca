# SPDX-License-Identifier: GPL-3.0-or-later
"""The named cases: the paper's base case, each Table 2 variation, the demo and the
validation runs. Each maps to -var settings of cases/sorter/in.sorter plus geometry options.

Base case (Table 2's highlighted values; the extracted text has lost the highlighting, but
the table lists each column's base value in its middle row, the only reading that fits the
text: peppercorns are the base material (section 3.2) and 200 Hz is the frame rate of the
real table-sort setup (section 4.6); the rows are otherwise unsorted: 0.45, 0.30, 0.6 m).
"""
import math

from .materials import TABLE1

BASE = dict(material="peppercorns", belt_length=0.30, valve_duration=0.005,
            window_length=0.10, frame_rate=200, amplitude=0.278e-3)

# Table 2, one parameter at a time.
VARIATIONS = {
    "base": {},
    "belt-0.45": dict(belt_length=0.45),
    "belt-0.60": dict(belt_length=0.60),
    "valve-2.5ms": dict(valve_duration=0.0025),
    "valve-10ms": dict(valve_duration=0.01),
    "maize": dict(material="maize"),
    "coffee": dict(material="coffee"),
    "window-0.05": dict(window_length=0.05),
    "window-0.15": dict(window_length=0.15),
    "rate-100": dict(frame_rate=100),
    "rate-300": dict(frame_rate=300),
}

# The demo: same physics and machine, a short feeder, a small container and 1.5 g of
# peppercorns (about 55 particles) so that four runs fit in a few minutes.
DEMO = dict(batch_mass=0.0015, t_end=4.5, settle_time=0.15, overlap_every=20)
DEMO_GEOMETRY = dict(feeder_length=0.14, container_length=0.05, container_width=0.10)

# The reduced study: each Table 2 variation on the demo's machine and with the demo's number
# of bodies (about 55: 1.5 g of peppercorns, 14.5 g of maize, 5 g of coffee), as
# demo-<variation>; "demo" itself is the reduced base case. Runs stop once the machine is
# empty, so the longer t_end only lets the slower variations (0.6 m belt, coffee) finish.
REDUCED_T_END = 6.0

# Validation (paper section 4.1): mass leaving the belt for three feeder amplitudes with
# 100 g of peppercorns, no nozzle bar and no separation container.
MASSFLOW_AMPLITUDES = {"a1": 0.402e-3, "a2": 0.278e-3, "a3": 0.236e-3}


def case_settings(name):
    """(in.sorter variables, geometry options, separation wanted) of a named case."""
    if name in VARIATIONS:
        v = dict(BASE, **VARIATIONS[name])
        return v, {}, True
    if name == RECORDING:
        return dict(BASE, **recording_settings()), {}, True
    if name == "demo":
        return dict(BASE, **DEMO), dict(DEMO_GEOMETRY), True
    if name.startswith("demo-") and name[5:] in VARIATIONS and name != "demo-base":
        v = dict(BASE, **VARIATIONS[name[5:]])
        scale = TABLE1[v["material"]]["mass_g"] / TABLE1["peppercorns"]["mass_g"]
        v.update(DEMO, batch_mass=round(DEMO["batch_mass"] * scale, 6), t_end=REDUCED_T_END)
        return v, dict(DEMO_GEOMETRY), True
    if name.startswith("preliminary-"):
        # preliminary-<belt length>-<material>: no separation, flight paths recorded.
        _, length, material = name.split("-", 2)
        v = dict(BASE, belt_length=float(length), material=material, record_flight=1)
        return v, {}, False
    if name.startswith("massflow-"):
        amp = name.split("-", 1)[1]
        if amp not in MASSFLOW_AMPLITUDES:
            raise KeyError(name)
        v = dict(BASE, amplitude=MASSFLOW_AMPLITUDES[amp], batch_mass=0.1)
        return v, {}, False
    raise KeyError(name)


def hook_variables(model, separation, plugin):
    """in.sorter's hook_* variables for a run of one sorting model (none: the ground truth).

    A sorting model needs the records, the nozzle bar and its predictor or the tracker's camera.
    The ground truth, with the project's launcher (plugin), records crossings and camera frames
    for an offline replay of the tracker, the line-scan and ideal-CV openings, and each body's
    departure from the belt for flight stages (cases/sorter/in.flight), with the placed nozzle bar
    and every valve closed: its still-air drag slows the particles after the belt as in the
    sorting runs. A scene without separation stage (mass-flow, preliminary runs) has nothing to
    score: no hook.
    """
    if model != "none":
        hooks = dict(hook_crossings="on", hook_separation="on", hook_nozzlebar="on")
        if model == "tracking":
            hooks["hook_camera"] = "on"
        else:
            hooks["hook_predict"] = model
        return hooks
    if separation and plugin:
        return dict(hook_crossings="on", hook_camera="record", hook_separation="on", hook_nozzlebar="on",
                    hook_predict="record", hook_departures="on")
    return {}


def reduced_name(variation):
    """A Table 2 case's name in the reduced study: demo for the base case, else demo-<variation>."""
    return "demo" if variation == "base" else f"demo-{variation}"


def reduced_cases():
    """The reduced study: the demo and each Table 2 variation at the demo's size."""
    return [reduced_name(v) for v in VARIATIONS]


# The paper's figures 14 to 21 compare the sorting over one parameter of Table 2 at a time:
# the parameter, its axis label and how a level is written.
FACTORS = {"belt_length": ("belt length", lambda v: f"{v:.2f} m"),
           "valve_duration": ("valve opening", lambda v: f"{v * 1e3:g} ms"),
           "material": ("particle type", str),
           "window_length": ("detection window", lambda v: f"{v:.2f} m"),
           "frame_rate": ("frame rate", lambda v: f"{v:g} Hz")}


def table2_factors(reduced=False):
    """[(variable, axis label, [(case, level text), ...])] for each parameter Table 2 varies,
    with the base case among its levels, in increasing order (materials in Table 1's order).
    reduced: the reduced study's cases (demo, demo-<variation>) instead."""
    factors = []
    for variable, (label, text) in FACTORS.items():
        value = lambda name: dict(BASE, **VARIATIONS[name])[variable]  # noqa: E731
        rank = (lambda name: list(TABLE1).index(value(name))) if variable == "material" else value
        names = sorted((name for name, changed in VARIATIONS.items() if not changed or variable in changed), key=rank)
        factors.append((variable, label, [(reduced_name(n) if reduced else n, text(value(n))) for n in names]))
    return factors


# in.sorter variables that may differ between the runs sharing one fork (scripts/run-case
# --fork): where they write, when they stop and the fork mode itself; and what nothing reads
# before the first body reaches the camera window, the valves' opening time and neighbour rule, the camera's
# frame rate (its frame 0 after a fork is placed on the run's own frame times) and its
# centroid error. The camera window is compared apart: a fork serves windows up to its own.
# Checkpoints change nothing in a run's physics: a run with them continues a fork made without.
PER_RUN_VARIABLES = ("out_dir", "geometry_dir", "t_end", "fork", "fork_file", "checkpoint_every")
AFTER_WINDOW_VARIABLES = ("valve_duration", "valve_neighbor_radius", "frame_rate", "camera_noise", "camera_noise_seed")
# in.sorter variables run-case gives every run of a packing, whatever its case: the seeds and
# where the input lives. No named case sets them, so fork_home leaves them out; run-case's
# refusal compares them with the fork's record.
PACKING_VARIABLES = ("seed", "dist_seed", "case_dir")


def resumed_variables(recorded, given, checkpoint_file):
    """The in.sorter variables of a run resumed from checkpoint_file: those it ran with
    (recorded, from its run.json), a t_end given for the resume (the one setting that may
    change), and the fork mode that reads the checkpoint. A run that ran to in.sorter's own
    t_end has none in its record and keeps it so."""
    variables = dict(recorded, fork="resume", fork_file=checkpoint_file)
    if "t_end" in given:
        variables["t_end"] = given["t_end"]
    return variables


def fork_shared(name):
    """Whether in.sorter variable `name` must be the same setting in a run and its fork."""
    return (name not in PER_RUN_VARIABLES + AFTER_WINDOW_VARIABLES + ("window_length",)
            and not name.startswith("hook_"))


def same_setting(a, b):
    """Whether two values of one in.sorter variable are the same setting ("0.10" and 0.1 are)."""
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return str(a) == str(b)


def fork_home(variables, geometry, separation):
    """(case, window length) of the first named case whose fork serves a run with these
    settings, or None: the same fork_shared settings, and a camera window at least as long
    (a state with every sphere upstream of a window is upstream of any shorter one). Table
    2's camera and valve variations and the base case thus share the fork of the recording
    that serves them all (RECORDING, whose window is the longest), the reduced study's the
    demo's."""
    for name in [RECORDING] + list(VARIATIONS) + reduced_cases():
        theirs, their_geometry, their_separation = case_settings(name)
        keys = [k for k in set(theirs) | set(variables) if fork_shared(k) and k not in PACKING_VARIABLES]
        if (their_geometry == geometry and their_separation == separation
                and all(same_setting(theirs.get(k), variables.get(k)) for k in keys)
                and float(theirs["window_length"]) >= float(variables["window_length"])):
            return name, theirs["window_length"]
    return None


def home_case(name):
    """The named case whose fork serves the runs of case `name` (itself when no other's does)."""
    home = fork_home(*case_settings(name))
    return home[0] if home else name


# A ground truth opens no jet, so nothing in it reads the valves' opening time, and its camera
# acts on nothing: the recording of a shorter window, or of a frame rate dividing the recorded
# one, is a crop of it (scripts/crop-frames), byte for byte, when the flow is the same run.
CROP_VARIABLES = ("valve_duration", "window_length", "frame_rate")

# One ground truth per packing can serve every Table 2 case that differs from the base case in
# CROP_VARIABLES alone: recorded with their longest window and a frame rate that each of
# theirs divides. scripts/run-study records it where its cases would need more than one
# recording of their own (0.15 m and 300 Hz together); it is sorted by no model.
RECORDING = "base-recording"


def recording_settings():
    """The in.sorter variables RECORDING changes from the base case: the longest window of the
    cases it serves and the least common multiple of their frame rates (100, 200, 300 Hz:
    600 Hz)."""
    served = [dict(BASE, **changed) for changed in VARIATIONS.values() if set(changed) <= set(CROP_VARIABLES)]
    return dict(window_length=max(v["window_length"] for v in served),
                frame_rate=math.lcm(*(int(v["frame_rate"]) for v in served)))


def divides(rate, recorded_rate, tolerance=1e-9):
    """Whether recorded_rate is a whole multiple of rate (to `tolerance` in their ratio)."""
    ratio = float(recorded_rate) / float(rate)
    return abs(ratio - round(ratio)) < tolerance


def ground_truth_source(name, candidates, forked):
    """The first of `candidates` (named cases) whose ground truth, cropped to this case's window
    and frame rate, is this case's, or None: every in.sorter setting but CROP_VARIABLES the
    same (t_end too), the same geometry, a window at least as long, a frame rate that this
    case's divides, and the same start: with forks (`forked`), the same fork_home."""
    mine, geometry, separation = case_settings(name)
    for other in candidates:
        theirs, their_geometry, their_separation = case_settings(other)
        keys = (set(mine) | set(theirs)) - set(CROP_VARIABLES)
        if (other != name and their_geometry == geometry and their_separation == separation
                and all(same_setting(mine.get(k), theirs.get(k)) for k in keys)
                and float(theirs["window_length"]) >= float(mine["window_length"])
                and divides(mine["frame_rate"], theirs["frame_rate"])
                and (not forked or home_case(other) == home_case(name))):
            return other
    return None


def case_names():
    return (list(VARIATIONS) + [RECORDING] + reduced_cases() + [f"massflow-{a}" for a in MASSFLOW_AMPLITUDES]
            + ["preliminary-<L>-<material>"])
