# SPDX-License-Identifier: GPL-3.0-or-later
"""Checks a record continued from a checkpoint against the same record of the run made in one go,
for the plugin's and the cases' checkpoint tests."""


def numbers_close(line_a, line_b, tolerance=1e-9):
    """Two CSV lines with the same text fields and numbers within `tolerance` (relative, 1 at least)."""
    fields_a, fields_b = line_a.split(","), line_b.split(",")
    if len(fields_a) != len(fields_b):
        return False
    for a, b in zip(fields_a, fields_b):
        try:
            if abs(float(a) - float(b)) > tolerance * max(1.0, abs(float(a))):
                return False
        except ValueError:
            if a != b:
                return False
    return True


def continued_record_problems(name, whole, continued, checkpoint_time, time_column, exact_after=True):
    """(problems, summary) of the lines `continued` of a record against `whole`: the rows up to the
    checkpoint (time_column <= checkpoint_time; every row if time_column is None) byte for byte and
    in order, no row twice; the rest within 1e-9 if exact_after (a short continuation: granular
    restarts need not be bit-exact), else only later than the checkpoint (a long one, in which the
    round-off of a restart grows through the bodies' contacts as any perturbation would)."""
    problems = []
    if len(continued) != len(set(continued)):
        problems.append(f"{name}: a row twice in the continued run")
    if continued[:1] != whole[:1]:
        problems.append(f"{name}: header {continued[:1]}, expected {whole[:1]}")
    before = [row for row in whole[1:] if time_column is None or float(row.split(",")[time_column]) <= checkpoint_time]
    if continued[1:1 + len(before)] != before:
        problems.append(f"{name}: the {len(before)} rows up to the checkpoint differ from the run made in one go")
    rest_whole, rest_continued = sorted(whole[1 + len(before):]), sorted(continued[1 + len(before):])
    same_after = sum(1 for row in rest_continued if row in set(rest_whole))
    if exact_after and (len(rest_whole) != len(rest_continued) or not all(map(numbers_close, rest_whole, rest_continued))):
        first = [(a, b) for a, b in zip(rest_whole, rest_continued) if not numbers_close(a, b)][:1]
        problems.append(f"{name}: after the checkpoint {len(rest_continued)} rows, the run made in one go has "
                        f"{len(rest_whole)}; first difference {first}")
    if not exact_after and time_column is not None:
        early = [row for row in rest_continued if not float(row.split(",")[time_column]) > checkpoint_time]
        if early:
            problems.append(f"{name}: {len(early)} rows after the checkpoint's rows are not later than it, first {early[0]}")
    if time_column is None:
        summary = f"{name:24s} {len(before):4d} rows, all as in the run made in one go"
    else:
        summary = (f"{name:24s} {len(before):4d} rows up to the checkpoint as in the run made in one go; after it "
                   f"{len(rest_continued)} rows ({len(rest_whole)} in one go), {same_after} of them identical")
    return problems, summary


def continued_frames_problems(whole_frames, continued_frames, read):
    """Problems of a continued recording's exchange files (names) against the whole run's; read(name,
    which) gives a file's lines (which: "whole" or "continued")."""
    problems = []
    if continued_frames != whole_frames:
        problems.append(f"exchange: {len(continued_frames)} files, the run made in one go has {len(whole_frames)} "
                        f"({sorted(set(continued_frames) ^ set(whole_frames))[:3]})")
    differing = [f for f in whole_frames if f in continued_frames and
                 not all(map(numbers_close, read(f, "whole"), read(f, "continued")))]
    if differing:
        problems.append(f"exchange: {len(differing)} frames differ from the run made in one go, first {differing[:1]}")
    return problems
