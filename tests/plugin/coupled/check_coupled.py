#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The coupled scene: LIGGGHTS (sorter/camera + sorter/nozzlebar) and the real sorter-tracker.

Runs in.coupled against `sorter-tracker serve`, serial, and with --np 2 also on 2 ranks (the
ranks split the belt at y = 0, so both see red and blue spheres), and checks:
  - both programs end cleanly; the exchange is complete (every frame answered, `end` written);
  - the tracker commanded exactly the valves of the red spheres, each opening bracketing the
    time its red sphere crossed the bar;
  - every blue sphere flies on: it crosses x = 0.12 m within 3 mm of the free-flight parabola
    from its belt-end crossing (still-air drag moves it about 0.6 mm);
  - every red sphere is ejected: blown upwards at the bar, it never comes near that parabola;
  - (--np 2) serial and 2-rank runs give byte-identical frames and answers.
"""
import argparse
import csv
import math
import pathlib
import shutil
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "camera"))
sys.path.insert(0, str(HERE.parent / "nozzlebar"))
import check_camera  # noqa: E402  (runner and checks shared with the camera's scene tests)
import jet_fields  # noqa: E402  (the analytic four-outlet jet of the nozzle-bar tests)
from check_camera import check, finish  # noqa: E402

GRAVITY = 9.81
PITCH = 0.18 / 16
RED_VALVES = {3, 8, 12}
BLUE_VALVES = {1, 5, 8, 10, 14}  # valve 8 also carries a blue sphere, 27 ms behind the red one
CHECK_PLANE = 0.12
BAR_X = 0.075


def valve_of(y):
    return min(15, max(0, math.floor((y + 0.09) / PITCH)))


def run(runner, tracker, ranks):
    folder = runner.fresh(f"np{ranks}")
    for name in ("in.coupled", "belt.stl"):
        shutil.copy(HERE / name, folder)
    jet_fields.round_jet(str(folder / "round_jet.jet"))
    # in.coupled's scene: vertical jets at the bar, 16 valves across y in [-0.09, 0.09], the belt
    # end at x = 0 (where the window ends), spheres released on the belt's plane, a 1.1 m/s belt.
    scene = ["--bar-x", str(BAR_X), "--aim-z", "0", "--jet-dir-x", "0", "--jet-dir-z", "1", "--belt-end-x", "0",
             "--release-z", "0", "--nozzles", "16", "--y-min", "-0.09", "--y-max", "0.09", "--belt-speed", "1.1"]
    serve = [tracker, "serve", "exchange", *scene, "--predictions", "predictions.csv", "--commands", "commands.csv",
             "--timeout", "30"]
    script = (folder / "in.coupled").read_text().replace("${exchange}", "exchange").replace("${field}",
                                                                                            "round_jet.jet")
    result, tracker_status, tracker_output = runner.liggghts_with(serve, folder, script, ranks=ranks)
    check(result.returncode == 0, f"np{ranks}: LIGGGHTS failed:\n{result.stdout[-3000:]}")
    check(tracker_status == 0, f"np{ranks}: sorter-tracker exited {tracker_status}:\n{tracker_output[-2000:]}")
    print(f"np{ranks}: LIGGGHTS {result.seconds:.1f} s; tracker: {tracker_output.strip()}")
    return folder, result


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_sort(folder, result, ranks):
    tag = f"np{ranks}"
    exchange = folder / "exchange"
    frames = sorted(exchange.glob("frame_*.txt"))
    answers = sorted(exchange.glob("nozzles_*.txt"))
    check(len(frames) == 61 and len(answers) == len(frames) and (exchange / "end").is_file(),
          f"{tag}: {len(frames)} frames, {len(answers)} answers, end marker {(exchange / 'end').is_file()}")

    crossings = read_rows(folder / "crossings.csv")
    by_body = {}
    for row in crossings:
        by_body.setdefault(int(row["id"]), {})[float(row["plane"])] = row
    commands = read_rows(folder / "commands.csv") if (folder / "commands.csv").is_file() else []
    commanded = sorted(int(c["nozzle"]) for c in commands)
    check(commanded == sorted(RED_VALVES), f"{tag}: commands for valves {commanded}, red spheres are in {RED_VALVES}")
    check(f"{len(commands)} valve commands received" in result.stdout,
          f"{tag}: the camera does not report {len(commands)} valve commands received")

    reds = blues = 0
    for ident, planes in sorted(by_body.items()):
        start = planes.get(0.0)
        if not check(start is not None, f"{tag}: sphere {ident} never left the belt"):
            continue
        colour, y = int(start["color"]), float(start["y"])
        t0, z0, vx0, vz0 = (float(start[k]) for k in ("t", "z", "vx", "vz"))
        t_free = CHECK_PLANE / vx0
        z_free = z0 + vz0 * t_free - 0.5 * GRAVITY * t_free ** 2
        late = planes.get(CHECK_PLANE)
        bar = planes.get(BAR_X)
        if colour == 0:
            blues += 1
            check(valve_of(y) in BLUE_VALVES, f"{tag}: scene: blue sphere {ident} in valve {valve_of(y)}")
            check(late is not None and abs(float(late["z"]) - z_free) <= 3e-3,
                  f"{tag}: blue sphere {ident} was deflected: z at x = {CHECK_PLANE} is "
                  f"{late['z'] if late else 'never reached'}, free flight {z_free:.4f}")
        else:
            reds += 1
            check(valve_of(y) in RED_VALVES, f"{tag}: scene: red sphere {ident} in valve {valve_of(y)}")
            check(late is None or abs(float(late["z"]) - z_free) > 0.02,
                  f"{tag}: red sphere {ident} was not ejected: z at x = {CHECK_PLANE} is {late and late['z']}, "
                  f"free flight {z_free:.4f}")
            if check(bar is not None, f"{tag}: red sphere {ident} never reached the bar"):
                t_bar = float(bar["t"])
                check(float(bar["vz"]) > 5.0, f"{tag}: red sphere {ident} crossed the bar at vz {bar['vz']} m/s")
                mine = [c for c in commands if int(c["nozzle"]) == valve_of(y)]
                check(any(float(c["t_open"]) <= t_bar <= float(c["t_close"]) for c in mine),
                      f"{tag}: red sphere {ident} crossed the bar at t = {t_bar}, valve {valve_of(y)} opened "
                      f"{[(c['t_open'], c['t_close']) for c in mine]}")
    check(reds == 3 and blues == 5, f"{tag}: {reds} red and {blues} blue spheres left the belt, expected 3 and 5")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--launcher", required=True)
    parser.add_argument("--tracker", required=True, help="sorter-tracker")
    parser.add_argument("--mpiexec", default="mpirun")
    parser.add_argument("--work", required=True)
    parser.add_argument("--np", type=int, default=1, choices=[1, 2])
    args = parser.parse_args()
    args.responder = None
    runner = check_camera.Runner(args)
    serial, serial_result = run(runner, args.tracker, 1)
    check_sort(serial, serial_result, 1)
    if args.np == 2:
        parallel, parallel_result = run(runner, args.tracker, 2)
        check_sort(parallel, parallel_result, 2)
        for path in sorted((serial / "exchange").iterdir()):
            other = parallel / "exchange" / path.name
            check(other.is_file() and other.read_bytes() == path.read_bytes(),
                  f"{path.name} differs between 1 and 2 ranks")
    finish(f"coupled (np {args.np})")


if __name__ == "__main__":
    main()
