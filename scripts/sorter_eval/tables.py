# SPDX-License-Identifier: GPL-3.0-or-later
"""Strict reading of the CSV files the fixes and the tracker write.

Every error names the file and the line and says what was expected; nothing is guessed.
"""
import csv
import math


class InputError(Exception):
    """A results file that is missing, malformed or inconsistent."""


def read_table(path, required, numeric=()):
    """Rows of a CSV with a header line, as dicts. `required` columns must be in the header;
    `numeric` ones are converted to float and must be finite. Blank lines and comment lines are
    skipped: a line that starts with '#' is the marker of a record that ended early (the fixes'
    doc pages, "Restart, fix_modify, output, ...")."""
    try:
        handle = open(path, newline="")
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from None
    with handle:
        reader = csv.reader(handle)
        try:
            header = next(reader)
        except StopIteration:
            raise InputError(f"{path}:1: expected a header line with {','.join(required)}, found an empty file") from None
        missing = [c for c in required if c not in header]
        if missing:
            raise InputError(f"{path}:1: expected columns {','.join(missing)} in the header, found {','.join(header)}")
        index = {name: i for i, name in enumerate(header)}
        rows = []
        for line_number, fields in enumerate(reader, start=2):
            if not fields or fields[0].startswith("#"):
                continue
            if len(fields) != len(header):
                raise InputError(f"{path}:{line_number}: expected {len(header)} fields like the header, found {len(fields)}")
            row = {name: fields[i] for name, i in index.items()}
            for name in numeric:
                try:
                    value = float(row[name])
                except ValueError:
                    raise InputError(f"{path}:{line_number}: expected a number in column {name}, found '{row[name]}'") from None
                if not math.isfinite(value):
                    raise InputError(f"{path}:{line_number}: expected a finite number in column {name}, found '{row[name]}'")
                row[name] = value
            row["_line"] = line_number
            rows.append(row)
        return rows
