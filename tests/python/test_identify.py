"""adaptune.identify against `adaptune identify`: the same report and fitted file, errors alike."""

import os
import shutil
import unittest

import numpy as np

import adaptune
from adaptune_test_util import (EMPS, EMPS_PULSES, TempDirTestCase, cli_error, cli_json, example,
                                nan_to_none, run_cli, skip_without_emps, without)

# Keys the module adds to the report; "covariance" and "correlation" become numpy arrays.
ADDED = ("names", "units", "values", "sigma", "fitted_yaml")
MATRICES = ("covariance", "correlation")


def without_wall_time(report):
    """The report without its wall-clock times: "timings_s" and the solver's "time_s" (oe)."""
    report = without(report, "timings_s")
    if "solver" in report:
        report["solver"] = without(report["solver"], "time_s")
    return report


class IdentifyMatchesCli(TempDirTestCase):
    def check_report(self, got, expected):
        """Equal apart from the wall-clock timings; the arrays are the report's numbers."""
        self.assertEqual(without_wall_time(without(got, *ADDED, *MATRICES)),
                         without_wall_time(without(expected, *MATRICES)))
        self.assertEqual(set(got["timings_s"]), set(expected["timings_s"]))
        for key in MATRICES:
            self.assertIsInstance(got[key], np.ndarray)
            self.assertEqual(nan_to_none(got[key]), expected[key], key)
        params = expected["parameters"]
        self.assertEqual(got["names"], [p["name"] for p in params])
        self.assertEqual(got["units"], [p["unit"] for p in params])
        np.testing.assert_array_equal(got["values"], [p["value"] for p in params])
        np.testing.assert_array_equal(got["sigma"], [p["sigma"] for p in params])

    def synthesised_xy_table(self):
        """The xy-table spec beside a log synthesised by the CLI (docs/identify.md)."""
        log = os.path.join(self.tmp, "xy_table_log.csv")
        run_cli("simulate", example("identify_xy_table_sim.yaml"), "-o", log)
        spec = os.path.join(self.tmp, "spec.yaml")
        shutil.copy(example("identify_xy_table_idim.yaml"), spec)
        return spec, log

    def test_xy_table_idim(self):
        spec, _ = self.synthesised_xy_table()
        fitted = os.path.join(self.tmp, "fitted.yaml")
        expected = cli_json("identify", spec, "-o", fitted)
        got = adaptune.identify(spec)
        self.check_report(got, expected)
        with open(fitted) as f:
            self.assertEqual(got["fitted_yaml"], f.read())
        # Synthesise-then-recover: the simulated plant's P1..P4 (identify_xy_table_sim.yaml).
        self.assertTrue(got["usable"])
        self.assertLess(np.max(np.abs(got["values"] - [46.5, 4.3, 50, 15]) / got["sigma"]), 3)

    def test_runs_replace_the_specs(self):
        spec, log = self.synthesised_xy_table()
        other, check = os.path.join(self.tmp, "other.csv"), os.path.join(self.tmp, "check.csv")
        shutil.copy(log, other)
        shutil.copy(log, check)
        expected = cli_json("identify", spec, "--run", other, "--validate", check)
        got = adaptune.identify(spec, runs=[other], validate=[check])
        self.check_report(got, expected)
        self.assertEqual([r["label"] for r in got["runs"]], ["other.csv", "check.csv"])

    @skip_without_emps()
    def test_emps_idim(self):
        self.check_emps("identify_emps_idim.yaml")

    @skip_without_emps()
    def test_emps_oe(self):
        self.check_emps("identify_emps_oe.yaml")

    def check_emps(self, name):
        sets = ["runs.0.file=" + EMPS, "runs.1.file=" + EMPS_PULSES]
        expected = cli_json("identify", example(name), "--set", sets[0], "--set", sets[1])
        got = adaptune.identify(example(name), set=sets)
        self.check_report(got, expected)


class IdentifyBadInput(TempDirTestCase):
    def test_missing_run_file(self):
        log = os.path.join(self.tmp, "xy_table_log.csv")
        run_cli("simulate", example("identify_xy_table_sim.yaml"), "-o", log)
        spec = os.path.join(self.tmp, "spec.yaml")
        shutil.copy(example("identify_xy_table_idim.yaml"), spec)
        missing = os.path.join(self.tmp, "none.csv")
        message = cli_error("identify", spec, "--run", missing)
        with self.assertRaises(ValueError) as ctx:
            adaptune.identify(spec, runs=[missing])
        # The same message, naming the keyword instead of the flag.
        self.assertEqual(str(ctx.exception), message.replace("--run", "runs"))
        self.assertIn(missing, message)

    def test_bad_field_message_as_cli(self):
        spec = example("identify_xy_table_idim.yaml")
        override = "method=lsq"
        message = cli_error("identify", spec, "--set", override)
        with self.assertRaises(ValueError) as ctx:
            adaptune.identify(spec, set=[override])
        self.assertEqual(str(ctx.exception), message)
        self.assertIn("lsq", message)


if __name__ == "__main__":
    unittest.main()
