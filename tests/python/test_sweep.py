"""vtbrake.sweep(): a handful of short cases (torques, gradients, wet rail,
an irregular track) give exactly the serial results -- every float equal --
in the local process pool and on a 2-worker Dask LocalCluster; failing cases
are reported in place and the others complete; a worker that dies has its
case rerun; the cluster closes without leaving processes or listening
ports behind; vtbrake.to_frame() flattens the results."""

import contextlib
import io
import logging
import os
import socket
import time
import unittest
import warnings

import vtbrake

try:
    import distributed
except ImportError:  # python3-distributed
    distributed = None
try:
    import pandas
except ImportError:  # python3-pandas
    pandas = None
try:
    import psutil
except ImportError:
    psutil = None

CASES = [
    dict(tmax=1.0, torque_knm=5),
    dict(tmax=1.0, torque_knm=7, gradient_permille=20),
    dict(tmax=1.0, torque_knm=11, gradient_permille=40),
    dict(tmax=1.5, torque_knm=11, surface="wet"),                   # the wheels lock
    dict(tmax=1.0, torque_knm=7, gradient_permille=5, irregularity="german-low",
         short_wave=True, seed=4, profile_length=300),
    dict(tmax=1.0, dt=-1.0),                                        # the library refuses
    dict(tmax=1.0, surface="icy"),                                  # the CLI's check
    dict(tmax=1.0, torque=7),                                       # unknown keyword
]
FAILING = {5: "VtbInvalidError", 6: "ValueError", 7: "TypeError"}


def without_wall(results):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in results]


# Module-level, so that the pool's and Dask's workers import them by name.
def die_once(marker, **case):
    """Kill the worker process the first time (the marker file does not
    exist yet), run the case the next time."""
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return vtbrake.run_case(**case)
    os.close(fd)
    os._exit(3)


def always_die(**case):
    os._exit(4)


def children():
    """This process's live child processes (pid -> command line), not
    counting multiprocessing's resource tracker, which stays for the life
    of this process once a spawn pool has been used."""
    out = {}
    if psutil is not None:
        for p in psutil.Process().children(recursive=True):
            try:
                if p.status() == psutil.STATUS_ZOMBIE:
                    continue
                out[p.pid] = " ".join(p.cmdline())
            except psutil.NoSuchProcess:
                pass
    else:
        me = os.getpid()
        for d in os.listdir("/proc"):
            if not d.isdigit():
                continue
            try:
                with open("/proc/%s/stat" % d) as f:
                    fields = f.read().rsplit(")", 1)[1].split()
                if int(fields[1]) != me or fields[0] == "Z":
                    continue
                with open("/proc/%s/cmdline" % d, "rb") as f:
                    out[int(d)] = f.read().replace(b"\0", b" ").decode()
            except OSError:
                pass
    return {pid: cmd for pid, cmd in out.items() if "resource_tracker" not in cmd}


def wait_children_gone(before, timeout=10.0):
    deadline = time.monotonic() + timeout
    while True:
        left = {p: c for p, c in children().items() if p not in before}
        if not left or time.monotonic() > deadline:
            return left
        time.sleep(0.1)


def listening(address):
    """True if something accepts connections at a tcp://host:port address."""
    host, port = address.replace("tcp://", "").rsplit(":", 1)
    with socket.socket() as s:
        s.settimeout(2.0)
        try:
            s.connect((host, int(port)))
        except OSError:
            return False
    return True


class Reference:
    serial = None

    @classmethod
    def get(cls):
        if cls.serial is None:
            cls.serial = vtbrake.sweep(CASES, max_workers=1)
        return cls.serial


