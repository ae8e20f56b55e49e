"""Trains in the Python binding: Coupler, Train, per-car and per-coupler
queries, the train summary and the coupler histories, checked against the
physics of a braking train (libvtbrake 1.1)."""

import os
import re
import unittest

import vtbrake
from vtbrake import (Contact, Coupler, Integrator, Track, Train, Vehicle, VtbClosedError,
                     VtbInvalidError, VtbRangeError, VtbStateError)

import numpy as np

SPEED = 185 / 3.6  # m/s, the paper's case
TORQUE = 7e3       # N m per wheel
RW = 0.46          # default rolling radius, m

_cache = {}


def single_car():
    """The paper's stop of one car (185 km/h, 7 kN m, flat, dry, 120 m
    ring): summary, energy and final state, computed once for the module."""
    if "single" not in _cache:
        with Integrator(Vehicle(), Track(), Contact(), speed=SPEED, torque=TORQUE) as it:
            it.run_until_stop(60.0)
            _cache["single"] = (it.summary(), it.energy(), it.state())
    return _cache["single"]


def numbers(summary):
    """A summary without its wall time (the only key that may differ)."""
    s = dict(summary)
    del s["wall_time_s"]
    return s


class CouplerHandle(unittest.TestCase):
    def test_parameters(self):
        c = Coupler()
        self.assertEqual(c.parameters(), {"stiffness": 5.0e6, "stiffness_compression": 5.0e6,
                                          "damping": 5.0e4, "slack": 0.0, "height": 1.0})
        self.assertEqual(Coupler.PARAMETERS, ("stiffness", "stiffness_compression", "damping",
                                              "slack", "height"))
        c = Coupler(slack=0.02, stiffness=8e6)
        self.assertEqual((c.slack, c.stiffness), (0.02, 8e6))
        c.damping = 1e5
        self.assertEqual(c.get("damping"), 1e5)
        self.assertEqual(c.get(vtbrake.CouplerKey.DAMPING), 1e5)
        c.set("HEIGHT", 1.1)
        c.update(stiffness_compression=6e6)
        self.assertEqual((c.height, c.stiffness_compression), (1.1, 6e6))
        self.assertIn("free play", Coupler.slack.__doc__)
        self.assertIn("slack=0.02", repr(c))
        with self.assertRaises(TypeError):
            Coupler(bogus=1.0)

    def test_errors_carry_the_c_message(self):
        with self.assertRaises(VtbInvalidError) as cm:
            Coupler(slack=-1)
        e = cm.exception
        self.assertEqual(e.errmsg, "coupler slack must be finite and in [0, 1] m, got -1")
        self.assertEqual(e.function, "vtb_coupler_set")
        self.assertIsInstance(e, ValueError)
        c = Coupler()
        with self.assertRaisesRegex(VtbInvalidError, r"coupler stiffness must be finite and "
                                                     r"in \(0, 1e12\] N/m, got 0"):
            c.stiffness = 0.0
        with self.assertRaisesRegex(VtbInvalidError, "coupler height"):
            c.height = 6.0
        with self.assertRaisesRegex(vtbrake.VtbKeyError, "unknown coupler key 9"):
            c.set(9, 1.0)
        self.assertEqual(c.stiffness, 5.0e6)  # a refused value changes nothing

    def test_lifetime(self):
        c = Coupler()
        c.close()
        c.close()
        self.assertTrue(c.closed)
        with self.assertRaises(VtbClosedError):
            c.slack
        with self.assertRaises(VtbClosedError):
            Train(2, couplers=c)
        with Coupler() as c2:
            self.assertFalse(c2.closed)
        self.assertTrue(c2.closed)

    def test_vehicle_length(self):
        v = Vehicle()
        self.assertEqual(v.length, 25.0)
        v.length = 26.5
        self.assertEqual(v.get("length"), 26.5)
        self.assertEqual(v.parameters()["length"], 26.5)
        with self.assertRaisesRegex(VtbInvalidError, "vehicle length"):
            v.length = -1.0

    def test_keys_match_the_header(self):
        src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "include",
                           "vtbrake.h")
        with open(src) as f:
            text = re.sub(r"/\*.*?\*/", " ", f.read(), flags=re.S)
        for prefix, enum_cls in (("VTB_COUPLER_", vtbrake.CouplerKey),
                                 ("VTB_C_", vtbrake.CarQuantity),
                                 ("VTB_CP_", vtbrake.CouplerQuantity),
                                 ("VTB_Q_", vtbrake.Quantity),
                                 ("VTB_VEHICLE_", vtbrake.VehicleKey)):
            header = {m.group(1): int(m.group(2)) for m in
                      re.finditer(r"\b%s(\w+)\s*=\s*(\d+)" % prefix, text)}
            self.assertEqual(header, {m.name: m.value for m in enum_cls}, prefix)
        self.assertIn("#define VTB_MAX_CARS %d" % vtbrake.MAX_CARS, text)
        self.assertIn("#define VTB_ALL_CARS (%d)" % int(vtbrake.ALL_CARS), text)


