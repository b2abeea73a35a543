"""adaptune.simulate against `adaptune simulate`: the same report and log, bad input alike."""

import os
import unittest

import numpy as np

import adaptune
from adaptune_test_util import (TempDirTestCase, cli_error, cli_json, example, read_log_csv,
                                run_cli, without)

LOG_KEYS = ("log", "log_units", "time")


class SimulateMatchesCli(TempDirTestCase):
    def check_config(self, config, *overrides):
        """The module's report equals the CLI's JSON, its log the CLI's -o log (bit for bit)."""
        set_args = [a for o in overrides for a in ("--set", o)]
        log_path = os.path.join(self.tmp, "run.csv")
        expected = cli_json("simulate", config, *set_args, "-o", log_path)
        got = adaptune.simulate(config, set=list(overrides))
        self.assertEqual(without(got, *LOG_KEYS), expected)
        columns, units = read_log_csv(log_path)
        self.assertEqual(list(got["log"]), list(columns))
        self.assertEqual(got["log_units"], units)
        for name, values in columns.items():
            self.assertIsInstance(got["log"][name], np.ndarray)
            np.testing.assert_array_equal(got["log"][name], values, err_msg=name)
        self.assertIs(got["time"], got["log"]["t"])
        return got

    def test_w1(self):
        got = self.check_config(example("w1_rt_sim.yaml"))
        self.assertEqual(got["status"], "ok")
        self.assertEqual(len(got["time"]), 1401)  # t = 0 ... 1.4 s at 1 kHz (docs/cli.md)
        self.assertEqual(got["time"][-1], 1.4)

    def test_emps_quintic_pd_with_override(self):
        self.check_config(example("emps_quintic_pd.yaml"), "duration_s=0.5")

    def test_observer_config(self):
        got = self.check_config(example("xy_table_5_18_adaptive_observer.yaml"), "duration_s=0.3")
        self.assertIn("observer", got)
        self.assertIn("x_obs", got["log"])

    def test_diverged_run_is_a_status(self):
        config = example("w1_rt_sim.yaml")
        override = "controller.gains.Kd=[1e6, 1e6]"  # sampled at 1 kHz: unstable
        expected = cli_json("simulate", config, "--set", override, expect_code=1)
        got = adaptune.simulate(config, set=[override])
        self.assertEqual(got["status"], "diverged")
        self.assertEqual(without(got, *LOG_KEYS), expected)

    def test_text_equals_file(self):
        config = example("w1_rt_sim.yaml")
        with open(config) as f:
            text = f.read()
        from_file = adaptune.simulate(config)
        from_text = adaptune.simulate(text=text)
        self.assertEqual(from_text["config"], "<text>")
        self.assertEqual(without(from_text, "config", *LOG_KEYS),
                         without(from_file, "config", *LOG_KEYS))
        np.testing.assert_array_equal(from_text["log"]["e_r"], from_file["log"]["e_r"])

    def test_path_like(self):
        import pathlib
        got = adaptune.simulate(pathlib.Path(example("w1_rt_sim.yaml")), set=["duration_s=0.1"])
        self.assertEqual(got["simulated_s"], 0.1)


class SimulateBadInput(TempDirTestCase):
    def test_bad_field_message_as_cli(self):
        config = example("w1_rt_sim.yaml")
        override = "controller.gains.Kd=[-1, 5]"
        message = cli_error("simulate", config, "--set", override)
        with self.assertRaises(ValueError) as ctx:
            adaptune.simulate(config, set=[override])
        self.assertEqual(str(ctx.exception), message)
        self.assertIn("controller.gains.Kd[0] = -1", message)

    def test_unknown_key_in_file(self):
        with open(example("w1_rt_sim.yaml")) as f:
            text = f.read()
        bad = self.write("bad.yaml", text + "\nduraton_s: 2\n")
        message = cli_error("simulate", bad)
        with self.assertRaises(ValueError) as ctx:
            adaptune.simulate(bad)
        self.assertEqual(str(ctx.exception), message)
        self.assertIn("duraton_s", message)

    def test_yaml_syntax_error_in_text(self):
        with self.assertRaises(ValueError) as ctx:
            adaptune.simulate(text="plant: [1, 2\n")
        self.assertIn("<text>", str(ctx.exception))

    def test_missing_file(self):
        missing = os.path.join(self.tmp, "nothing.yaml")
        with self.assertRaises(FileNotFoundError) as ctx:
            adaptune.simulate(missing)
        self.assertIn(missing, str(ctx.exception))

    def test_path_and_text(self):
        with self.assertRaisesRegex(ValueError, "not both"):
            adaptune.simulate(example("w1_rt_sim.yaml"), text="duration_s: 1")
        with self.assertRaisesRegex(ValueError, "not neither"):
            adaptune.simulate()


if __name__ == "__main__":
    unittest.main()
