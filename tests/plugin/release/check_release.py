#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/departures and fix sorter/release (their example: a belt stage and a
flight stage of the same clumps).

stages     every body that passed x = 0.01 in the belt stage is released once in the flight stage,
           at its departure step; its crossing of x = 0.075 there is the belt stage's (time,
           position, velocity within 1e-9), and so is every sphere of it in the dumps after its
           release (within 1e-9 m): it entered in its recorded orientation and spin (the bodies
           leave the belt spinning at tens of rad/s in random orientations, so a wrong orientation or
           spin would move spheres by millimetres). With --np 2: the same files as on one rank.
contacts   bodies that touch at the departure plane (in.contacts): one pushed across it by the next is
           held back until they part; a body that the next one catches soon after it departed
           departs again (its departure is retracted); every body's flight stage is then the first
           stage's to 1e-9. With settle 0 the caught body's contact is listed in the contacts file
           (and its flight stage does differ), with hold_max 0 the pushed body's too. With --np 2:
           the same files as on one rank.
bad_input  wrong arguments and records stop with an error that names the style, file and line"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scene_runner as sr  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "examples", "release")
OUTPUTS = ("departures.csv", "belt-crossings.csv", "flight-crossings.csv", "release.csv")
TOLERANCE = 1e-9


def read_dump(path):
    """{step: {body: [(x, y, z) of its spheres in atom-id order]}} of a custom dump id mol type x y z."""
    frames, step = {}, None
    with open(path) as f:
        lines = iter(f.read().splitlines())
    for line in lines:
        if line.startswith("ITEM: TIMESTEP"):
            step = int(next(lines))
            frames[step] = {}
        elif line.startswith("ITEM: ATOMS"):
            continue
        elif line.startswith("ITEM:"):
            continue
        elif step is not None and len(line.split()) == 6:
            atom, body, _, x, y, z = line.split()
            frames[step].setdefault(int(body), []).append((int(atom), float(x), float(y), float(z)))
    return {s: {b: [p[1:] for p in sorted(spheres)] for b, spheres in bodies.items()} for s, bodies in frames.items()}


def check_stages(run_dir):
    departures = {int(r["id"]): r for r in sr.read_csv(os.path.join(run_dir, "departures.csv"))}
    released = sr.read_csv(os.path.join(run_dir, "release.csv"))
    source = {int(r["id"]): int(r["source_id"]) for r in released}
    sr.check(len(departures) >= 10, "only %d bodies departed: the scene changed" % len(departures))
    sr.check(sorted(source.values()) == sorted(departures), "released %s, departed %s" %
             (sorted(source.values()), sorted(departures)))
    for r in released:
        sr.check(r["step"] == departures[int(r["source_id"])]["step"], "body %d released at step %d, departed at %d" %
                 (r["source_id"], r["step"], departures[int(r["source_id"])]["step"]))
    spin = max(math.sqrt(d["omegax"] ** 2 + d["omegay"] ** 2 + d["omegaz"] ** 2) for d in departures.values())
    turned = max(1.0 - abs(d["quatw"]) for d in departures.values())
    sr.check(spin > 10.0 and turned > 0.1, "the bodies depart without spin (%.1f rad/s) or turned (%.2f)" %
             (spin, turned))

    belt = {int(r["id"]): r for r in sr.read_csv(os.path.join(run_dir, "belt-crossings.csv")) if r["direction"] == 1}
    flight = {int(r["id"]): r for r in sr.read_csv(os.path.join(run_dir, "flight-crossings.csv"))
              if r["direction"] == 1}
    sr.check(sorted(source[b] for b in flight) == sorted(belt), "the stages' bodies crossing x = 0.075 differ")
    worst = 0.0
    for body, f in flight.items():
        b = belt[source[body]]
        for column in ("t", "x", "y", "z", "vx", "vy", "vz"):
            worst = max(worst, abs(f[column] - b[column]))
            sr.check(abs(f[column] - b[column]) <= TOLERANCE, "body %d at x = 0.075: %s %.12g in the flight stage, "
                     "%.12g in the belt stage" % (source[body], column, f[column], b[column]))

    belt_dump = read_dump(os.path.join(run_dir, "belt-spheres.dump"))
    flight_dump = read_dump(os.path.join(run_dir, "flight-spheres.dump"))
    compared = 0
    for step, bodies in flight_dump.items():
        for body, spheres in bodies.items():
            original = belt_dump[step][source[body]]
            sr.check(len(original) == len(spheres), "body %d: %d spheres, %d in the belt stage" %
                     (source[body], len(spheres), len(original)))
            for p, q in zip(spheres, original):
                distance = math.dist(p, q)
                worst = max(worst, distance)
                sr.check(distance <= TOLERANCE, "body %d at step %d: a sphere %.3e m from where it is in the belt "
                         "stage" % (source[body], step, distance))
            compared += 1
    sr.check(compared >= 20, "only %d body snapshots to compare" % compared)
    print("%d bodies released; %d snapshots of their spheres and every crossing of x = 0.075 agree within %.1e"
          " (largest difference %.1e); fastest spin at departure %.1f rad/s" %
          (len(source), compared, TOLERANCE, worst, spin))


