"""Shared by the tests of the adaptune Python module: the CLI run in a subprocess, its JSON
output, the shipped examples, temporary folders and the skip when the measured data is absent.

The tests run from ctest (tests/CMakeLists.txt), which sets ADAPTUNE_CLI (the adaptune program),
ADAPTUNE_SOURCE_DIR, ADAPTUNE_SHARED_DATA_DIR and PYTHONPATH (the built module).
"""

import csv
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

CLI = os.environ.get("ADAPTUNE_CLI", "adaptune")
SOURCE_DIR = os.environ.get("ADAPTUNE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED_DATA_DIR = os.environ.get("ADAPTUNE_SHARED_DATA_DIR", os.path.join(SOURCE_DIR, "..", "shared", "data"))
EMPS = os.path.join(SHARED_DATA_DIR, "emps", "DATA_EMPS.mat")
EMPS_PULSES = os.path.join(SHARED_DATA_DIR, "emps", "DATA_EMPS_PULSES.mat")


def example(name):
    """The path of a shipped example config, data/examples/NAME."""
    return os.path.join(SOURCE_DIR, "data", "examples", name)


def run_cli(*args, cwd=None, expect_code=0):
    """Runs `adaptune ARGS...`; returns (stdout, stderr). Fails unless it exits with expect_code."""
    p = subprocess.run([CLI, *args], cwd=cwd, capture_output=True, text=True, check=False)
    if p.returncode != expect_code:
        raise AssertionError(f"adaptune {' '.join(args)} exited {p.returncode}, expected "
                             f"{expect_code}:\n{p.stdout}\n{p.stderr}")
    return p.stdout, p.stderr


def cli_json(*args, cwd=None, expect_code=0):
    """The JSON document `adaptune ARGS... --json` prints."""
    out, _ = run_cli(*args, "--json", cwd=cwd, expect_code=expect_code)
    return json.loads(out)


def cli_error(*args, cwd=None, expect_code=2):
    """The message of the CLI's `error: MESSAGE` line on stderr."""
    _, err = run_cli(*args, cwd=cwd, expect_code=expect_code)
    lines = [line for line in err.splitlines() if line.startswith("error: ")]
    if not lines:
        raise AssertionError(f"no error line in:\n{err}")
    return lines[0][len("error: "):]


def read_log_csv(path):
    """A log written by `simulate -o run.csv`: ({column: array}, {column: unit})."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, data = rows[0], np.array(rows[1:], dtype=float)
    columns, units = {}, {}
    for k, cell in enumerate(header):
        name, unit = cell.strip().rsplit(" [", 1)
        columns[name] = data[:, k]
        units[name] = unit.rstrip("]")
    return columns, units


def without(d, *keys):
    """A copy of dict d without the given top-level keys."""
    return {k: v for k, v in d.items() if k not in keys}


def nan_to_none(matrix):
    """A numpy matrix as the JSON report holds it: nested lists, NaN as None."""
    return [[None if math.isnan(v) else float(v) for v in row] for row in np.asarray(matrix)]


class TempDirTestCase(unittest.TestCase):
    """A test with a fresh temporary folder self.tmp, removed when the test ends."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="adaptune_py_")
        self.addCleanup(shutil.rmtree, self.tmp, ignore_errors=True)

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path


def skip_without_emps():
    """unittest.skipUnless for the measured EMPS data under ADAPTUNE_SHARED_DATA_DIR."""
    return unittest.skipUnless(os.path.exists(EMPS) and os.path.exists(EMPS_PULSES),
                               f"EMPS data not found under {SHARED_DATA_DIR}")
