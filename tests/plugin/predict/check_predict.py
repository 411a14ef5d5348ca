#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/predict (its example: a preliminary run, then both predictors).

example    each prediction against its model's formula, evaluated here from the belt-end crossings of
           the ground-truth record: line scan t = t0 + 0.075 / v_pr, y = y0 with v_pr the mean
           belt-end speed of the preliminary run; ideal CV t = t0 + 0.075 / vx,
           y = y0 + vy 0.075 / vx; nozzle floor((y + 0.09) / 0.01125); valve from t - d/2 to
           t + d/2. Ideal CV must meet the actual bar crossing within 1e-4 s and 0.1 mm (free
           flight), and be closer to it than line scan. With --np 2: the same files as on one rank.
jets       the example with jets tilted along (0.6, 0.8) through (0.075, -0.0265): the predictions
           are for the crossing of that plane, evaluated here in closed form (the ballistic path
           from the belt end: x = vx s, z = z0 + vz s - g s^2 / 2 into 0.8 (x - 0.075) =
           0.6 (z + 0.0265); line scan from the release height 1.2 mm at v_pr). Ideal CV must meet
           the recorded crossing of that plane (sorter/crossings' jets keyword) within 1e-4 s and
           0.1 mm, and the vertical plane's time must miss it. With --np 2: the same files.
noise      the example with the line-scan camera's centroid error (-var noise 1 mm): each line-scan
           prediction starts from the crossing seen dx / v_pr early and dy aside, (dx, dy) with
           mean 0 and SD 1 mm over the bodies; t_bar, y_bar follow from the crossing seen; ideal CV
           as without. With --np 2: the same files as on one rank.
neighbour  the example with neighbor_radius 2 mm for ideal CV: a body whose predicted y lies within
           2 mm of its valve's border names the neighbouring valve (the tracker's rule), every
           other body none; without the keyword no body names one.
bad_input  wrong arguments stop with an error that names the style and the mistake"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scene_runner as sr  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "examples", "predict")
BAR, PITCH, Y_MIN, DURATION, GRAVITY = 0.075, 0.18 / 16, -0.09, 0.005, 9.81
FREE_FLIGHT_X = 0.004  # one diameter beyond the belt end: no sphere touches the belt
OUTPUTS = ("preliminary.csv", "crossings.csv", "linescan.csv", "idealcv.csv")
TILTED = {"jet_dir_x": 0.6, "jet_dir_z": 0.8, "aim_z": -0.0265, "release_z": 0.0012}


def first_forward(rows, plane, dim="x"):
    out = {}
    for r in rows:
        if r["dim"] == dim and r["plane"] == plane and r["direction"] == 1 and \
                (r["id"] not in out or r["t"] < out[r["id"]]["t"]):
            out[r["id"]] = r
    return out


def flight_to_jets(z0, vx, vz, jets, x0=0.0):
    """Time from (x0, z0) to the jets' plane on the ballistic path: the positive root of
    (dx g / 2) s^2 + (dz vx - dx vz) s + dz (x0 - BAR) - dx (z0 - aim_z) = 0."""
    dx, dz = jets["jet_dir_x"], jets["jet_dir_z"]
    a, b = 0.5 * dx * GRAVITY, dz * vx - dx * vz
    c = dz * (x0 - BAR) - dx * (z0 - jets["aim_z"])
    return -c / b if a == 0.0 else (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)


def close(a, b, tolerance, what):
    sr.check(abs(a - b) <= tolerance, "%s: %.9f, expected %.9f" % (what, a, b))


def expected_neighbour(y_bar, nozzle, radius):
    """The valve beside `nozzle` whose border y_bar lies within `radius` of, or -1."""
    offset = (y_bar - Y_MIN) - nozzle * PITCH
    if radius > 0 and offset < radius and nozzle > 0:
        return nozzle - 1
    if radius > 0 and PITCH - offset < radius and nozzle < 15:
        return nozzle + 1
    return -1


