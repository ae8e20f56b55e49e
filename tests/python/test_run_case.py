"""vtbrake.run_case() gives vtbrake-run's JSON: every printed digit, line for
line (wall_time_s aside), for a single car, an irregular track with the
short wave, a long track with a gradient profile, the rigid law and a
train; and its errors: unknown keywords, the CLI's checks, the library's
messages."""

import json
import subprocess
import unittest

import vtbrake
import vtbtest

# (run_case keywords, vtbrake-run arguments) -- the same case twice.
CASES = {
    "defaults-1s": (dict(tmax=1.0), ["--tmax", "1"]),
    "irregular-short-wave": (
        dict(tmax=1.5, irregularity="german-low", short_wave="on", seed=3,
             gradient_permille=5, monitor=100.0, torque_knm=8),
        ["--tmax", "1.5", "--irregularity", "german-low", "--short-wave", "on", "--seed", "3",
         "--gradient-permille", "5", "--monitor", "100", "--torque-knm", "8"]),
    "long-wet-fra4-profile": (
        dict(tmax=1.0, irregularity="fra-4", track="long", track_length=600,
             gradient_profile="0:0,60:20", surface="wet", torque_knm=9, brake_rise=0.2,
             speed_kmh=120, seed=7, profile_length=500),
        ["--tmax", "1", "--irregularity", "fra-4", "--track", "long", "--track-length", "600",
         "--gradient-profile", "0:0,60:20", "--surface", "wet", "--torque-knm", "9",
         "--brake-rise", "0.2", "--speed-kmh", "120", "--seed", "7",
         "--profile-length", "500"]),
    "rigid": (dict(contact="rigid", track="rigid", decel=2.0, speed_kmh=60.0),
              ["--contact", "rigid", "--track", "rigid", "--decel", "2", "--speed-kmh", "60"]),
    "train-short-wave": (
        dict(tmax=1.0, cars=3, car_torques_knm=[7, 5, 9], brake_delay=0.2,
             coupler_slack=0.02, coupler_stiffness=4e6, coupler_damping=3e4,
             short_wave=True, seed=11, dt=1e-4, tolerance=50),
        ["--tmax", "1", "--cars", "3", "--car-torques-knm", "7,5,9", "--brake-delay", "0.2",
         "--coupler-slack", "0.02", "--coupler-stiffness", "4e6", "--coupler-damping", "3e4",
         "--short-wave", "on", "--seed", "11", "--dt", "1e-4", "--tolerance", "50"]),
}


class RunCaseLikeCli(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cli = vtbtest.env_path("VTBRAKE_TEST_RUN")

    def run_cli(self, args, status=0):
        p = subprocess.run([self.cli] + args, capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, status, p.stderr)
        return p

    def check(self, name):
        kw, args = CASES[name]
        text = self.run_cli(args).stdout
        s = vtbrake.run_case(**kw)
        cli = json.loads(text)
        self.assertEqual(list(s), list(cli))
        self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(text))
        self.assertIsInstance(s["stopped"], bool)
        self.assertIsInstance(s["steps"], int)
        self.assertGreater(s["wall_time_s"], 0.0)
        return s

    def test_defaults(self):
        s = self.check("defaults-1s")
        self.assertEqual(len(s["wheels"]), 4)
        self.assertNotIn("cars", s)

    def test_irregular_short_wave(self):
        s = self.check("irregular-short-wave")
        # the irregularity is there: the peak load is well above the static 60.4 kN
        self.assertGreater(max(w["max_vertical_force_N"] for w in s["wheels"]), 70e3)

    def test_long_track_wet_profile(self):
        self.check("long-wet-fra4-profile")

    def test_rigid(self):
        s = self.check("rigid")
        self.assertTrue(s["stopped"])

    def test_train(self):
        s = self.check("train-short-wave")
        self.assertEqual(s["cars"], 3)
        self.assertEqual(len(s["couplers"]), 2)

    def test_same_case_twice_same_bits(self):
        kw = CASES["defaults-1s"][0]
        a, b = vtbrake.run_case(**kw), vtbrake.run_case(**kw)
        a.pop("wall_time_s")
        b.pop("wall_time_s")
        self.assertEqual(a, b)

    def test_hyphenated_names(self):
        a = vtbrake.run_case(**{"torque-knm": 9, "tmax": 0.2})
        b = vtbrake.run_case(torque_knm=9, tmax=0.2)
        a.pop("wall_time_s")
        b.pop("wall_time_s")
        self.assertEqual(a, b)

    def test_setup_case(self):
        kw = dict(tmax=0.5, gradient_permille=5)
        with vtbrake.setup_case(**kw) as it:
            self.assertEqual(it.steps, 0)                  # prepared, not stepped
            self.assertAlmostEqual(it.initial_speed, 185 / 3.6)
            it.run_until_stop(0.5)
            s = it.summary()
        r = vtbrake.run_case(**kw)
        s.pop("wall_time_s")
        r.pop("wall_time_s")
        self.assertEqual(s, r)

    def test_normalize_case(self):
        o = vtbrake.normalize_case(short_wave="on", irregularity="german_low", seed=2.0,
                                   car_torques_knm="7,0", cars=2, gradient_profile="0:0,200:40")
        self.assertEqual(set(o), set(vtbrake.CASE_DEFAULTS))
        self.assertIs(o["short_wave"], True)
        self.assertEqual(o["irregularity"], "german-low")
        self.assertEqual(o["seed"], 2)
        self.assertEqual(o["car_torques_knm"], [7.0, 0.0])
        self.assertEqual(o["gradient_profile"], [(0.0, 0.0), (200.0, 40.0)])
        self.assertEqual(vtbrake.normalize_case()["tmax"], 60.0)
        self.assertEqual(vtbrake.normalize_case(tmax=None, seed=None, irregularity="none"),
                         vtbrake.normalize_case())