class TrainApi(unittest.TestCase):
    """Composition, brakes and queries, without a stop (fast)."""

    def test_composition(self):
        t = Train([Vehicle(), Vehicle(length=26.5), Vehicle()], torque=[7e3, 0.0, 5e3])
        self.assertEqual((t.n_cars, t.n_couplers, t.n_wheels), (3, 2, 12))
        self.assertEqual(len(t.wheels), 12)
        t.init()
        eq = np.testing.assert_array_equal
        eq(t.wheel_values("target_torque"), [7e3] * 4 + [0.0] * 4 + [5e3] * 4)
        eq(t.car_values("offset"), [0.0, -25.75, -51.5])
        eq(t.car_values("first_wheel"), [0, 4, 8])
        self.assertEqual(t.car_values("first_wheel").dtype, np.int64)
        self.assertIsInstance(t.car(1, "first_wheel"), int)
        self.assertEqual(t.get("cars"), 3.0)
        c = t.cars[2]
        self.assertEqual(c.index, 2)
        self.assertEqual([w.index for w in c.wheels], [8, 9, 10, 11])
        self.assertAlmostEqual(c.chainage, t.chainage - 51.5)
        self.assertEqual(set(c.values()), set(vtbrake.Car.QUANTITIES))
        self.assertEqual(c.speed, SPEED)
        q, qd, qdd = t.car_state(2)
        self.assertEqual((len(q), len(qd), len(qdd)), (21, 21, 21))
        self.assertEqual(qd[2], c.speed)
        q0 = t.state()[0]
        self.assertEqual(list(t.car_state(0)[0]), list(q0))
        self.assertEqual(len(t.coupler_values("force")), 2)
        # the couplers start with what the static equilibria give: the cars
        # stand at different places in a support span, so their static
        # pitches differ a little (the rail is softer between supports)
        self.assertLess(t.coupler(0, vtbrake.CouplerQuantity.MAX_TENSION), 1.0)
        self.assertIn("cars=3", repr(t))

    def test_torques_and_delays(self):
        t = Train(2, torque=6e3, brake_delay=0.3)
        t.set_car_brake_delay([0.0, 0.7])
        t.set_car_brake_delay(0.2, car=0)
        t.init()  # the wheel and car getters need the run prepared
        eq = np.testing.assert_array_equal
        eq(t.car_values("brake_delay"), [0.2, 0.7])
        eq(t.wheel_values("target_torque"), [6e3] * 8)
        # torques may change during the run, delays not
        t.set_car_brake_torque(1e3, car=1)
        eq(t.wheel_values("target_torque"), [6e3] * 4 + [1e3] * 4)
        t.set_brake_torque(2e3, wheel=7)
        self.assertEqual(t.wheel(7, "target_torque"), 2e3)
        t.set_brake_torque(list(range(8)))
        eq(t.wheel_values("target_torque"), range(8))
        t.set_car_brake_torque([3e3, 4e3])
        self.assertEqual(t.wheels[4].target_torque, 4e3)
        with self.assertRaisesRegex(VtbStateError, "brake delays can only be set before"):
            t.set_car_brake_delay(0.1)
        t.reset()
        t.set_car_brake_delay(0.1)
        t.init()
        eq(t.car_values("brake_delay"), [0.1, 0.1])
        eq(Train(3, brake_delay=0.5).init().car_values("brake_delay"), [0.0, 0.5, 1.0])
        t = Train(2, torque=[1.0] * 8).init()
        eq(t.wheel_values("target_torque"), [1.0] * 8)

    def test_single_car_train_methods(self):
        it = Integrator(torque=5e3)
        self.assertEqual((it.n_cars, it.n_couplers), (1, 0))
        it.set_car_brake_torque(4e3)
        it.init()
        np.testing.assert_array_equal(it.wheel_values("target_torque"), [4e3] * 4)
        self.assertEqual(len(it.cars), 1)
        self.assertEqual(it.car(0, "offset"), 0.0)
        self.assertEqual(it.coupler_values("force").shape, (0,))
        with self.assertRaisesRegex(VtbRangeError, "a train of one car has no couplers"):
            it.coupler(0, "force")
        self.assertEqual(it.energy()["coupler_damping"], 0.0)

    def test_couplers_are_copied(self):
        def short(couplers, change=None):
            t = Train(2, couplers=couplers, torque=[9e3, 0.0], speed=20.0)
            if change is not None:
                change()
            t.step(500)
            return np.concatenate([t.coupler_values("force"),
                                   t.coupler_values("elongation")]).tolist()

        stiff = Coupler(stiffness=2e7, stiffness_compression=2e7)
        a = short(stiff)
        b = short(stiff, lambda: stiff.update(stiffness=1e6, stiffness_compression=1e6))
        self.assertEqual(a, b)
        self.assertNotEqual(a, short(Coupler()))
        self.assertEqual(short(None), short(Coupler()))
        self.assertEqual(short([None]), short(None))

    def test_errors(self):
        t = Train(2)
        t.init()
        with self.assertRaises(VtbRangeError) as cm:
            t.car(2, "speed")
        self.assertEqual(cm.exception.errmsg, "car must be 0..1, got 2")
        # negative indices count from the end, as in Python (issue 28)
        np.testing.assert_array_equal(t.car_state(-1)[0], t.car_state(1)[0])
        with self.assertRaisesRegex(VtbRangeError, "car index -3 is out of range for 2"):
            t.car_state(-3)
        with self.assertRaisesRegex(VtbRangeError, "coupler must be 0..0, got 1"):
            t.coupler(1, "force")
        with self.assertRaisesRegex(VtbRangeError, "car must be 0..1 or VTB_ALL_CARS, got 5"):
            t.set_car_brake_torque(1e3, car=5)
        with self.assertRaisesRegex(VtbRangeError, "wheel must be 0..7"):
            t.wheel(8, "creepage")
        with self.assertRaisesRegex(VtbInvalidError, "torque must be finite"):
            t.set_car_brake_torque(-1.0, car=0)
        with self.assertRaises(ValueError):
            t.car(0, "colour")
        # 0 cars ([]) is the track alone since 1.3 (test_rail_case.py)
        for n in (65, -1):
            with self.assertRaisesRegex(VtbRangeError, "a train has 0..64 cars, got") as cm:
                Train(n)
            self.assertEqual(cm.exception.function, "vtb_integrator_create_train")
        with self.assertRaisesRegex(ValueError, "3 cars need 2 couplers, got 1"):
            Train(3, couplers=[Coupler()])
        with self.assertRaises(TypeError):
            Train(Vehicle())
        with self.assertRaises(TypeError):
            Train([Vehicle(), Track()])
        closed = Vehicle()
        closed.close()
        with self.assertRaises(VtbClosedError):
            Train([Vehicle(), closed])
        with self.assertRaisesRegex(ValueError, r"expected 1, 2 \(each car\) or 8"):
            Train(2, torque=[1.0, 2.0, 3.0])
        with self.assertRaisesRegex(ValueError, "expected 2 values"):
            Train(2).set_car_brake_delay([0.0, 0.1, 0.2])
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'car'"):
            Train(2, car=3)
        with self.assertRaisesRegex(VtbInvalidError, "would overlap"):
            Train([Vehicle(length=15.0), Vehicle()]).init()
        with self.assertRaisesRegex(VtbInvalidError, "too short for this train of 4 cars"):
            Train(4, Track(length=120.0)).init()  # a given ring is kept


