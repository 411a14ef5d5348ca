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
