"""Issue 28: Python as researchers and bridge hosts use it.  Numbers are
numbers (numpy scalars, 0-d arrays; strings refused), wheel=-1 is the last
wheel, an attribute typo is refused, sweep() returns the worker's own
error, history() is labelled with a time-indexed frame, the object API's
Train gives vtbrake-run's numbers, and the zero-copy host path (out=
arrays, float64 arrays as they are: no allocation, measured with
tracemalloc)."""

import json
import os
import subprocess
import sys
import tempfile
import tracemalloc
import unittest
import warnings

import numpy as np

import vtbrake
from vtbrake import Integrator, Track, Train, VtbRangeError

import vtbtest

HAVE_1_3 = vtbrake.version_number() >= 10300


class Numbers(unittest.TestCase):
    def test_numpy_scalars_and_0d_arrays(self):
        for v in (np.int64(7000), np.float32(7000), np.array(7000.0), np.int32(7000), 7000,
                  7000.0, np.arange(5, 13)[2] * 1000):
            with self.subTest(v=repr(v)):
                it = Integrator(torque=v, speed=np.float64(20.0)).init()
                self.assertEqual(it.wheel(0, "target_torque"), 7000.0)
                it.set_brake_torque(v, wheel=np.int64(2))
                it.set_car_brake_torque(v)
                it.set_option("tolerance", np.float32(50.0))
        t = Train(2, torque=np.arange(1, 3) * 1000.0, brake_delay=np.float64(0.5)).init()
        self.assertEqual(t.car(1, "brake_delay"), 0.5)
        self.assertEqual(list(t.wheel_values("target_torque")), [1e3] * 4 + [2e3] * 4)
        t.set_car_brake_torque(np.float32(3000.0), car=np.int64(1))
        self.assertEqual(t.wheel(7, "target_torque"), 3000.0)
        tr = Track(gradient=np.float64(5.0), kz1=np.int64(34300000))
        self.assertEqual(tr.kz1, 3.43e7)
        tr.set_gradient(np.array([0.0, 5.0]), x_start=np.array([0, 100]))
        vtbrake.Vehicle(mc=np.float32(2e4))
        vtbrake.Contact(mu0=np.array(0.4)).polach_force(np.float64(1e5), 0.01, 0.5)

    def test_strings_are_refused(self):
        it = Integrator()
        for call in (lambda: it.set_brake_torque("7000"), lambda: Integrator(torque="7000"),
                     lambda: it.set_option("dt", "2e-4"), lambda: Track(gradient="5"),
                     lambda: vtbrake.Vehicle(mc="2e4"), lambda: it.set_brake("wsp", "1"),
                     lambda: it.set_brake_torque(["1", "2", "3", "4"])):
            with self.assertRaisesRegex(TypeError, "number"):
                call()

    def test_negative_indices_count_from_the_end(self):
        it = Integrator(torque=1e3).init()
        it.set_brake_torque(5e3, wheel=-1)
        self.assertEqual(list(it.wheel_values("target_torque")), [1e3, 1e3, 1e3, 5e3])
        self.assertEqual(it.wheel(-1, "target_torque"), 5e3)
        it.set_brake_torque(2e3, wheel=None)  # every wheel
        it.set_brake_torque(3e3, wheel=vtbrake.ALL_WHEELS)
        self.assertEqual(list(it.wheel_values("target_torque")), [3e3] * 4)
        self.assertNotIsInstance(vtbrake.ALL_WHEELS, int)
        self.assertEqual(int(vtbrake.ALL_WHEELS), -1)
        with self.assertRaises(VtbRangeError):
            it.wheel(-5, "creepage")
        with self.assertRaises(VtbRangeError):
            it.wheel(4, "creepage")


