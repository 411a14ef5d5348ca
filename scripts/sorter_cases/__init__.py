# SPDX-License-Identifier: GPL-3.0-or-later
"""Generators for the sorter scenes: particle templates, geometry and case parameters."""
