#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/valves.

example    its example (examples/valves: the nozzle bar's example with its two openings read from a
           file instead of given with the keyword open) flies every body exactly as the nozzle
           bar's example does: the same dump, line for line; and the jets blew (bodies lifted).
           With --np 2 the same comparison on two ranks (fix insert/pack draws other positions on two
           ranks, so the two examples are compared on the same ranks).
bad_input  wrong arguments and malformed command files stop with an error that names the style,
           the file and the line"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scene_runner as sr  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "examples")
FIELD = os.path.join(HERE, "..", "..", "..", "openfoam-case", "jet-field", "valve_1.2bar_2mm.jet")


def dump_lines(path):
    with open(path) as f:
        return f.read().splitlines()


def check_example(args):
    field = {"field": os.path.abspath(FIELD)}
    keyword_dir, _ = sr.run_scene(args, os.path.join(EXAMPLES, "nozzlebar"), "in.nozzlebar", "keyword%d" % args.np,
                                  np=args.np, variables=field)
    file_dir, _ = sr.run_scene(args, os.path.join(EXAMPLES, "valves"), "in.valves", "np%d" % args.np, np=args.np,
                               files=("valves.csv",), variables=field)
    keyword, from_file = dump_lines(os.path.join(keyword_dir, "flight.dump")), dump_lines(os.path.join(file_dir, "flight.dump"))
    sr.check(keyword == from_file, "the openings read from the file fly the bodies otherwise than the keyword open: "
             "%d and %d dump lines" % (len(keyword), len(from_file)))
    rising = [line for line in from_file if len(line.split()) == 8 and float(line.split()[7]) > 1.0]
    sr.check(rising, "no body rises faster than 1 m/s: the jets did not blow")
    print("the file's openings fly %d dump lines as the keyword's; %d samples rise faster than 1 m/s" %
          (len(from_file), len(rising)))


FILES = {
    "good.csv": "frame,nozzle,t_open,t_close\n1,7,0.06,0.075\n",
    "header.csv": "valve,open,close\n7,0.06,0.075\n",
    "short.csv": "frame,nozzle,t_open,t_close\n1,7,0.06\n",
    "valve.csv": "frame,nozzle,t_open,t_close\n1,7.5,0.06,0.075\n",
    "order.csv": "frame,nozzle,t_open,t_close\n1,7,0.06,0.075\n2,8,0.08,0.07\n",
    "nan.csv": "frame,nozzle,t_open,t_close\n1,7,nan,0.075\n",
    "range.csv": "frame,nozzle,t_open,t_close\n1,16,0.06,0.075\n",
    "color.csv": "id,color,nozzle,t_open,t_close\n1,0,7,0.06,0.075\n2,1,8,0.06,0.075\n",
}
BAD = (
    ("actuator jet", "expects the keyword 'file FILE'"),
    ("file good.csv", "expects the keyword 'actuator FIX-ID'"),
    ("file missing.csv actuator jet", "missing.csv: cannot read (No such file or directory)"),
    ("file header.csv actuator jet", "header.csv:1: no column 'nozzle' in the header"),
    ("file short.csv actuator jet", "short.csv:2: 3 fields, expected 4"),
    ("file valve.csv actuator jet", "valve.csv:2: column nozzle: expected a valve index >= 0, got '7.5'"),
    ("file order.csv actuator jet", "order.csv:3: expected t_close >= t_open"),
    ("file nan.csv actuator jet", "nan.csv:2: column t_open: expected a finite number, got 'nan'"),
    ("file range.csv actuator jet", "valve 16 does not exist: actuator jet has 16 valves"),
    ("file good.csv actuator gravity", "actuator gravity (fix gravity) does not drive valves"),
    ("file good.csv actuator nobar", "actuator nobar is not a fix ID of this run"),
    ("file color.csv actuator jet select colour 1", "color.csv:1: no column 'colour' in the header"),
    ("file good.csv actuator jet speed 3", "unknown keyword 'speed'"),
)


def check_bad_input(args):
    files = sr.write_files(os.path.join(args.workdir, "files"), FILES)
    sr.check_bad_arguments(args, HERE, "in.bad_arguments", "sorter/valves", BAD, files=files,
                           variables={"field": os.path.abspath(FIELD)})
    # select: only the red row is opened (the run reads one opening).
    _, screen = sr.run_scene(args, HERE, "in.bad_arguments", "select", files=files,
                             variables={"field": os.path.abspath(FIELD),
                                        "arguments": "file color.csv actuator jet select color 1"})
    print("select color 1 of two rows: the run went through")


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"example": check_example, "bad_input": check_bad_input})
