#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of what the record fixes (sorter/crossings, predict, departures, separation and the
camera's truth file) write when the disk is full. The scene: clumps in free flight through x = 0
and 0.03 (in.records).

disk_full       each fix in turn: its file on /dev/full (the open succeeds, every write fails
                with ENOSPC), then in a file that cannot grow beyond 600 bytes (the header fits,
                rows fail with EFBIG, limit_file_size.py). The run must stop with a non-zero status
                and one error that names the fix, the file and the reason.
With --np 2 the bodies cross the boundary between the ranks' subdomains at x = 0."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
import scene_runner as sr  # noqa: E402

# style: (fix command with its file, the file's name)
RECORDS = {
    "crossings": ("fix crossings all sorter/crossings x 0.0 0.03 file {}", "crossings.csv"),
    "predict": ("fix predict all sorter/predict idealcv file {} bar 0.03", "predictions.csv"),
    "departures": ("fix departures all sorter/departures x 0.0 file {}", "departures.csv"),
    "separation": ("fix separation all sorter/separation file {} splitter 0.03 0 0 1 0 0 catch_z -0.04",
                   "separation.csv"),
    "camera": ("fix camera all sorter/camera exchange exchange mode record rate 200 window -0.06 0.06 -0.05 0.05 "
               "truth {}", "truth.csv"),
}
LIMIT = 600  # bytes: above every header and frame file, below what each record grows to


def inputs(args, name, records):
    """The include file of in.records, in a directory that run_scene does not recreate."""
    texts = {"records.txt": "".join(line + "\n" for line in records)}
    return tuple(sr.write_files(os.path.join(args.workdir, "inputs", name), texts))


def run(args, name, records, steps, **options):
    return sr.run_scene(args, HERE, "in.records", name, np=args.np, files=inputs(args, name, records),
                        variables=dict(records="records.txt", steps=steps), **options)


def only_error(screen, run_name):
    errors = [line for line in screen.splitlines() if line.startswith("ERROR")]
    sr.check(len(errors) == 1, "%s: expected one error, got %s" % (run_name, errors))
    return errors[0]


def check_disk_full(args):
    for style, (command, name) in RECORDS.items():
        prefix = "Fix sorter/" + style
        for path, limit, reason in (("/dev/full", None, "No space left on device"),
                                    (name, LIMIT, "File too large")):
            run_name = "%s_%s" % (style, "dev_full" if limit is None else "limit")
            _, screen = run(args, run_name, [command.format(path)], 6000, expect_failure=True, file_size_limit=limit)
            error = only_error(screen, run_name)
            sr.check(prefix in error and ("cannot write %s" % path) in error and reason in error,
                     "%s: expected the error to name %s, %s and '%s', got %s" % (run_name, prefix, path, reason, error))
            print("%-22s -> %s" % (run_name, error))


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"disk_full": check_disk_full})
