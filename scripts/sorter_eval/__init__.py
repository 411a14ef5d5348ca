# SPDX-License-Identifier: GPL-3.0-or-later
"""Scoring of sorter runs (docs/evaluation.md): prediction deviations at the nozzle bar and sorting quality."""
