#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of what the record fixes (sorter/crossings, predict, departures, separation and the
camera's truth file) write when the disk is full or the run stops on an error. The scene:
clumps in free flight through x = 0 and 0.03 (in.records).

disk_full       each fix in turn: its file on /dev/full (the open succeeds, every write fails
                with ENOSPC), then in a file that cannot grow beyond 600 bytes (the header fits,
                rows fail with EFBIG, limit_file_size.py). The run must stop with a non-zero status
                and one error that names the fix, the file and the reason.
error_exit      all fixes with their default flush; at step 3900, between two flushes, a thermo
                variable divides by zero (LIGGGHTS' Error::all). Every file must hold exactly the
                rows of the same run stopped without an error at that step, end with the marker
                '# ended early: the run stopped on an error at step 3900 (...)', and still be read
                by the evaluation's reader (scripts/sorter_eval/tables.py, read_table).
camera_timeout  the case of the issue: a lock-step camera whose tracker never answers times out
                at its first frame (t = 0.0345 s, the plugin's own Error::all); every crossing
                made before is in the file, which ends with the marker.
abort           a clump enters a nozzle bar that has no shape for it: Error::one, which aborts MPI
                (one rank only: on several ranks the aborting rank cannot gather the others' rows).
checkpoint      all fixes; a run writes a checkpoint at step 3000 (t = 0.03 s, while the clumps
                cross x = 0, some departures still provisional) and goes on to step 7000, as a run
                killed after its checkpoint leaves its files; in.continue then continues it from the
                checkpoint to step 10000 in the same directory. Every record must be that of the same run made
                in one go: the rows up to the checkpoint byte for byte, the rest to 1e-9 (granular
                restarts need not be bit-exact), nothing that the first run wrote after its
                checkpoint left over, no row twice, the frames numbered on without a gap.
With --np 2 the bodies cross the boundary between the ranks' subdomains at x = 0."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "scripts"))
import scene_runner as sr  # noqa: E402
from continued_records import continued_frames_problems, continued_record_problems  # noqa: E402
from sorter_eval.tables import read_table  # noqa: E402

# style: (fix command with its file, the file's name)
RECORDS = {
    "crossings": ("fix crossings all sorter/crossings x 0.0 0.03 file {}", "crossings.csv"),
    "predict": ("fix predict all sorter/predict idealcv file {} bar 0.03 nozzles 1 -0.05 0.05", "predictions.csv"),
    "departures": ("fix departures all sorter/departures x 0.0 file {}", "departures.csv"),
    "separation": ("fix separation all sorter/separation file {} splitter 0.03 0 0 1 0 0 catch_z -0.04",
                   "separation.csv"),
    "camera": ("fix camera all sorter/camera exchange exchange mode record rate 200 window -0.06 0.06 -0.05 0.05 "
               "truth {}", "truth.csv"),
}
LIMIT = 600  # bytes: above every header and frame file, below what each record grows to
NO_ERROR = 1000000000
ERROR_STEP = 3900  # a thermo step; rows of steps 3001 to 3900 are held, the last flush was at step 3000
MARKER = "# ended early: the run stopped on an error at step "
FIELD = "format sorter-jet-field 1\nspacing 0.01\norigin -0.05 -0.005 -0.05\nsize 10 1 10\ncells 1\n0 0 0 0 0 0\n"
# One valve whose still air fills x in (0.005, 0.015]: a clump gets there from t = 0.029 s.
NOZZLE_BAR = "fix jet all sorter/nozzlebar field field.jet origin 0.01 -0.05 0 direction 0 0 1 pitch 0.1 valves 1\n"
CAMERA_WITHOUT_TRACKER = ("fix camera all sorter/camera exchange exchange rate 200 start 0.0345 timeout 0.3 "
                          "window -0.06 0.06 -0.05 0.05\n")


def inputs(args, name, records, before_bodies="# none\n"):
    """The include files of in.records, in a directory that run_scene does not recreate."""
    texts = {"records.txt": "".join(line + "\n" for line in records), "before_bodies.txt": before_bodies,
             "field.jet": FIELD}
    return tuple(sr.write_files(os.path.join(args.workdir, "inputs", name), texts))


def run(args, name, records, steps, error_step=NO_ERROR, before_bodies="# none\n", checkpoint_step=0, **options):
    return sr.run_scene(args, HERE, "in.records", name, np=options.pop("np", args.np),
                        files=inputs(args, name, records, before_bodies),
                        variables=dict(before_bodies="before_bodies.txt", records="records.txt",
                                       error_step=error_step, steps=steps, checkpoint_step=checkpoint_step),
                        **options)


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


def lines_of(path):
    with open(path) as f:
        return f.read().splitlines()


def check_ended_early(path, step):
    """The rows of an ended-early record (header excepted), after checking its marker and that the
    evaluation's reader takes it."""
    lines = lines_of(path)
    sr.check(len(lines) > 1 and lines[-1].startswith(MARKER + "%d " % step),
             "%s: expected the last line '%s%d (...)', got %s" % (path, MARKER, step, lines[-1:]))
    read_table(path, lines[0].split(","))
    return lines[1:-1]


def held_rows_check(reference_dir, run_dir, step):
    """Every record file of run_dir against the same file of the run stopped normally at `step`."""
    for _, name in RECORDS.values():
        expected = sorted(lines_of(os.path.join(reference_dir, name))[1:])
        found = sorted(check_ended_early(os.path.join(run_dir, name), step))
        sr.check(found == expected, "%s: %d rows, the run stopped normally at step %d has %d; first difference %s" %
                 (name, len(found), step, len(expected), [(a, b) for a, b in zip(found, expected) if a != b][:1]))
        print("%-16s %3d rows as in the run stopped normally, then the marker" % (name, len(found)))


def reference(args):
    """All records of the run stopped normally at ERROR_STEP (one rank)."""
    run_dir, _ = run(args, "reference", [c.format(n) for c, n in RECORDS.values()], ERROR_STEP, np=1)
    return run_dir


def check_error_exit(args):
    reference_dir = reference(args)
    crossings = lines_of(os.path.join(reference_dir, "crossings.csv"))[1:]
    held = [row for row in crossings if float(row.split(",")[7]) > 0.03]
    sr.check(held, "no crossing after the last flush: the scene tests nothing")
    run_dir, screen = run(args, "np%d" % args.np, [c.format(n) for c, n in RECORDS.values()], 6000,
                          error_step=ERROR_STEP, expect_failure=True)
    print(only_error(screen, "error_exit"))
    held_rows_check(reference_dir, run_dir, ERROR_STEP)


def check_crossings_before(reference_dir, run_dir):
    """The crossings file of a run stopped on an error: every crossing of the reference run up to
    the marker's time, and no other row."""
    lines = lines_of(os.path.join(run_dir, "crossings.csv"))
    marker = lines[-1]
    sr.check(marker.startswith(MARKER) and "(t = " in marker, "crossings.csv: no marker at the end, got %s" % marker)
    t_stop = float(marker.split("(t = ")[1].split()[0])
    expected = sorted(row for row in lines_of(os.path.join(reference_dir, "crossings.csv"))[1:]
                      if float(row.split(",")[7]) <= t_stop)
    found = sorted(check_ended_early(os.path.join(run_dir, "crossings.csv"), int(marker[len(MARKER):].split()[0])))
    sr.check(expected and found == expected, "crossings.csv: %d rows up to t = %g s, expected the %d of the "
             "reference run" % (len(found), t_stop, len(expected)))
    print("crossings.csv: all %d crossings up to t = %g s, then the marker: %s" % (len(found), t_stop, marker))


def check_camera_timeout(args):
    reference_dir = reference(args)
    run_dir, screen = run(args, "np%d" % args.np, [RECORDS["crossings"][0].format("crossings.csv"),
                                                   CAMERA_WITHOUT_TRACKER], 6000, expect_failure=True)
    error = only_error(screen, "camera_timeout")
    sr.check("Fix sorter/camera camera: " in error, "expected the camera's timeout, got %s" % error)
    print(error)
    check_crossings_before(reference_dir, run_dir)


def check_abort(args):
    reference_dir = reference(args)
    run_dir, screen = run(args, "np1", [RECORDS["crossings"][0].format("crossings.csv")], 6000,
                          before_bodies=NOZZLE_BAR, expect_failure=True)
    error = only_error(screen, "abort")
    sr.check("ERROR on proc 0: Fix sorter/nozzlebar jet: a clump of atom type 1" in error,
             "expected the nozzle bar's Error::one, got %s" % error)
    print(error)
    check_crossings_before(reference_dir, run_dir)


CHECKPOINT_STEP = 3000


def check_checkpoint(args):
    records = [c.format(n) for c, n in RECORDS.values()]
    whole, _ = run(args, "whole", records, 7000, checkpoint_step=CHECKPOINT_STEP)
    legs, _ = run(args, "legs", records, 4000, checkpoint_step=CHECKPOINT_STEP)
    checkpoint_time = CHECKPOINT_STEP * 1e-5
    past = [row for row in lines_of(os.path.join(legs, "crossings.csv"))[1:] if float(row.split(",")[7]) > checkpoint_time]
    frames_left = len(os.listdir(os.path.join(legs, "exchange")))
    sr.check(past, "the first run made no crossing after its checkpoint: nothing to cut, the scene tests nothing")
    sr.run_scene(args, HERE, "in.continue", "legs", np=args.np, fresh=False,
                 variables=dict(before_bodies="before_bodies.txt", records="records.txt", steps=7000))
    print("the first run left %d crossings and %d exchange files past its checkpoint" % (len(past), frames_left))
    time_columns = {"crossings.csv": 7, "predictions.csv": 4, "departures.csv": 2, "separation.csv": None,
                    "truth.csv": None}
    for _, name in RECORDS.values():
        problems, summary = continued_record_problems(name, lines_of(os.path.join(whole, name)),
                                                      lines_of(os.path.join(legs, name)), checkpoint_time,
                                                      time_columns[name])
        for problem in problems:
            sr.check(False, problem)
        print(summary)
    exchange = {"whole": os.path.join(whole, "exchange"), "continued": os.path.join(legs, "exchange")}
    frames = {which: sorted(os.listdir(d)) for which, d in exchange.items()}
    for problem in continued_frames_problems(frames["whole"], frames["continued"],
                                             lambda f, which: lines_of(os.path.join(exchange[which], f))):
        sr.check(False, problem)
    print("exchange: %d files, as the run made in one go" % len(frames["continued"]))


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"disk_full": check_disk_full, "error_exit": check_error_exit,
                            "camera_timeout": check_camera_timeout, "abort": check_abort,
                            "checkpoint": check_checkpoint})