class SweepSerial(unittest.TestCase):
    def test_serial_is_run_case(self):
        ser = Reference.get()
        self.assertEqual(len(ser), len(CASES))
        for i, (c, r) in enumerate(zip(CASES, ser)):
            if i in FAILING:
                continue
            self.assertEqual(without_wall([r]), without_wall([vtbrake.run_case(**c)]))

    def test_errors_in_place(self):
        ser = Reference.get()
        for i, r in enumerate(ser):
            if i in FAILING:
                self.assertEqual(set(r), {"error", "error_type", "case"})
                self.assertEqual(r["error_type"], FAILING[i])
                self.assertEqual(r["case"], CASES[i])
            else:
                self.assertIn("braking_distance_m", r)
        self.assertIn("dt must be", ser[5]["error"])            # the library's message
        self.assertIn("dry or wet", ser[6]["error"])
        self.assertIn("'torque'", ser[7]["error"])
        self.assertGreater(sum(w["lock_events"] for w in ser[3]["wheels"]), 0)

    def test_bad_arguments(self):
        with self.assertRaises(TypeError):
            vtbrake.sweep([dict(tmax=1.0), 7])
        with self.assertRaises(ValueError):
            vtbrake.sweep([dict(tmax=1.0)], max_workers=0)
        self.assertEqual(vtbrake.sweep([]), [])

    def test_on_result_and_progress(self):
        seen = []
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            res = vtbrake.sweep(CASES[5:], max_workers=1, progress=True,
                                on_result=lambda i, r: seen.append((i, r["error_type"])))
        self.assertEqual(sorted(seen), [(i - 5, FAILING[i]) for i in (5, 6, 7)])
        self.assertEqual(err.getvalue().split(), ["0/3", "1/3", "2/3", "3/3"])
        self.assertEqual(len(res), 3)


class SweepPool(unittest.TestCase):
    def test_pool_same_bits(self):
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            pool = vtbrake.sweep(CASES, max_workers=2, progress=True)
        self.assertEqual(without_wall(pool), without_wall(Reference.get()))
        self.assertEqual(err.getvalue().split()[-1], "%d/%d" % (len(CASES), len(CASES)))

    def test_dead_worker_rerun(self):
        marker = os.path.join(os.environ.get("TMPDIR", "/tmp"),
                              "vtbrake-test-sweep-pool-%d" % os.getpid())
        if os.path.exists(marker):
            os.unlink(marker)
        try:
            cases = [dict(CASES[0], marker=marker), dict(CASES[1], marker=marker)]
            res = vtbrake.sweep(cases, max_workers=2, function=die_once)
        finally:
            if os.path.exists(marker):
                os.unlink(marker)
        self.assertEqual(without_wall(res), without_wall(Reference.get()[:2]))

    def test_case_that_always_kills_its_worker(self):
        res = vtbrake.sweep([CASES[0], CASES[0]], max_workers=2, retries=1,
                            function=always_die)
        for r in res:
            self.assertEqual(r["error_type"], "WorkerDied")
            self.assertIn("died 2 times", r["error"])
            self.assertEqual(r["case"], CASES[0])


