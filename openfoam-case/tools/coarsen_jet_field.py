#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Coarsen a jet field by a whole factor: each coarse cube holds the mean of the factor^3 fine
cubes it covers, which is what export_jet_field.py writes at the coarse spacing (its cubes are
overlap-weighted volume means of the CFD cells, and a mean of equal-volume means is the mean
over their union). Fine cubes the export trimmed count as air at rest, as in the DEM; a layer
of fine cubes that does not fill a whole coarse cube at the box's upper ends is dropped. The
coarse field is trimmed as the export trims (--trim-fraction of each s-layer's largest |U|).

  coarsen_jet_field.py jet-field/valve_1.2bar_2mm.jet --factor 2 -o valve_1.2bar_4mm.jet
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import jet_field_file  # noqa: E402
from export_jet_field import trim_mask, write_field  # noqa: E402


def coarsen(field, factor):
    """(origin, spacing, size, averages) of the field coarsened by `factor`."""
    size = tuple(n // factor for n in field.size)
    if min(size) < 1:
        raise jet_field_file.JetFieldError(f"a box of {field.size} cubes holds no coarse cube of {factor}^3")
    kept = field.velocity[:size[0] * factor, :size[1] * factor, :size[2] * factor]
    blocks = kept.reshape(size[0], factor, size[1], factor, size[2], factor, 3)
    return field.origin, field.spacing * factor, size, blocks.mean(axis=(1, 3, 5))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("field", help="jet field file (sorter-jet-field 1)")
    parser.add_argument("--factor", type=int, required=True, help="coarse cube edge in fine cubes (>= 2)")
    parser.add_argument("-o", "--output", required=True, help="coarse jet field file to write")
    parser.add_argument("--trim-fraction", type=float, default=0.05,
                        help="keep cubes with |U| >= this x the s-layer's largest |U| (default 0.05, as the export)")
    args = parser.parse_args(argv)
    if args.factor < 2:
        parser.error("--factor expects a whole number >= 2")
    if not 0.0 <= args.trim_fraction < 1.0:
        parser.error("--trim-fraction expects a fraction in [0, 1)")
    try:
        field = jet_field_file.read(args.field)
        origin, spacing, size, averages = coarsen(field, args.factor)
        mask = trim_mask(np.linalg.norm(averages, axis=3), args.trim_fraction)
        header = [f"source field: {line}" for line in field.comments] + [f"coarsened by {args.factor} from {os.path.basename(args.field)} "
                                   f"(openfoam-case/tools/coarsen_jet_field.py), trim fraction {args.trim_fraction:g}"]
        cells = write_field(args.output, header, origin, spacing, size, averages, mask)
    except jet_field_file.JetFieldError as err:
        sys.exit(f"coarsen_jet_field.py: {err}")
    print(f"{args.output}: {cells} cubes of {spacing * 1e3:g} mm in a box of {size[0]} x {size[1]} x {size[2]}")


if __name__ == "__main__":
    main()
