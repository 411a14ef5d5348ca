# SPDX-License-Identifier: GPL-3.0-or-later
"""Progress of a LIGGGHTS run of cases/sorter, read from its log as the run writes it: the
phase, the simulated time against the time limit, the spheres still in the box and an
estimate of the wall time left. run-case prints it while the run goes (docs/cases.md,
"Progress")."""
import re
import time

# Thermo rows of in.sorter and in.flight start with step, time and the number of spheres.
THERMO_ROW = re.compile(r"^\s*(\d+)\s+([0-9.eE+-]+)\s+(\d+)(\s|$)")
TIME_LIMIT = re.compile(r"^in\.(sorter|flight): .*(sorting until|or) t = ([0-9.eE+-]+) s")
# What the run is doing, from the scripts' own prints.
PHASES = ((re.compile(r"^in\.sorter: (phase \d+: \w+)"), None),
          (re.compile(r"^in\.sorter: sorting until a sphere reaches the camera window"), "fork: until a body reaches the window"),
          (re.compile(r"^in\.flight: releasing"), "flight stage"),
          (re.compile(r"^in\.(sorter|flight): finished"), "finished"))


class Progress:
    """Follows one log. feed() takes what the run has added to it; status() is one line."""

    def __init__(self, window_s=120.0):
        self.window_s = window_s  # wall seconds over which rates are measured
        self.phase = "starting"
        self.t_end = None
        self.samples = []  # (wall time, simulated time, spheres) of the thermo rows seen
        self._partial = ""

    def feed(self, text, now=None):
        now = time.time() if now is None else now
        lines = (self._partial + text).split("\n")
        self._partial = lines.pop()  # a line not yet complete waits for the rest
        for line in lines:
            if (m := THERMO_ROW.match(line)):
                self.samples.append((now, float(m.group(2)), int(m.group(3))))
            elif (m := TIME_LIMIT.match(line)):
                self.t_end = float(m.group(3))
            for pattern, label in PHASES:
                if (m := pattern.match(line)):
                    self.phase = label or m.group(1)
        while len(self.samples) > 2 and self.samples[0][0] < now - self.window_s:
            del self.samples[0]  # the rates need the window only

    def rates(self):
        """(simulated seconds per wall second, spheres leaving per wall second) over the
        window, or None before two samples a second apart."""
        if len(self.samples) < 2 or self.samples[-1][0] - self.samples[0][0] < 1.0:
            return None
        (w0, t0, n0), (w1, t1, n1) = self.samples[0], self.samples[-1]
        return (t1 - t0) / (w1 - w0), (n0 - n1) / (w1 - w0)

    def seconds_left(self):
        """Wall seconds left at the recent rates: until the spheres are gone at the rate they
        leave, or until the time limit, whichever comes first; None if neither is known."""
        rates = self.rates()
        if rates is None:
            return None
        sim_rate, leaving = rates
        _, t, spheres = self.samples[-1]
        estimates = []
        if leaving > 0 and spheres > 0:
            estimates.append(spheres / leaving)
        if self.t_end is not None and sim_rate > 0:
            estimates.append(max(0.0, self.t_end - t) / sim_rate)
        return min(estimates) if estimates else None

    def status(self):
        if not self.samples:
            return self.phase
        _, t, spheres = self.samples[-1]
        limit = f" of at most {self.t_end:g}" if self.t_end is not None else ""
        text = f"{self.phase}, t = {t:.3f} s{limit}, {spheres} spheres in the box"
        left = self.seconds_left()
        if left is not None:
            text += f", about {format_duration(left)} left at the recent rate"
        return text


def format_duration(seconds):
    seconds = int(round(seconds))
    if seconds < 90:
        return f"{seconds} s"
    if seconds < 5400:
        return f"{round(seconds / 60)} min"
    return f"{seconds / 3600:.1f} h"