@unittest.skipIf(distributed is None, "python3-distributed is not installed")
class SweepDask(unittest.TestCase):
    def setUp(self):
        # unittest turns warnings on; this one is tornado's, not ours
        cm = warnings.catch_warnings()
        cm.__enter__()
        self.addCleanup(cm.__exit__, None, None, None)
        warnings.filterwarnings("ignore", "make_current is deprecated", DeprecationWarning)

    def test_local_cluster(self):
        before = children()
        # on the loopback only; the scheduler's HTTP server (no dashboard
        # without bokeh) on a free port rather than 8787, which may be taken
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                           silence_logs=logging.CRITICAL)
        addresses = [cluster.scheduler_address,
                     "tcp://127.0.0.1:%d" % cluster.scheduler.http_server.port]
        try:
            with distributed.Client(cluster) as client:
                info = client.scheduler_info()["workers"]
                self.assertEqual(len(info), 2)
                self.assertTrue(all(w["nthreads"] == 1 for w in info.values()))
                addresses += list(info)
                addresses += [w["nanny"] for w in info.values() if w.get("nanny")]
                err = io.StringIO()
                with contextlib.redirect_stderr(err):
                    res = vtbrake.sweep(CASES, client=client, progress=True)
                self.assertEqual(without_wall(res), without_wall(Reference.get()))
                self.assertEqual(err.getvalue().split()[-1],
                                 "%d/%d" % (len(CASES), len(CASES)))
                # the workers are other processes: each loaded the library itself
                pids = client.run(os.getpid)
                self.assertEqual(len(set(pids.values())), 2)
                self.assertNotIn(os.getpid(), pids.values())
                libs = client.run(lambda: vtbrake.library_path())
                self.assertEqual(set(libs.values()), {vtbrake.library_path()})
                # a worker that dies: the scheduler reruns its task elsewhere
                marker = os.path.join(os.environ.get("TMPDIR", "/tmp"),
                                      "vtbrake-test-sweep-dask-%d" % os.getpid())
                if os.path.exists(marker):
                    os.unlink(marker)
                try:
                    again = vtbrake.sweep([dict(CASES[1], marker=marker)], client=client,
                                          function=die_once)
                finally:
                    if os.path.exists(marker):
                        os.unlink(marker)
                self.assertEqual(without_wall(again), without_wall(Reference.get()[1:2]))
                client.wait_for_workers(2, timeout=60)    # the nanny restarted the dead one
                info = client.scheduler_info()["workers"]
                addresses += list(info) + [w["nanny"] for w in info.values() if w.get("nanny")]
        finally:
            cluster.close()
        # closed cleanly: no processes and no listening ports left
        self.assertEqual(wait_children_gone(before), {})
        for a in set(addresses):
            self.assertFalse(listening(a), a)
        if psutil is not None:
            mine = [c for c in psutil.Process().connections(kind="inet")
                    if c.status == psutil.CONN_LISTEN]
            self.assertEqual(mine, [])


@unittest.skipIf(pandas is None, "python3-pandas is not installed")
class ToFrame(unittest.TestCase):
    def test_flatten(self):
        ser = Reference.get()
        df = vtbrake.to_frame(ser, CASES)
        self.assertEqual(len(df), len(CASES))
        self.assertEqual(df["wheel1_max_vertical_force_N"][0],
                         ser[0]["wheels"][0]["max_vertical_force_N"])
        self.assertEqual(df["wheel4_lock_events"][3], ser[3]["wheels"][3]["lock_events"])
        self.assertEqual(df["case_torque_knm"][2], 11)
        self.assertEqual(df["error_type"][5], "VtbInvalidError")
        self.assertTrue(pandas.isna(df["braking_distance_m"][5]))
        self.assertNotIn("wheels", df.columns)
        self.assertNotIn("wheel1_wheel", df.columns)
        # without cases: the error rows still carry their case
        df2 = vtbrake.to_frame(ser)
        self.assertEqual(df2["case_surface"][6], "icy")
        self.assertNotIn("case_torque_knm", df2.columns)

    def test_train(self):
        s = vtbrake.run_case(cars=2, tmax=0.2, car_torques_knm=[7, 0])
        df = vtbrake.to_frame([s])
        for col in ("wheel8_car", "wheel8_max_vertical_force_N", "coupler1_max_compression_N",
                    "car2_distance_m", "cars"):
            self.assertIn(col, df.columns)
        self.assertEqual(df["coupler1_max_compression_N"][0],
                         s["couplers"][0]["max_compression_N"])

    def test_one_out_directory_a_case(self):
        # two cases writing into one directory would overwrite each other's
        # CSV files: refused before anything runs, whichever way out is given
        with self.assertRaisesRegex(ValueError, r"cases 0 and 2 both write"):
            vtbrake.sweep([dict(tmax=0.1, out="d"), dict(tmax=0.1, out="e"),
                           dict(tmax=0.1, out=os.path.join(".", "d"))], max_workers=1)
        with self.assertRaisesRegex(ValueError, r"cases 0 and 1 both write"):
            vtbrake.sweep([dict(tmax=0.1, out="d"), {"run": {"tmax": 0.1, "out": "d"}}],
                          max_workers=1)

    def test_length_mismatch(self):
        with self.assertRaises(ValueError):
            vtbrake.to_frame([{}], [{}, {}])


if __name__ == "__main__":
    unittest.main()
