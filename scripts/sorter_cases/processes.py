# SPDX-License-Identifier: GPL-3.0-or-later
"""The CPU time of running process trees, from Linux's /proc: what a run has spent so far,
before it ends and its CPU time can be had from the operating system's accounting."""
import os

TICKS_PER_SECOND = os.sysconf("SC_CLK_TCK")


def _stat_fields(pid):
    """The fields of /proc/PID/stat after the command name (the state first), or None if gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            stat = f.read()
    except OSError:
        return None
    return stat[stat.rindex(")") + 2:].split()


def descendants(pid):
    """pid and every process below it (mpirun's ranks need not share its process group)."""
    children = {}
    for entry in filter(str.isdigit, os.listdir("/proc")):
        fields = _stat_fields(entry)
        if fields:
            children.setdefault(int(fields[1]), []).append(int(entry))
    tree, todo = [], [pid]
    while todo:
        tree.append(todo.pop())
        todo += children.get(tree[-1], [])
    return tree


def tree_cpu(pid):
    """CPU seconds (user and system) spent by pid and every process below it, with the finished
    children each of them has waited for; processes gone meanwhile are left out."""
    ticks = 0
    for member in descendants(pid):
        fields = _stat_fields(member)
        if fields:  # utime, stime, cutime, cstime: fields 14 to 17 of proc(5)
            ticks += sum(int(v) for v in fields[11:15])
    return ticks / TICKS_PER_SECOND
