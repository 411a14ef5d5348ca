# SPDX-License-Identifier: GPL-3.0-or-later
"""Where the scripts find the project's programs, by one rule: the environment variable if set
(SORTER_LIGGGHTS, SORTER_TRACKER), else the build tree's bin/ (SORTER_BUILD_DIR, default build/
in the repository; CMake links the programs there), else the name alone, for the PATH."""
import os

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VARIABLES = {"sorter-liggghts": "SORTER_LIGGGHTS", "sorter-tracker": "SORTER_TRACKER"}


def project_program(name):
    if os.environ.get(VARIABLES[name]):
        return os.environ[VARIABLES[name]]
    built = os.path.join(os.environ.get("SORTER_BUILD_DIR") or os.path.join(TOP, "build"), "bin", name)
    return built if os.access(built, os.X_OK) else name