class Attributes(unittest.TestCase):
    def test_typo_is_refused(self):
        it = Integrator()
        with self.assertRaises(AttributeError):
            it.stop_sped = 0.5
        it.stop_speed = 0.5
        self.assertEqual(it.stop_speed, 0.5)
        for obj in (vtbrake.Vehicle(), Track(), vtbrake.Contact(), vtbrake.Coupler(), Train(2)):
            with self.subTest(obj=type(obj).__name__), self.assertRaises(AttributeError):
                obj.no_such_parameter = 1.0

    def test_a_subclass_of_your_own_may_add_attributes(self):
        class Mine(Integrator):
            pass
        m = Mine()
        m.note = "mine"
        self.assertEqual(m.note, "mine")


SCRIPT = """
import vtbrake
def f(**case):
    return {"ok": True}
if __name__ == "__main__":
    r = vtbrake.sweep([{}, {}], function=f, max_workers=2, retries=0)
    print("RESULT", repr([(x.get("error_type"), x.get("error", "")[:60]) for x in r]))
    r = vtbrake.sweep([dict(speed_kmh=10.0), dict(speed_kmh=12.0)], max_workers=2)
    print("RUNCASE", [round(x["braking_distance_m"], 3) for x in r])
"""


class Sweep(unittest.TestCase):
    def run_script(self, args, **kw):
        p = subprocess.run([vtbtest.PYTHON] + args, capture_output=True, text=True, timeout=240,
                           env=vtbtest.python_env(), **kw)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        return p.stdout

    def test_function_from_stdin_gives_the_workers_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = self.run_script(["-"], input=SCRIPT, cwd=tmp)
        self.assertIn("RESULT [('AttributeError', \"Can't get attribute 'f'", out)
        self.assertNotIn("WorkerDied", out)
        self.assertRegex(out, r"RUNCASE \[\d+\.\d+, \d+\.\d+\]")  # run_case works from stdin

    def test_function_from_a_main_without_file(self):
        out = self.run_script(["-c", SCRIPT])
        self.assertIn("RESULT [('AttributeError', \"Can't get attribute 'f'", out)

    def test_unpicklable_function(self):
        with self.assertRaisesRegex(TypeError, "cannot be pickled"):
            vtbrake.sweep([{}, {}], function=lambda **c: c, max_workers=2)


class History(unittest.TestCase):
    def test_labelled_frame(self):
        it = Integrator(speed=5.0, torque=7e3)
        h = it.history(["speed", "wheel.creepage", "wheel[-1].torque", "q"], t_max=0.01)
        self.assertEqual(len(h["time"]), 51)  # every step, 0.2 ms
        self.assertEqual(h.columns("wheel.creepage"),
                         ["wheel[%d].creepage" % k for k in range(4)])
        self.assertEqual(h.units["speed"], "m/s")
        self.assertEqual(h.units["wheel[-1].torque"], "N m")
        f = h.to_frame()
        self.assertEqual(f.index.name, "time")
        np.testing.assert_array_equal(f.index.to_numpy(), h["time"])
        np.testing.assert_array_equal(f["wheel[3].creepage"].to_numpy(),
                                      h["wheel.creepage"][:, 3])
        self.assertIn("q[20]", f.columns)
        self.assertEqual(f.shape, (51, 1 + 4 + 1 + 21))
        self.assertIs(type(vtbrake.to_frame(h)), type(f))

    def test_aliasing_warns_and_glued_numbers_are_refused(self):
        it = Integrator(speed=5.0, torque=7e3)
        with self.assertWarnsRegex(RuntimeWarning, "aliases"):
            it.history(["wheel.creepage"], interval=1e-3, t_max=0.01)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            it.history(["speed"], interval=1e-2, t_max=0.02)  # a smooth record: no warning
        with self.assertRaisesRegex(ValueError, r"wheel\[1\]\.creepage.*wheel\[0\]"):
            it.history(["wheel1.creepage"])