class RunCaseErrors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cli = vtbtest.env_path("VTBRAKE_TEST_RUN")

    def test_unknown_keywords(self):
        with self.assertRaises(TypeError) as cm:
            vtbrake.run_case(torque=7, speed_kmh=100, gradient=5)
        msg = str(cm.exception)
        self.assertIn("'torque'", msg)
        self.assertIn("'gradient'", msg)
        self.assertNotIn("'speed_kmh',", msg.split(";")[0])
        with self.assertRaises(TypeError) as cm:  # run_case(out=) writes; setup_case() does not
            vtbrake.setup_case(out="/tmp/x")
        self.assertIn("'out'", str(cm.exception))

    def test_flag_keywords_are_not_a_case_file(self):
        # a positional dict is a case in the file format (issue 14): the
        # flag keywords are unknown keys there
        with self.assertRaises(ValueError) as cm:
            vtbrake.run_case({"torque_knm": 7})
        self.assertIn("torque_knm: unknown key", str(cm.exception))

    def test_cli_checks(self):
        bad = [
            (dict(surface="icy"), "dry or wet"),
            (dict(contact="coulomb"), "polach or rigid"),
            (dict(track="slab"), "circular, long or rigid"),
            (dict(irregularity="german"), "german-low"),
            (dict(short_wave="yes"), "on or off"),
            (dict(seed=-1), "--seed"),
            (dict(seed=1.5), "--seed"),
            (dict(cars=0), "--cars"),
            (dict(cars=2.5), "--cars"),
            (dict(brake_delay=-0.1), "--brake-delay"),
            (dict(cars=3, car_torques_knm="7,7"), "--car-torques-knm"),
            (dict(car_torques_knm=[7, -1]), "car_torques_knm"),
            (dict(gradient_profile="0:0,0:5"), "gradient_profile"),
            (dict(gradient_profile="0:0,x"), "gradient_profile"),
            (dict(sample_rate=0), "--sample-rate"),
            (dict(dt=float("nan")), "not a number"),
            (dict(torque_knm="seven"), "not a number"),
            (dict(cars=3, track="long", track_length=108), "track_length"),
        ]
        for kw, text in bad:
            with self.subTest(kw=kw):
                with self.assertRaises(ValueError) as cm:
                    vtbrake.run_case(tmax=0.01, **kw)
                self.assertIn(text, str(cm.exception))
        with self.assertRaises(TypeError):
            vtbrake.run_case(torque_knm=True)

    def test_library_messages(self):
        """A value the library refuses: the package's error with the C
        message, the one vtbrake-run prints."""
        for kw, args, cls in [
            (dict(dt=-1.0), ["--dt", "-1"], vtbrake.VtbInvalidError),
            (dict(torque_knm=-3), ["--torque-knm", "-3"], vtbrake.VtbInvalidError),
            (dict(ring_length=100.1), ["--ring-length", "100.1"], vtbrake.VtbError),
            (dict(cars=4, ring_length=134.4), ["--cars", "4", "--ring-length", "134.4"],
             vtbrake.VtbError),
        ]:
            with self.subTest(kw=kw):
                p = subprocess.run([self.cli, "--tmax", "0.01"] + args, capture_output=True,
                                   text=True, timeout=60)
                self.assertNotEqual(p.returncode, 0)
                with self.assertRaises(cls) as cm:
                    vtbrake.run_case(tmax=0.01, **kw)
                self.assertTrue(cm.exception.errmsg)
                self.assertIn(cm.exception.errmsg, p.stderr)


if __name__ == "__main__":
    unittest.main()
