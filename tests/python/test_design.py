"""adaptune.design against `adaptune design --json`: the same report and controller config."""

import os
import subprocess
import sys
import unittest

import adaptune
from adaptune_test_util import TempDirTestCase, cli_error, cli_json, example, run_cli, without

ADDED = ("gains", "status", "usable", "controller_yaml")
BUDGET = "optimizer.max_evaluations=12"


def without_wall_time(report):
    """The report without the optimiser's wall-clock time."""
    return dict(report, optimizer=without(report["optimizer"], "time_s"))


class DesignMatchesCli(TempDirTestCase):
    def test_xy_flex_weighting(self):
        problem = example("design_xy_flex_weighting.yaml")
        controller = os.path.join(self.tmp, "controller.yaml")
        expected = cli_json("design", problem, "--set", BUDGET, "-q", "-o", controller)
        got = adaptune.design(problem, set=[BUDGET])
        self.assertEqual(without_wall_time(without(got, *ADDED)), without_wall_time(expected))
        self.assertEqual(got["gains"],
                         {v["name"]: v["optimum"] for v in expected["variables"]})
        self.assertEqual(got["status"], expected["optimizer"]["status"])
        self.assertTrue(got["usable"])
        with open(controller) as f:
            self.assertEqual(got["controller_yaml"], f.read())
        # The designed config runs in simulate with the optimum's objective inputs.
        sim = adaptune.simulate(text=got["controller_yaml"])
        self.assertEqual(sim["status"], "ok")


    def test_no_feasible_design(self):
        # |lambda| <= 1 rad/s is out of reach for any gains in the bounds.
        problem = example("design_xy_table_5_18.yaml")
        sets = ["optimizer.max_evaluations=20", "constraints.poles.0.max_abs_rad_s=1"]
        set_args = [a for s in sets for a in ("--set", s)]
        expected = cli_json("design", problem, *set_args, "-q", expect_code=1)
        _, err = run_cli("design", problem, *set_args, "-q", expect_code=1)
        with self.assertRaises(RuntimeError) as ctx:
            adaptune.design(problem, set=sets)
        self.assertEqual(str(ctx.exception), err.strip())
        got = adaptune.design(problem, set=sets, allow_infeasible=True)
        self.assertFalse(got["usable"])
        self.assertIsNone(got["controller_yaml"])
        self.assertEqual(without_wall_time(without(got, *ADDED)), without_wall_time(expected))


class DesignBadInput(TempDirTestCase):
    def test_bad_field_message_as_cli(self):
        problem = example("design_xy_flex_weighting.yaml")
        override = "optimizer.algorithm=simplex9"
        message = cli_error("design", problem, "--set", override)
        with self.assertRaises(ValueError) as ctx:
            adaptune.design(problem, set=[override])
        self.assertEqual(str(ctx.exception), message)

    def test_solver_module_not_found(self):
        # In a fresh interpreter: the module is loaded once per process.
        missing = os.path.join(self.tmp, "libnothing.so")
        code = ("import adaptune\n"
                "try:\n"
                f"    adaptune.design({example('design_xy_flex_weighting.yaml')!r}, set=[{BUDGET!r}])\n"
                "except adaptune.SolverModuleError as e:\n"
                "    assert isinstance(e, RuntimeError)\n"
                "    print(e)\n")
        env = dict(os.environ, ADAPTUNE_SOLVERS_MODULE=missing)
        p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                           check=True)
        self.assertIn("cannot load the optimiser module " + missing, p.stdout)


if __name__ == "__main__":
    unittest.main()