class TrainDefaults(unittest.TestCase):
    def test_train_equals_the_cli_to_the_printed_digit(self):
        """Train(3) from objects, nothing but the torque set, against
        vtbrake-run --cars 3: the ring (110.4 m) and the start (100 m) are
        the case model's (2 s of braking)."""
        cli = vtbtest.env_path("VTBRAKE_TEST_RUN")
        p = subprocess.run([cli, "--cars", "3", "--tmax", "2"], capture_output=True, text=True,
                           timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        t = Train(3, torque=7e3, speed=185 / 3.6)
        self.assertAlmostEqual(t.track_parameters()["length"], 110.4, places=9)
        self.assertEqual(t.start_chainage, 100.0)
        t.run_until_stop(2.0)
        s = t.summary()
        self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(p.stdout))
        self.assertEqual(json.loads(p.stdout)["couplers"][0]["max_tension_N"],
                         float("%.1f" % s["couplers"][0]["max_tension_N"]))

    def cli_layout(self, *args):
        cli = vtbtest.env_path("VTBRAKE_TEST_RUN")
        p = subprocess.run([cli, "--print-case=resolved"] + [str(a) for a in args],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        c = json.loads(p.stdout)
        return c["track"]["length"], c["integrator"]["start_chainage"]

    def test_train_layout_is_the_clis(self):
        # one rule (the case library's vtbc_train_layout()): Train(n)'s ring
        # and start equal vtbrake-run --cars n's resolved case, to the bit
        for n in (1, 2, 4, 8):
            with self.subTest(cars=n):
                t = Train(n)
                self.assertEqual((t.track_parameters()["length"], t.start_chainage),
                                 self.cli_layout("--cars", n))
        # cars of other lengths, a ring of another spacing, a long track (start only)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "mixed.json")
            with open(path, "w") as f:
                json.dump({"cars": [{}, {"vehicle": {"length": 30.0, "lc": 10.0}}, {}],
                           "track": {"spacing": 0.65}}, f)
            t = Train([vtbrake.Vehicle(), vtbrake.Vehicle(length=30.0, lc=10.0),
                       vtbrake.Vehicle()], track=Track(spacing=0.65))
            self.assertEqual((t.track_parameters()["length"], t.start_chainage),
                             self.cli_layout("--case", path))
        t = Train(4, track=Track("long"))
        self.assertEqual((t.track_parameters()["length"], t.start_chainage),
                         self.cli_layout("--cars", 4, "--track", "long"))

    def test_train_layout_without_the_case_library(self):
        # a package without the tools: a train that needs the case model's
        # layout says so; one given its start and ring runs
        code = ("import vtbrake\n"
                "t = vtbrake.Train(2, track=vtbrake.Track(length=120.0), start_chainage=75.0)\n"
                "print('given', t.start_chainage, t.track_parameters()['length'])\n"
                "print('one car', vtbrake.Train(1).start_chainage)\n"
                "try:\n    vtbrake.Train(2)\n"
                "except ImportError as e:\n    print('ImportError', e)\n")
        with tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, VTBRAKE_CASE_LIBRARY=os.path.join(tmp, "none.so"))
            p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               env=env, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("given 75.0 120.0", p.stdout)
        self.assertIn("one car 50.0", p.stdout)
        self.assertIn("ImportError Train(): a train's default layout", p.stdout)
        self.assertIn("start_chainage=", p.stdout)

    def test_given_values_are_kept(self):
        tr = Track(length=120.0)
        t = Train(3, track=tr, start_chainage=60.0)
        self.assertEqual(t.track_parameters()["length"], 120.0)
        self.assertEqual(t.start_chainage, 60.0)
        fresh = Track()
        Train(3, track=fresh)
        self.assertEqual(fresh.length, 120.0)  # the caller's track is left as it was
        self.assertFalse(fresh.length_given)
        self.assertEqual(Train(1).start_chainage, Integrator().start_chainage)


def long_host():
    it = Integrator(track=Track("long", length=1200.0), speed=80 / 3.6, torque=7e3,
                    start_chainage=490.0)
    first, n = it.supports_between(500.0, 580.0)
    return it.init(), first, n


