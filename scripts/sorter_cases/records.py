# SPDX-License-Identifier: GPL-3.0-or-later
"""run.json, the record scripts/run-case keeps of each run: written whole before LIGGGHTS
starts ("status": "running") and again at the end ("finished", "failed", "interrupted")."""
import json
import os

RECORD = "run.json"


class RunRecordError(Exception):
    """A run.json that cannot be read."""


def write_run_record(run_dir, record):
    """Replaces run.json whole: a reader never sees half a record."""
    path = os.path.join(run_dir, RECORD)
    with open(path + ".part", "w") as f:
        json.dump(record, f, indent=1)
    os.replace(path + ".part", path)


def read_run_record(run_dir):
    """The run's record with "status" always set, or None when the run left none. Records of
    before run-case wrote a status say only their exit code."""
    path = os.path.join(run_dir, RECORD)
    try:
        with open(path) as f:
            record = json.load(f)
    except FileNotFoundError:
        return None
    except json.JSONDecodeError as e:
        raise RunRecordError(f"{path}:{e.lineno}: expected the JSON record run-case writes: {e.msg}") from None
    if not isinstance(record, dict):
        raise RunRecordError(f"{path}:1: expected a JSON object, found {type(record).__name__}")
    record.setdefault("status", "finished" if record.get("returncode") == 0 else "failed")
    return record


def run_status(run_dir):
    """running, finished, failed, interrupted, or "no record"."""
    record = read_run_record(run_dir)
    return record["status"] if record else "no record"


def recorded_cpu(record):
    """(CPU seconds, complete) of a run's record, the parts before a resume or a continued fork
    included; a part stopped before it could record its CPU time (killed) makes the sum a lower
    bound (complete False). (None, False) when the record holds none."""
    if record is None or record.get("cpu_time_s") is None:
        return None, False
    parts = [part.get("cpu_time_s") for part in record.get("parts", [])]
    return record["cpu_time_s"] + sum(p for p in parts if p is not None), all(p is not None for p in parts)


def fork_continued_from(record, run_dir):
    """The fork file a run continued from, or None for a run from the start: its own (fork
    read), or for a run resumed from a checkpoint its first part's, as that part's record keeps
    it or, for records written before parts kept it, as that part's log names it."""
    variables = record.get("variables", {})
    if variables.get("fork") != "resume":
        return variables.get("fork_file") if variables.get("fork") == "read" else None
    first = (record.get("parts") or [{}])[0]
    if "fork" in first:
        return first.get("fork_file") if first["fork"] == "read" else None
    try:
        with open(os.path.join(run_dir, first.get("log", "log.liggghts.1")), errors="replace") as f:
            for line in f:
                if line.startswith("in.sorter: continuing from the fork "):
                    return line.split()[5]
    except FileNotFoundError:
        pass
    return None

