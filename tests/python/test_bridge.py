"""The bridge-host calls of libvtbrake 1.2 in the Python binding: the range
read and its resultant (a 2-car train on the long track), the range update
of the base motion, the deflected start given before init, advance()."""

import unittest

import vtbrake
from vtbrake import Integrator, Track, Train, VtbRangeError, VtbStateError

import numpy as np


def long_train():
    return Train(2, track=Track("long", length=300.0), start_chainage=120.0, torque=7e3)


class Range(unittest.TestCase):
    def test_range_equals_full_copy(self):
        t = long_train()
        n = t.support_count  # known before init
        self.assertEqual(n, 499)
        ch0, fv0, fl0 = t.support_range(150, 40, forces=False)
        self.assertIsNone(fv0)
        with self.assertRaises(VtbStateError):
            t.support_range(150, 40)  # forces need init
        t.init()
        t.step(50)
        ch, fv, fl = t.supports()
        rch, rfv, rfl = t.support_range(150, 40)
        np.testing.assert_array_equal(rch, ch[150:190])
        np.testing.assert_array_equal(ch0, rch)
        np.testing.assert_array_equal(rfv, fv[150:190])
        np.testing.assert_array_equal(rfl, fl[150:190])
        with self.assertRaises(VtbRangeError):
            t.support_range(n - 2, 4)  # past the end of the long track

    def test_resultant(self):
        t = long_train().init()
        n = t.support_count
        x_ref = 100.0
        Rv, Rl, Rm = t.support_resultant(0, n, x_ref)
        ch, fv, fl = t.supports()
        self.assertAlmostEqual(Rv, float(np.sum(fv)), delta=1e-9 * abs(Rv))
        self.assertAlmostEqual(Rm, float(np.sum(fv * (ch - x_ref))), delta=1e-9 * abs(Rv) * 50)
        # the static supports carry the whole train: 2 half vehicles
        weight = 2 * vtbrake.Vehicle().total_mass * 9.81
        self.assertAlmostEqual(Rv / weight, 1.0, delta=1e-9)
        self.assertEqual(Rl, 0.0)


class Motion(unittest.TestCase):
    def test_update_keeps_the_other_range(self):
        a = Integrator(speed=20.0).init()
        b = Integrator(speed=20.0).init()
        z = np.full(5, -1e-4)
        a.set_support_motion(z=np.concatenate([z, np.zeros(5), z]), first=10)
        b.update_support_motion(10, z=z)
        b.update_support_motion(20, z=z)
        a.step(20)
        b.step(20)
        np.testing.assert_array_equal(a.supports()[1], b.supports()[1])
        b.update_support_motion(0, n=3)  # zeros, the rest as it was
        with self.assertRaises(ValueError):
            b.update_support_motion(0, z=z, x=z[:2])

    def test_deflected_start(self):
        """A uniform settlement given before init: the rail sits on it at
        the start, so the supports' forces are those of fixed ground."""
        it = Integrator(speed=20.0)
        n = it.support_count
        it.set_support_motion(z=np.full(n, -2e-3))
        fixed = Integrator(speed=20.0).init()
        it.init()  # the motion calls do not prepare the run
        np.testing.assert_allclose(it.supports()[1], fixed.supports()[1], rtol=0,
                                   atol=1e-6 * fixed.supports()[1].max())
        self.assertAlmostEqual(it.wheel(0, "rail_vertical") - fixed.wheel(0, "rail_vertical"),
                               -2e-3, delta=1e-9)

    def test_stand_on_a_grade(self):
        """stand_time: speed 0 takes steps, the held wheels do not move, and
        their creep forces carry the along-track weight."""
        it = Integrator(speed=0.0, torque=0.0, stand_time=2.0, tolerance=1.0,
                        track=Track("circular", gradient=20.0)).init()
        x0 = [it.wheel(k, "chainage") for k in range(4)]
        self.assertEqual(it.advance(100000), 10000)
        self.assertTrue(it.stopped)
        self.assertEqual([it.wheel(k, "chainage") for k in range(4)], x0)
        F = sum(it.wheel(k, "creep_force") for k in range(4))
        self.assertAlmostEqual(F / (vtbrake.Vehicle().total_mass * 9.81 * 0.02), 1.0, delta=2e-3)
        self.assertEqual(Integrator(speed=0.0).init().advance(10), 0)  # without: stopped

    def test_stand_hold_at_rest(self):
        """stand_hold_at_rest=1 (VTB_OPT_STAND_HOLD_AT_REST, since 1.3): a switch
        in the key tables, only before init; a stop from 20 km/h at 7 kN m puts
        no spike above the braking force on the ground (off: +13.4 kN), and
        the wheels end held."""
        info = vtbrake.key_info(vtbrake.Option.STAND_HOLD_AT_REST)
        self.assertEqual((info.name, info.default, info.min, info.max),
                         ("stand_hold_at_rest", 0.0, 0.0, 1.0))
        self.assertIn(vtbrake.KeyFlag.SWITCH, info.flags)
        self.assertNotIn(vtbrake.KeyFlag.RUNTIME, info.flags)

        def peak_above_braking(at_rest):
            it = Integrator(speed=20.0 / 3.6, torque=7000.0, stand_time=0.3,
                            stand_hold_at_rest=at_rest).init()
            self.assertEqual(it.get_option("stand_hold_at_rest"), at_rest)
            n = it.support_count
            fv, fl = np.empty(n), np.empty(n)
            braking, after = [], []
            while not it.stopped:
                it.step(1)
                it.support_forces(0, n, out=(fv, fl))
                v = it.get("speed")
                (braking if 2.0 < v < 4.0 else after if v < 0.5 else []).append(fl.sum())
            self.assertEqual([it.wheel(k, "speed") for k in range(4)], [0.0] * 4)
            with self.assertRaises(vtbrake.VtbError):
                it.set_option("stand_hold_at_rest", 1 - at_rest)
            return max(after) - np.median(braking)

        self.assertGreater(peak_above_braking(0), 10e3)
        self.assertLess(peak_above_braking(1), 100.0)

    def test_advance(self):
        it = Integrator(speed=1.0, torque=7e3)
        self.assertEqual(it.advance(10), 10)
        taken = it.advance(100000)
        self.assertTrue(it.stopped)
        self.assertLess(taken, 100000)
        self.assertEqual(it.advance(5), 0)


if __name__ == "__main__":
    unittest.main()