class HostPath(unittest.TestCase):
    def test_supports_between_follows_the_rule(self):
        it, first, n = long_host()
        ch = it.support_chainages()
        self.assertEqual((first, n), (833, 133))
        self.assertTrue(np.all((ch[first:first + n] >= 500.0) & (ch[first:first + n] <= 580.0)))
        self.assertLess(ch[first - 1], 500.0)
        self.assertGreater(ch[first + n], 580.0)
        x0 = ch[first]
        self.assertEqual(it.supports_between(x0, 580.0, behind=True), (first + 1, n - 1))
        ring = Integrator()  # the ring's range wraps round the end
        f, m = ring.supports_between(-10.0, 10.0)
        self.assertEqual(m, 33)
        self.assertGreater(f + m, ring.support_count)

    def test_track_parameters(self):
        it = Integrator(track=Track(kz1=5e7, cx1=1e5))
        p = it.track_parameters()
        self.assertEqual((p["kz1"], p["cx1"], p["spacing"]), (5e7, 1e5, 0.6))

    def test_forces_in_place_equal_the_copies(self):
        it, first, n = long_host()
        it.step(200)
        fv, fl = np.full(n, np.nan), np.full(n, np.nan)
        out = it.support_forces(first, n, out=(fv, fl))
        self.assertIs(out[0], fv)
        ch, fv0, fl0 = it.supports()
        np.testing.assert_array_equal(fv, fv0[first:first + n])
        np.testing.assert_array_equal(fl, fl0[first:first + n])
        c = np.empty(n)
        r = it.support_range(first, n, out=(c, None, None))
        self.assertIsNone(r[1])
        np.testing.assert_array_equal(c, ch[first:first + n])
        with self.assertRaisesRegex(TypeError, "float64"):
            it.support_forces(first, n, out=(np.empty(n, dtype=np.float32), fl))
        with self.assertRaisesRegex(TypeError, "contiguous"):
            it.support_forces(first, n, out=(np.empty(2 * n)[::2], fl))
        with self.assertRaisesRegex(ValueError, "has 3 values, expected"):
            it.support_forces(first, n, out=(np.empty(3), fl))

    def test_argument_order_and_old_forms(self):
        a, first, n = long_host()
        b, _, _ = long_host()
        z = np.full(n, -1e-4)
        zd = np.zeros(n)
        a.update_support_motion(first, n, z, zd)
        with self.assertWarns(DeprecationWarning):
            b.update_support_motion(first, z, zd)  # 1.2's order
        a.advance(20)
        b.advance(20)
        np.testing.assert_array_equal(a.support_forces(first, n)[0], b.support_forces(first, n)[0])
        with self.assertWarns(DeprecationWarning):
            b.set_support_motion(list(z))  # 1.2's set_support_motion(z, ...)
        b.set_support_motion(0, 0)  # fixed ground again
        b.update_support_motion(first, n=3)  # zeros
        with self.assertRaises(ValueError):
            b.update_support_motion(first, n, z[:2])

    def test_no_allocation_in_the_exchange(self):
        it, first, n = long_host()
        fv, fl = np.empty(n), np.empty(n)
        z, zd, x, xd = np.full(n, -1e-5), np.zeros(n), np.zeros(n), np.zeros(n)
        out = (fv, fl)

        def exchange(steps):
            for _ in range(steps):
                it.support_forces(first, n, out=out)
                it.update_support_motion(first, n, z, zd, x, xd)
                it.advance(1)

        exchange(5)  # the arrays checked and their addresses kept
        tracemalloc.start()
        try:
            before, _ = tracemalloc.get_traced_memory()
            tracemalloc.reset_peak()
            exchange(200)
            after, peak = tracemalloc.get_traced_memory()
        finally:
            tracemalloc.stop()
        # nothing kept, and no array (8 n = 1064 bytes) made even for a while
        self.assertLessEqual(after - before, 0)
        self.assertLess(peak - before, 8 * n)

        tracemalloc.start()  # the allocating path, for contrast
        try:
            before, _ = tracemalloc.get_traced_memory()
            tracemalloc.reset_peak()
            for _ in range(5):
                it.support_range(first, n)
                it.update_support_motion(first, n, list(z))
            _, peak = tracemalloc.get_traced_memory()
        finally:
            tracemalloc.stop()
        self.assertGreater(peak - before, 2 * 8 * n)