def check_example(args):
    run_dir, _ = sr.run_scene(args, EXAMPLE, "in.release", "np%d" % args.np, np=args.np, files=("belt.stl",))
    check_stages(run_dir)
    if args.np > 1:
        sr.compare_with_serial(args, run_dir, OUTPUTS, lambda: sr.run_scene(
            args, EXAMPLE, "in.release", "np1", files=("belt.stl",))[0])


# in.contacts' bodies at step 100, (x, y, vx): 1 ahead of 2, which closes in and pushes it across
# x = 0; 3 past the plane, caught by the faster 4 while 4 is still behind it; 5 alone.
CONTACT_BODIES = {1: (-0.0002, 0.0, 0.3), 2: (-0.0043, 0.0, 0.5), 3: (0.0005, 0.015, 0.1), 4: (-0.0038, 0.015, 1.0),
                  5: (-0.001, -0.015, 0.5)}


def contact_run(args, name, stage, record=None, np=1, hold_max=None, settle=None):
    variables = {"stage": stage}
    if record:
        variables["record"] = record
    if hold_max is not None:
        variables["hold_max"] = hold_max
    if settle is not None:
        variables["settle"] = settle
    return sr.run_scene(args, HERE, "in.contacts", name, np=np, variables=variables)[0]


def contact_record(args):
    """The bodies of CONTACT_BODIES as a departure record, with the template's mass from a probe run."""
    probe = sr.read_csv(os.path.join(contact_run(args, "probe", 0), "departures.csv"))[0]
    with open(os.path.join(args.workdir, "bodies.csv"), "w") as f:
        f.write(GOOD)
        for body, (x, y, vx) in CONTACT_BODIES.items():
            f.write("%d,100,0.001,%d,%d,0,%s,%r,%r,0,%r,0,0,0,0,0,0,0,0,1,0,0,0\n" %
                    (body, probe["clump_type"], probe["type"], repr(probe["mass"]), x, y, vx))
    return os.path.join(args.workdir, "bodies.csv")


def source_ids(run_dir):
    """{body tag of the run: its id in the record it released} (tags depend on the ranks)."""
    return {int(r["id"]): int(r["source_id"]) for r in sr.read_csv(os.path.join(run_dir, "release.csv"))}


def by_source(run_dir, name):
    source = source_ids(run_dir)
    return {source[int(r["id"])]: r for r in sr.read_csv(os.path.join(run_dir, name)) if r["direction"] == 1}


def departures_and_contacts(run_dir):
    """The run's departures by record id, and its late contacts as pairs of record ids."""
    source = source_ids(run_dir)
    departures = {source[int(r["id"])]: r for r in sr.read_csv(os.path.join(run_dir, "departures.csv"))}
    contacts = sorted((source[int(r["id"])], source[int(r["other_id"])])
                      for r in sr.read_csv(os.path.join(run_dir, "contacts.csv")))
    return departures, contacts


