#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Read and check a jet field file (format sorter-jet-field 1, docs/jet-field-format.md).

As a program: check the files given and print a one-line summary of each, or compare two
fields on the same grid:  jet_field_file.py FILE...  |  jet_field_file.py --compare A B
"""
import argparse
import math
import sys

import numpy as np

HEADER_KEYWORDS = ("format", "spacing", "origin", "size", "cells")


class JetFieldError(Exception):
    """A malformed jet field file; the message names the file and line."""


class JetField:
    """Box geometry, header comments and the dense velocity array (nx, ny, nz, 3)."""

    def __init__(self, spacing, origin, size, velocity, listed, comments):
        self.spacing, self.origin, self.size = spacing, origin, size
        self.velocity, self.listed, self.comments = velocity, listed, comments


def _floats(words, path, line_no, count, what):
    if len(words) != count:
        raise JetFieldError("%s:%d: expected %s (%d numbers), got %d" % (path, line_no, what, count, len(words)))
    try:
        values = [float(w) for w in words]
    except ValueError:
        raise JetFieldError("%s:%d: %s: not a number in '%s'" % (path, line_no, what, " ".join(words))) from None
    if not all(math.isfinite(v) for v in values):
        raise JetFieldError("%s:%d: %s: NaN or Inf" % (path, line_no, what))
    return values


def read(path):
    """Parse and check a jet field file; raises JetFieldError naming file and line."""
    try:
        with open(path) as stream:
            lines = stream.read().splitlines()
    except OSError as err:
        raise JetFieldError("%s: cannot read (%s)" % (path, err.strerror)) from None
    comments, header, pos = [], {}, 0
    while pos < len(lines) and len(header) < len(HEADER_KEYWORDS):
        line_no, text = pos + 1, lines[pos].strip()
        pos += 1
        if text.startswith("#") or not text:
            if text.startswith("#"):
                comments.append(text[1:].strip())
            continue
        words = text.split()
        expected = HEADER_KEYWORDS[len(header)]
        if words[0] != expected:
            raise JetFieldError("%s:%d: expected '%s', got '%s'" % (path, line_no, expected, words[0]))
        if expected == "format":
            if words[1:] != ["sorter-jet-field", "1"]:
                raise JetFieldError("%s:%d: expected 'format sorter-jet-field 1'" % (path, line_no))
            header["format"] = True
        elif expected == "spacing":
            header["spacing"] = _floats(words[1:], path, line_no, 1, "spacing h")[0]
            if not header["spacing"] > 0:
                raise JetFieldError("%s:%d: spacing must be positive" % (path, line_no))
        elif expected == "origin":
            header["origin"] = np.array(_floats(words[1:], path, line_no, 3, "origin a0 b0 s0"))
        else:
            values = _floats(words[1:], path, line_no, 3 if expected == "size" else 1, expected)
            # cells >= 1 as well: a field without a cube is still air everywhere, an empty export.
            if any(v != int(v) or v < 1 for v in values):
                raise JetFieldError("%s:%d: %s must be positive integers" % (path, line_no, expected))
            header[expected] = [int(v) for v in values]
    if len(header) < len(HEADER_KEYWORDS):
        raise JetFieldError("%s:%d: header ends before '%s'" % (path, len(lines), HEADER_KEYWORDS[len(header)]))
    size, count = tuple(header["size"]), header["cells"][0]
    velocity = np.zeros(size + (3,))
    listed = np.zeros(size, bool)
    data = [(n + 1, l) for n, l in enumerate(lines[pos:], start=pos) if l.strip()]
    if len(data) != count:
        raise JetFieldError("%s: header says cells %d, found %d data lines" % (path, count, len(data)))
    for line_no, text in data:
        words = text.split()
        if len(words) != 6:
            raise JetFieldError("%s:%d: expected 'i j k ua ub us', got %d fields" % (path, line_no, len(words)))
        try:
            index = tuple(int(w) for w in words[:3])
        except ValueError:
            raise JetFieldError("%s:%d: cube index is not an integer" % (path, line_no)) from None
        if any(not 0 <= i < n for i, n in zip(index, size)):
            raise JetFieldError("%s:%d: cube %s outside the box of size %s" % (path, line_no, index, size))
        if listed[index]:
            raise JetFieldError("%s:%d: cube %s listed twice" % (path, line_no, index))
        listed[index] = True
        velocity[index] = _floats(words[3:], path, line_no, 3, "velocity ua ub us")
    return JetField(header["spacing"], header["origin"], size, velocity, listed, comments)


def relative_l2(field, reference):
    """||u - u_ref|| / ||u_ref|| over the box (unlisted cubes are air at rest)."""
    if field.size != reference.size or not math.isclose(field.spacing, reference.spacing) \
            or not np.allclose(field.origin, reference.origin):
        raise JetFieldError("the fields lie on different grids (size %s / %s, spacing %g / %g)"
                            % (field.size, reference.size, field.spacing, reference.spacing))
    return float(np.linalg.norm(field.velocity - reference.velocity) / np.linalg.norm(reference.velocity))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("files", nargs="+")
    parser.add_argument("--compare", action="store_true", help="relative L2 difference of the first file to the second")
    args = parser.parse_args(argv)
    try:
        fields = [read(path) for path in args.files]
        for path, field in zip(args.files, fields):
            print("%s: %d of %d cubes, largest |U| %.1f m/s" % (path, field.listed.sum(), field.listed.size,
                                                                np.linalg.norm(field.velocity, axis=3).max()))
        if args.compare:
            if len(fields) != 2:
                parser.error("--compare takes two files")
            print("relative L2 difference: %.4f" % relative_l2(fields[0], fields[1]))
    except JetFieldError as err:
        print("jet_field_file.py: error: %s" % err, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
