"""The binding gives the C CLI's results to every printed digit.

Each case runs tools/vtbrake-run, then the same composition through the
Python package (vtbtest.cli_case mirrors the CLI's calls), formats the
Python summary with the CLI's printf formats and compares the text line for
line (only wall_time_s differs by nature).

CliTrains checks the CLI's train flags (--cars and friends) against the
physics of docs/MODEL.md section 10 and its bad-input handling."""

import csv
import json
import os
import statistics
import subprocess
import tempfile
import unittest

import vtbrake
import vtbtest


CASES = {
    # dry rail, no wheel locks
    "dry-60-7": dict(speed_kmh=60.0, torque_knm=7.0),
    # wet rail: the wheels lock, release and lock again
    "wet-60-7-locking": dict(speed_kmh=60.0, torque_knm=7.0, surface="wet"),
    # downhill on a long track, with a brake rise and a monitor point
    # (--track-length given: the CLI default 1000 m is not a whole number of
    # 0.6 m support spacings)
    "long-40-9-grade": dict(speed_kmh=40.0, torque_knm=9.0, gradient=5.0, track="long",
                            track_length=600.0, brake_rise=0.5, monitor=80.0),
    # rigid contact on rigid ground
    "rigid-60": dict(speed_kmh=60.0, contact="rigid", track="rigid", decel=2.0),
}


class CliParity(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cli = vtbtest.env_path("VTBRAKE_TEST_RUN")

    def run_cli(self, case):
        return self.run_cli_args(vtbtest.cli_args(**case))

    def run_cli_args(self, args):
        p = subprocess.run([self.cli] + args, capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p.stdout

    def check(self, name):
        case = CASES[name]
        text = self.run_cli(case)
        cli = json.loads(text)
        it = vtbtest.cli_case(**case)
        try:
            it.run_until_stop(60.0)
            s = it.summary()
        finally:
            it.close()
        # the same keys as the JSON, wheel by wheel
        self.assertEqual(set(s), set(cli))
        for w, cw in zip(s["wheels"], cli["wheels"]):
            self.assertEqual(set(w), set(cw))
        self.assertIsInstance(s["stopped"], bool)
        self.assertIsInstance(s["steps"], int)
        self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(text))
        return s

    def test_dry(self):
        s = self.check("dry-60-7")
        self.assertTrue(s["stopped"])
        self.assertEqual(sum(w["lock_events"] for w in s["wheels"]), 0)

    def test_locking(self):
        s = self.check("wet-60-7-locking")
        self.assertTrue(s["stopped"])
        self.assertGreater(sum(w["lock_events"] for w in s["wheels"]), 0)

    def test_long_track_grade(self):
        self.check("long-40-9-grade")

    def test_rigid(self):
        self.check("rigid-60")

    def test_train_with_brake_delay(self):
        """vtbrake-run --cars 3 --brake-delay 0.2 against vtbrake.Train (set up
        by vtbrake.setup_case, the CLI's set-up written with the package),
        every printed digit (2 s of braking)."""
        text = self.run_cli_args(["--cars", "3", "--brake-delay", "0.2", "--tmax", "2"])
        cli = json.loads(text)
        it = vtbrake.setup_case(cars=3, brake_delay=0.2)
        try:
            it.run_until_stop(2.0)
            s = it.summary()
        finally:
            it.close()
        self.assertEqual(list(s), list(cli))
        self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(text))
        self.assertGreater(s["couplers"][0]["max_compression_N"], 1e3)


# One car at 7 kN m on the flat from 185 km/h stops in 22.26 s (README,
# "Results against the paper"); only the first of two cars braked, the
# train decelerates at half that rate, and in the steady part of the stop
# the coupler pushes the unbraked car with 2 T / Rw (docs/MODEL.md section 10).
SINGLE_CAR_BRAKING_TIME_S = 22.26
TORQUE_NM = 7000.0
RW_M = 0.46
HALF_BRAKING_FORCE_N = 2.0 * TORQUE_NM / RW_M  # 30.4 kN