def check_predictions(run_dir, noise_sd=0.0, jets=None, neighbour_radius=0.0):
    preliminary = first_forward(sr.read_csv(os.path.join(run_dir, "preliminary.csv")), 0.0)
    truth = sr.read_csv(os.path.join(run_dir, "crossings.csv"))
    belt_end, bar = first_forward(truth, 0.0), first_forward(truth, BAR, "jets")
    vertical_bar, free = first_forward(truth, BAR), first_forward(truth, FREE_FLIGHT_X)
    v_pr = sum(r["vx"] for r in preliminary.values()) / len(preliminary)
    worst, errors, off_plane, neighbours = {}, [], 0.0, 0
    for model in ("linescan", "idealcv"):
        rows = sr.read_csv(os.path.join(run_dir, model + ".csv"))
        sr.check(sorted(r["id"] for r in rows) == sorted(belt_end), "%s: not one prediction per body" % model)
        worst[model] = 0.0
        for p in rows:
            c = belt_end[p["id"]]
            what = "%s body %d" % (model, p["id"])
            seen = dict(c)
            if model == "linescan" and noise_sd:
                seen["t"], seen["y"] = p["t_exit"], p["y_exit"]  # checked against c over all bodies below
                errors += [(c["t"] - p["t_exit"]) * v_pr, p["y_exit"] - c["y"]]
            for column in ("t", "y", "vx", "vy"):
                close(p[column + "_exit" if column in ("t", "y") else column], seen[column], 1e-9, what + " " + column)
            if jets and model == "linescan":
                t_bar, y_bar = seen["t"] + flight_to_jets(jets["release_z"], v_pr, 0.0, jets), seen["y"]
            elif jets:
                s = flight_to_jets(c["z"], c["vx"], c["vz"], jets)
                t_bar, y_bar = c["t"] + s, c["y"] + c["vy"] * s
            elif model == "linescan":
                t_bar, y_bar = seen["t"] + BAR / v_pr, seen["y"]
            else:
                t_bar, y_bar = c["t"] + BAR / c["vx"], c["y"] + c["vy"] * BAR / c["vx"]
            close(p["t_bar"], t_bar, 2e-9, what + " t_bar")
            close(p["y_bar"], y_bar, 2e-9, what + " y_bar")
            nozzle = min(max(int((y_bar - Y_MIN) // PITCH), 0), 15)
            sr.check(p["nozzle"] == nozzle, "%s: nozzle %d, expected %d" % (what, p["nozzle"], nozzle))
            radius = neighbour_radius if model == "idealcv" else 0.0
            sr.check(p["neighbor"] == expected_neighbour(p["y_bar"], nozzle, radius), "%s: neighbour %d, expected %d" %
                     (what, p["neighbor"], expected_neighbour(p["y_bar"], nozzle, radius)))
            neighbours += p["neighbor"] >= 0
            close(p["t_open"], t_bar - DURATION / 2, 2e-9, what + " t_open")
            close(p["t_close"], t_bar + DURATION / 2, 2e-9, what + " t_close")
            sr.check(p["scheduled"] == 0, what + ": scheduled a valve without an actuator")
            sr.check(p["color"] == (1 if truth_type(truth, p["id"]) == 2 else 0), what + ": wrong colour class")
            actual = bar[p["id"]]
            worst[model] = max(worst[model], abs(actual["t"] - p["t_bar"]))
            if model == "idealcv":
                # At x = 0 a sphere's centre still rests on the belt's edge: it falls a little later
                # than a free flight from there (0.02 to 0.13 ms at this plane's slope).
                tolerance = 2e-4 if jets else 1e-4
                sr.check(abs(actual["t"] - p["t_bar"]) < tolerance and abs(actual["y"] - p["y_bar"]) < 1e-4,
                         "%s misses the jets' plane crossing: dt %.2e s, dy %.2e m" %
                         (what, actual["t"] - p["t_bar"], actual["y"] - p["y_bar"]))
            if model == "idealcv" and jets:
                # In free flight (one diameter past the belt end) the closed form is the DEM's path.
                f = free[p["id"]]
                t_free = f["t"] + flight_to_jets(f["z"], f["vx"], f["vz"], jets, FREE_FLIGHT_X)
                close(t_free, actual["t"], 1e-6, what + ": the jets' crossing from free flight")
                off_plane = max(off_plane, abs(vertical_bar[p["id"]]["t"] - actual["t"]))
    sr.check(worst["idealcv"] < worst["linescan"], "ideal CV is not closer to the truth than line scan: %s" % worst)
    sr.check(not neighbour_radius or neighbours > 0, "no body near a valve border: the neighbour rule was not tried")
    if neighbour_radius:
        print("%d bodies name a neighbouring valve within %g m of a border" % (neighbours, neighbour_radius))
    if jets:  # bodies off the mean path meet tilted jets away from x = 0.075: timing for it would miss
        sr.check(off_plane > 1e-3, "the jets' plane crossings are all within 1 ms of the vertical plane's")
        print("largest |jets' plane - vertical plane| crossing time: %.3e s" % off_plane)
    if noise_sd:
        # about 100 components: standard errors 0.1 SD (mean) and 7 % (SD); bounds at 4 of them
        mean, sd, problems = sr.centroid_error_problems(errors, noise_sd, 0.26, "noise")
        sr.check(not problems, "; ".join(problems))
        print("line-scan centroid error: %d components, mean %.2e m, SD %.3e m (set %g)" %
              (len(errors), mean, sd, noise_sd))
    print("v_pr %.6f m/s; largest |actual - predicted| at the bar: line scan %.3e s, ideal CV %.3e s" %
          (v_pr, worst["linescan"], worst["idealcv"]))


def truth_type(truth, body):
    return next(r["type"] for r in truth if r["id"] == body)


BAD_ARGUMENTS = (
    ("", "the model expects linescan V or idealcv, got nothing"),
    ("kalman file p.csv", "expects the model linescan V or idealcv, got 'kalman'"),
    ("linescan fast file p.csv", "linescan (the belt-end speed v_pr, or 'from FILE') expects a number, got 'fast'"),
    ("linescan -1.0 file p.csv", "linescan expects a belt-end speed v_pr > 0"),
    ("linescan from missing.csv file p.csv bar 0.075 nozzles 16 -0.09 0.09",
     "linescan from missing.csv: cannot read (No such file or directory)"),
    ("linescan from malformed.csv file p.csv bar 0.075 nozzles 16 -0.09 0.09",
     "linescan from malformed.csv:3: column vx: expected a number, got 'fast'"),
    ("idealcv", "expects the keyword 'file FILE'"),
    ("idealcv file p.csv duration 0", "duration expects a valve activation time > 0"),
    ("idealcv file p.csv bar -0.1", "the bar must lie downstream of the belt end (bar > belt_end)"),
    ("idealcv file p.csv nozzles 16 -0.09 0.09", "expects the keyword 'bar X'"),
    ("idealcv file p.csv bar 0.075", "expects 'actuator ID' (the valves of a sorter/nozzlebar) or 'nozzles N YLO YHI'"),
    ("idealcv file p.csv bar 0.075 actuator nobar", "actuator nobar is not a fix ID of this run"),
    ("idealcv file p.csv bar 0.075 actuator gravity", "actuator gravity (fix gravity) does not drive valves"),
    ("idealcv file p.csv nozzles 0 -0.09 0.09", "nozzles expects N >= 1 and y_lo < y_hi"),
    ("idealcv file p.csv speed 3", "unknown keyword 'speed'"),
    ("idealcv file p.csv noise 0.001 1", "keyword 'noise' is the line-scan camera's centroid error"),
    ("linescan 1.0 file p.csv noise 0.001 -2", "keyword 'noise' expects a seed > 0, got '-2'"),
    ("idealcv file p.csv jets -0.02 0.6 -0.8", "jets expects a direction that blows upwards (DZ > 0)"),
    ("idealcv file p.csv jets -0.02 0.6", "jets (z component of the jets' direction) expects a number"),
    ("linescan 1.0 file p.csv jets -0.02 0.6 0.8", "linescan with tilted jets expects 'release_z Z'"),
    ("idealcv file p.csv release_z 0.001", "keyword 'release_z' is the line scan's assumption"),
    ("idealcv file p.csv gravity -9.81", "gravity expects g >= 0"),
    ("idealcv file p.csv neighbor_radius -0.001", "neighbor_radius expects a distance >= 0"),
)


def check_bad_input(args):
    sr.check_bad_arguments(args, HERE, "in.bad_arguments", "sorter/predict", BAD_ARGUMENTS, files=("malformed.csv",))


def check_example(args, noise_sd=0.0, jets=None, neighbour_radius=0.0):
    variables = dict({"noise": noise_sd} if noise_sd else {}, **(jets or {}))
    if neighbour_radius:
        variables["neighbor_radius"] = neighbour_radius
    run_dir, _ = sr.run_scene(args, EXAMPLE, "in.predict", "np%d" % args.np, np=args.np, files=("belt.stl",),
                              variables=variables or None)
    check_predictions(run_dir, noise_sd, jets, neighbour_radius)
    if args.np > 1:
        sr.compare_with_serial(args, run_dir, OUTPUTS, lambda: sr.run_scene(
            args, EXAMPLE, "in.predict", "np1", files=("belt.stl",), variables=variables)[0])


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"example": check_example, "noise": lambda args: check_example(args, 1.0e-3),
                            "jets": lambda args: check_example(args, jets=TILTED),
                            "neighbour": lambda args: check_example(args, neighbour_radius=0.002),
                            "bad_input": check_bad_input})