class BridgeExample(unittest.TestCase):
    def test_example_closes_its_energy(self):
        """The worked host's girder closes its own energy, and the
        library's interface work closes it too, to the staggered lag."""
        path = os.path.join(vtbtest.env_path("VTBRAKE_TEST_EXAMPLES"), "bridge_host.py")
        p = subprocess.run([vtbtest.PYTHON, path, "--quick"], capture_output=True, text=True,
                           timeout=240, env=vtbtest.python_env())
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("101 pads", p.stdout)
        res = float(p.stdout.split("residual ")[1].split(" J")[0])
        self.assertLess(abs(res), 1e-6)
        if HAVE_1_3:
            share = float(p.stdout.split("interface_work']): ")[1].split(" J, ")[1].split(" %")[0])
            self.assertLess(abs(share), 1.0)


@unittest.skipUnless(HAVE_1_3, "needs libvtbrake 1.3")
class InterfaceWork(unittest.TestCase):
    def test_a_rigid_body_host_closes_exactly(self):
        """A host that moves its bases by a prescribed rigid motion
        receives F . db: the library's interface work equals the sum over
        the steps of the mean pad forces times the bases' displacement."""
        it, first, n = long_host()
        x = np.zeros(n)
        xd = np.zeros(n)
        z, zd = np.zeros(n), np.zeros(n)
        fv0, fl0 = it.support_forces(first, n)
        w_host = 0.0
        b_old = 0.0
        for k in range(400):
            b = 2e-4 * np.sin(2 * np.pi * 2.0 * (k + 1) * it.dt)
            bd = 2e-4 * 2 * np.pi * 2.0 * np.cos(2 * np.pi * 2.0 * (k + 1) * it.dt)
            z.fill(b)
            zd.fill(bd)
            x.fill(0.5 * b)
            xd.fill(0.5 * bd)
            it.update_support_motion(first, n, z, zd, x, xd)
            it.advance(1)
            fv1, fl1 = it.support_forces(first, n)
            # the force on the base: -fv up, fl forward
            w_host += float(np.sum(0.5 * (-fv0 - fv1)) * (b - b_old)
                            + np.sum(0.5 * (fl0 + fl1)) * 0.5 * (b - b_old))
            fv0, fl0, b_old = fv1, fl1, b
        w = it.energy()["interface_work"]
        self.assertNotEqual(w, 0.0)
        self.assertAlmostEqual(w / w_host, 1.0, delta=1e-9)
        self.assertEqual(Integrator().init().energy()["interface_work"], 0.0)


@unittest.skipUnless(HAVE_1_3, "needs libvtbrake 1.3")
class RailPoints(unittest.TestCase):
    def test_rail_points_equal_the_monitors(self):
        xs = [31.7, 55.0, 80.2]
        it = Integrator(track=Track(monitors=xs), speed=20.0, torque=7e3).init()
        it.step(300)
        for q in ("vertical_displacement", "longitudinal_velocity", "vertical_acceleration"):
            got = it.rail_points(np.array(xs), q)
            np.testing.assert_array_equal(got, it.monitor_values(q))
        out = np.empty(3)
        self.assertIs(it.rail_points(np.array(xs), out=out), out)
        np.testing.assert_array_equal(it.rail_points(xs, "chainage"), xs)
        long_it = Integrator(track=Track("long", length=300.0), start_chainage=100.0).init()
        with self.assertRaises(VtbRangeError):
            long_it.rail_points([50.0, 400.0])


if __name__ == "__main__":
    unittest.main()