class CliTrains(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cli = vtbtest.env_path("VTBRAKE_TEST_RUN")

    def run_cli(self, *args, status=0):
        p = subprocess.run([self.cli] + [str(a) for a in args], capture_output=True, text=True,
                           timeout=120)
        self.assertEqual(p.returncode, status, p.stderr)
        return p

    def run_json(self, *args):
        return json.loads(self.run_cli(*args).stdout)

    def read_csv(self, path):
        with open(path, newline="") as f:
            return list(csv.reader(f))

    def test_one_car_is_the_default(self):
        plain = self.run_cli("--tmax", 1).stdout
        one = self.run_cli("--cars", 1, "--tmax", 1).stdout
        self.assertEqual(vtbtest.without_wall_time(one), vtbtest.without_wall_time(plain))
        self.assertNotIn('"cars"', one)
        self.assertEqual(len(json.loads(one)["wheels"]), 4)

    def test_two_cars_first_braked(self):
        with tempfile.TemporaryDirectory() as out:
            d = self.run_json("--cars", 2, "--car-torques-knm", "7,0", "--out", out,
                              "--sample-rate", 10)
            rows = self.read_csv(os.path.join(out, "couplers.csv"))
        self.assertTrue(d["stopped"])
        self.assertEqual(d["cars"], 2)
        # half the braking force for the same mass: twice the stop
        self.assertAlmostEqual(d["braking_time_s"] / (2 * SINGLE_CAR_BRAKING_TIME_S), 1.0,
                               delta=0.01)
        self.assertEqual([w["wheel"] for w in d["wheels"]], list(range(1, 9)))
        self.assertEqual([w["car"] for w in d["wheels"]], [1] * 4 + [2] * 4)
        self.assertEqual([c["car"] for c in d["car_summary"]], [1, 2])
        for c in d["car_summary"]:
            self.assertAlmostEqual(c["distance_m"], d["braking_distance_m"], delta=0.1)
        (cp,) = d["couplers"]
        self.assertEqual(cp["coupler"], 1)
        self.assertLess(cp["min_elongation_m"], 0.0)
        # steady part of the stop (after the run-in, before the stop): the
        # coupler pushes the rear car with half the braking force
        self.assertEqual(rows[0], ["time_s", "c1_force_N", "c1_elongation_m"])
        steady = [float(r[1]) for r in rows[1:] if 5.0 <= float(r[0]) <= 40.0]
        self.assertGreater(len(steady), 300)
        self.assertAlmostEqual(-statistics.mean(steady) / HALF_BRAKING_FORCE_N, 1.0,
                               delta=0.03)
        # the brakes apply as a step: the run-in overshoots the steady force,
        # and that peak is the JSON's max_compression_N
        self.assertGreater(cp["max_compression_N"], 1.05 * HALF_BRAKING_FORCE_N)
        self.assertAlmostEqual(cp["max_compression_N"], -min(float(r[1]) for r in rows[1:]),
                               delta=0.3 * HALF_BRAKING_FORCE_N)

    def test_two_cars_brake_rise_max_compression(self):
        # a brake rise of 2 s leaves no run-in peak: the largest compression
        # is the steady 2 T / Rw
        d = self.run_json("--cars", 2, "--car-torques-knm", "7,0", "--brake-rise", 2,
                          "--tmax", 8)
        self.assertAlmostEqual(d["couplers"][0]["max_compression_N"] / HALF_BRAKING_FORCE_N,
                               1.0, delta=0.05)

    def test_three_cars_csv(self):
        with tempfile.TemporaryDirectory() as out:
            d = self.run_json("--cars", 3, "--tmax", 0.05, "--out", out)
            couplers = self.read_csv(os.path.join(out, "couplers.csv"))
            wheels = self.read_csv(os.path.join(out, "wheels.csv"))
            self.assertTrue(os.path.exists(os.path.join(out, "run.csv")))
        self.assertEqual(couplers[0], ["time_s", "c1_force_N", "c1_elongation_m",
                                       "c2_force_N", "c2_elongation_m"])
        self.assertGreater(len(couplers), 10)
        self.assertTrue(all(len(r) == 1 + 2 * 2 for r in couplers))
        self.assertEqual(wheels[0][-1], "w12_mu")
        self.assertTrue(all(len(r) == 1 + 8 * 12 for r in wheels))
        self.assertEqual(d["cars"], 3)
        self.assertEqual(len(d["wheels"]), 12)
        self.assertEqual([c["coupler"] for c in d["couplers"]], [1, 2])
        self.assertEqual(set(d["couplers"][0]),
                         {"coupler", "max_tension_N", "max_compression_N", "max_elongation_m",
                          "min_elongation_m", "dissipated_energy_J"})
        self.assertEqual(len(d["car_summary"]), 3)

    def test_one_car_writes_no_couplers_csv(self):
        with tempfile.TemporaryDirectory() as out:
            self.run_cli("--tmax", 0.01, "--out", out)
            self.assertEqual(sorted(os.listdir(out)), ["run.csv", "wheels.csv"])

    def test_default_ring_holds_the_train(self):
        # 4 cars: wheel span 20 + 3 * 25 = 95 m, plus 20 m each side = 135 m,
        # exactly 225 spacings of 0.6 m; a ring one spacing shorter fails
        self.run_cli("--cars", 4, "--tmax", 0.01)
        self.run_cli("--cars", 4, "--ring-length", 135, "--tmax", 0.01)
        # a ring the library refuses is invalid input (status 2, issue 14), said
        # against the flag that gave it
        p = self.run_cli("--cars", 4, "--ring-length", 134.4, "--tmax", 0.01, status=2)
        self.assertIn("too short for this train of 4 cars", p.stderr)
        self.assertIn("--ring-length", p.stderr)

    def test_long_track(self):
        # the last car starts where one car does, at 50 m: fits a 120 m track
        d = self.run_json("--cars", 3, "--track", "long", "--track-length", 120, "--tmax", 0.01)
        self.assertEqual(d["cars"], 3)
        p = self.run_cli("--cars", 3, "--track", "long", "--track-length", 108, "--tmax", 0.01,
                         status=2)
        self.assertIn("--track-length", p.stderr)

    def test_bad_input(self):
        cases = [
            (["--cars", 0], "--cars"),
            (["--cars", 65], "--cars"),
            (["--cars", 2.5], "--cars"),
            (["--cars", 3, "--car-torques-knm", "7,7"], "--car-torques-knm"),
            (["--car-torques-knm", "7,-1"], "--car-torques-knm"),
            (["--car-torques-knm", "7,x"], "--car-torques-knm"),
            (["--cars", 2, "--coupler-stiffness", -1], "--coupler-stiffness"),
            (["--cars", 2, "--coupler-damping", -1], "--coupler-damping"),
            (["--cars", 2, "--coupler-slack", 2], "--coupler-slack"),
            (["--cars", 2, "--brake-delay", -0.1], "--brake-delay"),
        ]
        for args, flag in cases:
            with self.subTest(args=args):
                p = self.run_cli(*args, "--tmax", 0.01, status=2)
                self.assertIn(flag, p.stderr)
                self.assertEqual(p.stdout, "")

    def test_help_lists_the_train_flags(self):
        text = self.run_cli("--help").stdout
        for flag in ("--cars", "--car-torques-knm", "--coupler-stiffness", "--coupler-damping",
                     "--coupler-slack", "--brake-delay"):
            self.assertIn(flag, text)


if __name__ == "__main__":
    unittest.main()