def reproduced(first, second, bodies):
    """Problems of the bodies whose crossings of x = 0.02 differ between the two stages."""
    to_record = source_ids(first)
    belt = by_source(first, "first-crossings.csv")
    flight = {to_record[tag]: r for tag, r in by_source(second, "second-crossings.csv").items()}
    return ["body %d at x = 0.02: %s" % (body, "missing" if body not in flight else
            ", ".join("%s %.12g in the second stage, %.12g in the first" % (c, flight[body][c], belt[body][c])
                      for c in ("t", "y", "z", "vx", "vy", "vz") if abs(flight[body][c] - belt[body][c]) > TOLERANCE))
            for body in bodies if body not in flight or any(abs(flight[body][c] - belt[body][c]) > TOLERANCE
                                                            for c in ("t", "y", "z", "vx", "vy", "vz"))]


def check_contacts(args):
    record = contact_record(args)
    first = contact_run(args, "np%d" % args.np, 1, record, np=args.np)
    departures, contacts = departures_and_contacts(first)
    sr.check(sorted(departures) == [1, 2, 3, 4, 5], "departed: %s" % sorted(departures))
    pushed, caught = departures[1], departures[3]
    sr.check(pushed["x"] > 2 * pushed["vx"] * 1e-5 and departures[2]["step"] > pushed["step"],
             "body 1 departed at x = %.3g m, step %d (body 2 at step %d): it was not held while 2 pushed it" %
             (pushed["x"], pushed["step"], departures[2]["step"]))
    sr.check(caught["step"] > 134 and contacts == [],
             "body 3 departed at step %d, late contacts %s: its departure at step 101 was not retracted when body 4 "
             "caught it at step 134" % (caught["step"], contacts))
    second = contact_run(args, "second%d" % args.np, 2, os.path.join(first, "departures.csv"))
    problems = reproduced(first, second, (1, 2, 3, 4, 5))
    sr.check(not problems, "; ".join(problems))

    settled = contact_run(args, "settle0-np%d" % args.np, 1, record, np=args.np, settle=0)
    at_once, listed = departures_and_contacts(settled)
    sr.check(at_once[3]["step"] == 101 and listed == [(3, 4)],
             "settle 0: body 3 departed at step %d, late contacts %s" % (at_once[3]["step"], listed))
    unsettled = contact_run(args, "settle0-second%d" % args.np, 2, os.path.join(settled, "departures.csv"))
    sr.check(len(reproduced(settled, unsettled, (3,))) == 1, "settle 0: body 3's flight is the first stage's "
             "although body 4 hit it after its departure")

    crossing = contact_run(args, "hold0-np%d" % args.np, 1, record, np=args.np, hold_max=0)
    forced, listed = departures_and_contacts(crossing)
    sr.check(forced[1]["x"] <= forced[1]["vx"] * 1e-5 and listed == [(1, 2), (3, 4)],
             "hold_max 0: body 1 departed at x = %.3g m, late contacts %s" % (forced[1]["x"], listed))
    print("body 1 held %d steps while body 2 pushed it, body 3's departure retracted when body 4 caught it: every "
          "body crosses x = 0.02 in the second stage as in the first; settle 0 and hold_max 0 list those contacts" %
          (pushed["step"] - forced[1]["step"]))
    if args.np > 1:  # the same records as on one rank, up to the body tags, which depend on the ranks
        serial = args.serial_dir or contact_run(args, "np1", 1, record)
        without_tags = lambda rows: {k: {c: v for c, v in r.items() if c != "id"} for k, r in rows.items()}
        serial_departures, serial_contacts = departures_and_contacts(serial)
        sr.check(without_tags(serial_departures) == without_tags(departures) and serial_contacts == contacts,
                 "departures or contacts differ between np1 and np%d" % args.np)
        sr.check(without_tags(by_source(serial, "first-crossings.csv")) == without_tags(by_source(first, "first-crossings.csv")),
                 "crossings differ between np1 and np%d" % args.np)
        print("np1 and np%d: the same departures, contacts and crossings" % args.np)


