"""adaptune.poles and adaptune.gamma_sweep against `adaptune poles --json`."""

import unittest

import numpy as np

import adaptune
from adaptune_test_util import TempDirTestCase, cli_error, cli_json, example, without

ADDED = ("eigenvalues", "kinds")


class PolesMatchCli(unittest.TestCase):
    def check(self, config, cli_args, **kwargs):
        expected = cli_json("poles", config, *cli_args)
        got = adaptune.poles(config, **kwargs)
        if "sampled" in expected:
            self.assertEqual(without(got["sampled"], *ADDED), expected["sampled"])
            z = got["sampled"]["eigenvalues"]
            np.testing.assert_array_equal(z.real, [p["z_re"] for p in expected["sampled"]["poles"]])
            np.testing.assert_array_equal(z.imag, [p["z_im"] for p in expected["sampled"]["poles"]])
            got = dict(got, sampled=expected["sampled"])
        self.assertEqual(without(got, *ADDED), expected)
        lam = got["eigenvalues"]
        self.assertEqual(lam.dtype, np.complex128)
        np.testing.assert_array_equal(lam.real, [p["re"] for p in expected["poles"]])
        np.testing.assert_array_equal(lam.imag, [p["im"] for p in expected["poles"]])
        self.assertEqual(got["kinds"], [p["kind"] for p in expected["poles"]])
        return got

    def test_app_f_adaptive(self):
        got = self.check(example("poles_app_f_x.yaml"), ["--at", "0.01"], at=0.01)
        self.assertIn("adaptation", got["kinds"])

    def test_emps_pd_sampled(self):
        self.check(example("emps_quintic_pd.yaml"), ["--at", "0.5", "--mode", "pd", "--sampled"],
                   at=0.5, mode="pd", sampled=True)

    def test_options(self):
        self.check(example("w1_rt_sim.yaml"),
                   ["--at", "0.3", "--mode", "adaptation-off", "--without-coulomb",
                    "--no-actuator-states", "--sample-period", "0.002"],
                   at=0.3, mode="adaptation-off", without_coulomb=True, actuator_states=False,
                   sample_period=0.002)

    def test_rfpt_sampled_map(self):
        config = example("agv_rfpt_adaptive.yaml")
        expected = cli_json("poles", config, "--at", "1")
        got = adaptune.poles(config, at=1.0)
        self.assertEqual(without(got, *ADDED), expected)
        z = got["eigenvalues"]
        np.testing.assert_array_equal(z.real, [p["z_re"] for p in expected["poles"]])
        self.assertEqual(got["kinds"], [p["kind"] for p in expected["poles"]])
        self.assertLess(got["contraction"]["spectral_radius"], 1.0)

    def test_gamma_sweep(self):
        config = example("poles_app_f_x.yaml")
        expected = cli_json("poles", config, "--at", "0.01", "--sweep-gamma", "0")
        got = adaptune.gamma_sweep(config, entry=0, at=0.01)
        self.assertEqual(got, dict(expected["gamma_sweep"], config=expected["config"]))


class PolesBadInput(TempDirTestCase):
    def test_bad_field_message_as_cli(self):
        config = example("poles_app_f_x.yaml")
        override = "trajectory.type=circle9"
        message = cli_error("poles", config, "--at", "0.01", "--set", override)
        with self.assertRaises(ValueError) as ctx:
            adaptune.poles(config, at=0.01, set=[override])
        self.assertEqual(str(ctx.exception), message)

    def test_bad_mode(self):
        with self.assertRaisesRegex(ValueError, "mode.*wild"):
            adaptune.poles(example("poles_app_f_x.yaml"), at=0.01, mode="wild")

    def test_bad_time(self):
        with self.assertRaisesRegex(ValueError, "at = -1"):
            adaptune.poles(example("poles_app_f_x.yaml"), at=-1.0)

    def test_rfpt_options_of_the_continuous_analysis_refused_as_by_cli(self):
        config = example("agv_rfpt_adaptive.yaml")
        message = cli_error("poles", config, "--at", "0.1", "--mode", "pd")
        with self.assertRaises(ValueError) as ctx:
            adaptune.poles(config, at=0.1, mode="pd")
        self.assertEqual(str(ctx.exception), message.replace("--mode", "mode"))


if __name__ == "__main__":
    unittest.main()