class TrainOfOne(unittest.TestCase):
    def test_equals_the_single_car(self):
        s1, e1, state1 = single_car()
        with Train([Vehicle()], Track(), Contact(), speed=SPEED, torque=TORQUE) as t:
            t.run_until_stop(60.0)
            s = t.summary()
            self.assertEqual(list(s), list(s1))  # no train keys for one car
            self.assertEqual(numbers(s), numbers(s1))  # every number, exactly
            self.assertEqual(t.energy(), e1)
            for a, b in zip(t.state(), state1):
                self.assertEqual(list(a), list(b))
        self.assertAlmostEqual(s1["braking_time_s"], 22.26, delta=0.005)


class TwoCarsFrontBraked(unittest.TestCase):
    """Only car 0 brakes: the coupler pushes car 1 with half the braking
    force, 2 T / Rw, and the stop takes twice as long as one car's."""

    @classmethod
    def setUpClass(cls):
        cls.train = Train(2, Track(), Contact(), speed=SPEED, torque=[TORQUE, 0.0])
        cls.h = cls.train.history(["speed", "car.speed", "wheel.torque"], interval=0.01,
                                  t_max=120.0)
        cls.s = cls.train.summary()

    @classmethod
    def tearDownClass(cls):
        cls.train.close()

    def test_coupler_force(self):
        h, T = self.h, self.s["braking_time_s"]
        n = len(h["time"])
        self.assertEqual(h["coupler_force"].shape, (n, 1))
        self.assertEqual(h["coupler_elongation"].shape, (n, 1))
        self.assertEqual(h["car.speed"].shape, (n, 2))
        self.assertEqual(h["wheel.torque"].shape, (n, 8))
        np.testing.assert_array_equal(h["car.speed"][:, 0], h["speed"])
        middle = (h["time"] > 0.2 * T) & (h["time"] < 0.8 * T)
        compression = -h["coupler_force"][middle, 0]
        want = 2 * TORQUE / RW  # 30.43 kN
        self.assertAlmostEqual(compression.mean() / want, 1.0, delta=0.03)
        self.assertLess(np.max(np.abs(compression / want - 1.0)), 0.03)
        # pushed, so shortened: force = k * elongation (no slack)
        self.assertTrue(np.all(h["coupler_elongation"][middle, 0] < 0.0))
        print("\n2 cars, car 0 braked: coupler compression %.1f N (mean, 20-80 %% of the stop)"
              ", %.1f..%.1f N, 2T/Rw = %.1f N" % (compression.mean(), compression.min(),
                                                 compression.max(), want))

    def test_braking_time(self):
        s1 = single_car()[0]
        ratio = self.s["braking_time_s"] / s1["braking_time_s"]
        self.assertAlmostEqual(ratio, 2.0, delta=0.02)
        print("\n2 cars, car 0 braked: braking time %.4f s = %.5f x one car's %.4f s"
              % (self.s["braking_time_s"], ratio, s1["braking_time_s"]))

    def test_summary(self):
        s = self.s
        self.assertEqual(
            list(s), ["braking_distance_m", "braking_time_s", "stopped", "mean_deceleration_ms2",
                      "time_s", "distance_m", "cars", "wheels", "couplers", "car_summary",
                      "energy_residual_rel", "steps", "mean_iterations", "wall_time_s"])
        self.assertEqual(s["cars"], 2)
        self.assertEqual([w["wheel"] for w in s["wheels"]], list(range(1, 9)))
        self.assertEqual([w["car"] for w in s["wheels"]], [1] * 4 + [2] * 4)
        self.assertEqual(list(s["wheels"][0])[:2], ["wheel", "car"])
        (c,) = s["couplers"]
        self.assertEqual(list(c), ["coupler", "max_tension_N", "max_compression_N",
                                   "max_elongation_m", "min_elongation_m",
                                   "dissipated_energy_J"])
        self.assertEqual(c["coupler"], 1)
        self.assertEqual(c["max_compression_N"], self.train.coupler(0, "max_compression"))
        self.assertGreater(c["max_compression_N"], 2 * TORQUE / RW)
        self.assertEqual([c["car"] for c in s["car_summary"]], [1, 2])
        self.assertEqual(s["car_summary"][0]["distance_m"], s["distance_m"])
        self.assertLess(c["min_elongation_m"], 0.0)
        self.assertGreater(c["dissipated_energy_J"], 0.0)
        # car 1's wheels are not braked: they only roll
        self.assertLess(s["wheels"][4]["frictional_work_J"],
                        0.01 * s["wheels"][0]["frictional_work_J"])
        self.assertLess(abs(s["energy_residual_rel"]), 1e-6)