GOOD = ("id,step,t,clump_type,type,color,mass,x,y,z,vx,vy,vz,omegax,omegay,omegaz,angmomx,angmomy,angmomz,"
        "quatw,quati,quatj,quatk\n")
ROW = "%d,%d,%s,1,2,1,7.1488329999999986e-05,0.01,0,0,1,0,0,0,0,0,0,0,0,1,0,0,0\n"
RECORDS = {
    "good.csv": GOOD + ROW % (1, 100, "0.001"),
    "header.csv": "id,step,t\n" + ROW % (1, 100, "0.001"),
    "short.csv": GOOD + "1,100,0.001,1,2\n",
    "nan.csv": GOOD + (ROW % (1, 100, "0.001")).replace(",0.01,", ",nan,"),
    "order.csv": GOOD + ROW % (1, 100, "0.001") + ROW % (2, 90, "0.0009"),
    "clock.csv": GOOD + ROW % (1, 100, "0.001") + ROW % (2, 200, "0.003"),
    "type.csv": GOOD + (ROW % (1, 100, "0.001")).replace(",1,2,1,7.14", ",7,2,1,7.14"),
    "empty.csv": GOOD,
    "outside.csv": GOOD + (ROW % (1, 100, "0.001")).replace(",0.01,0,0,1,", ",0.2,0,0,1,"),
}
BAD = (
    ({}, "", "expects the keyword 'file FILE'"),
    ({}, "file missing.csv", "missing.csv: cannot read (No such file or directory)"),
    ({}, "file header.csv", "header.csv:1: expected the header of fix sorter/departures"),
    ({}, "file short.csv", "short.csv:2: 5 fields, expected 23"),
    ({}, "file nan.csv", "nan.csv:2: column 8: expected a finite number, got 'nan'"),
    ({}, "file order.csv", "order.csv:3: step 90 comes after step 100: expected rows in step order"),
    ({}, "file clock.csv", "body 2 departed at step 200, t = 0.003000 s, which is t = 0.002000 s"),
    ({}, "file empty.csv", "empty.csv: no departure in the record"),
    ({}, "file good.csv speed 3", "unknown keyword 'speed'"),
    ({}, "file outside.csv", "1 of the 1 bodies that departed at step 100 lie in no subdomain of this run"),
    ({"run": 1}, "file good.csv", "must be defined before the first run"),
    ({"bodies": 0}, "file good.csv", "releases multi-sphere bodies; define fix multisphere"),
    ({}, "file type.csv", "body 1 is of clump type 7, and no particletemplate/multisphere of this run has that type"),
)
BAD_DEPARTURES = (
    ({}, "file d.csv", "expects the plane 'x X', got 'file'"),
    ({}, "x 0.01", "expects the keyword 'file FILE'"),
    ({}, "x fast file d.csv", "x (the departure plane) expects a number, got 'fast'"),
    ({"bodies": 0}, "x 0.01 file d.csv", "records multi-sphere bodies; this scene has no fix multisphere"),
    ({}, "x 0.01 file d.csv hold_max -1", "hold_max expects a time >= 0, got '-1'"),
    ({}, "x 0.01 file d.csv settle soon", "settle expects a number, got 'soon'"),
    ({}, "x 0.01 file d.csv contacts", "contacts expects a file name"),
)


def check_bad_input(args):
    files = sr.write_files(os.path.join(args.workdir, "records"), RECORDS)
    for style, cases in (("sorter/release", BAD), ("sorter/departures", BAD_DEPARTURES)):
        for variables, arguments, expected in cases:
            sr.check_bad_arguments(args, HERE, "in.bad_arguments", style, [(arguments, expected)], files=files,
                                   variables=dict(variables, style=style))


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"stages": check_example, "contacts": check_contacts, "bad_input": check_bad_input})
