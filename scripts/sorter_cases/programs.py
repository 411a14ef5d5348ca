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


def known_noise_options(camera_noise):
    """The tracker's arguments for a camera whose centroid error [m] the run knows: it is told
    the noise when camera_noise > 0; otherwise (the DEM's exact centres, or a real camera) it
    estimates it (docs/tracker.md, "Measurement noise")."""
    return ["--measurement-sigma", f"{camera_noise:g}"] if camera_noise > 0 else []