class ThreeCarsAlike(unittest.TestCase):
    """Identical cars braked alike stop as one car, the couplers idle."""

    def test_distance_and_coupler_forces(self):
        s1 = single_car()[0]
        with Train(3, Track(), Contact(), speed=SPEED, torque=TORQUE) as t:
            h = t.history(["speed"], interval=0.05, t_max=60.0)
            s = t.summary()
        self.assertTrue(s["stopped"])
        rel = s["braking_distance_m"] / s1["braking_distance_m"] - 1.0
        self.assertLess(abs(rel), 0.005)
        limit = 0.01 * 4 * TORQUE / RW  # 1 % of one car's braking force, 609 N
        peak = max(max(c["max_tension_N"], c["max_compression_N"]) for c in s["couplers"])
        self.assertLess(peak, limit)
        self.assertEqual(h["coupler_force"].shape[1], 2)
        self.assertLess(np.max(np.abs(h["coupler_force"])), limit)
        print("\n3 cars alike: braking distance %.3f m, one car %.3f m (%+.2e); largest coupler "
              "force %.2f N (limit %.0f N)" % (s["braking_distance_m"],
                                             s1["braking_distance_m"], rel, peak, limit))


class EnergyWithSlackAndDelay(unittest.TestCase):
    def test_residual(self):
        with Train(2, Track(), Contact(), couplers=Coupler(slack=0.02), speed=100 / 3.6,
                   torque=TORQUE, brake_delay=0.5) as t:
            self.assertTrue(t.run_until_stop(60.0))
            np.testing.assert_array_equal(t.car_values("brake_delay"), [0.0, 0.5])
            e = t.energy()
            rel = e["residual"] / e["initial_kinetic"]
            self.assertEqual(rel, t.summary()["energy_residual_rel"])
            self.assertLess(abs(rel), 1e-6)
            self.assertGreater(e["coupler_damping"], 0.0)
            self.assertEqual(e["coupler_damping"], t.coupler(0, "dissipated_energy"))
            c = t.summary()["couplers"][0]
            # the free play is taken up both ways: run-in, then run-out
            self.assertLess(c["min_elongation_m"], -0.01)
            self.assertGreater(c["max_elongation_m"], 0.01)
            print("\n2 cars, slack 0.02 m, car 1 delayed 0.5 s: residual %.2e of the initial "
                  "kinetic energy; coupler peaks %.0f N compression, %.0f N tension"
                  % (rel, c["max_compression_N"], c["max_tension_N"]))


if __name__ == "__main__":
    unittest.main()
