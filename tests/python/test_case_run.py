"""One case, one run (issue 23 items 3 and 4, the tools' side):
vtbrake-sweep runs its cases as vtbrake-run does (run.distance_max, every
car's wheels); braking_distance_m and braking_time_s are null without a
stop; --progress's ETA; load_case() refuses what the CLI refuses, with its
line and key path; run_case() and sweep() take load_case() dicts and flag
keywords alike, and a sweep of load_case() dicts on a 2-worker Dask
LocalCluster equals the serial runs bit for bit."""

import json
import logging
import os
import re
import subprocess
import sys
import unittest

import vtbrake
import vtbtest

try:
    import distributed
except ImportError:  # python3-distributed
    distributed = None


def without_wall(results):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in results]


class CaseRun(vtbtest.ToolTest):
    def test_sweep_runs_the_case_of_vtbrake_run(self):
        # a 2-car train that does not stop within 5 m
        path = self.write_json("train5m.json", {"cars": [{}, {}], "integrator": {"speed": 20.0},
                                           "run": {"distance_max": 5.0}})
        rows = self.run_tool(self.sweep, "--case", path, "--torques", "5,9", "--format",
                         "csv").stdout.splitlines()
        head = rows[0].split(",")
        self.assertIn("w8_max_creepage", head)
        self.assertNotIn("w9_max_creepage", head)
        self.assertEqual(head[-2:], ["time_s", "distance_m"])
        for line, torque in zip(rows[1:], (5, 9)):
            row = dict(zip(head, line.split(",")))
            run = json.loads(self.run_tool(self.cli, "--case", path, "--torque-knm", torque).stdout)
            self.assertFalse(run["stopped"])
            self.assertEqual(row["stopped"], "0")
            self.assertEqual(row["time_s"], "%.4f" % run["time_s"])
            self.assertEqual(row["distance_m"], "%.3f" % run["distance_m"])
            self.assertGreaterEqual(run["distance_m"], 5.0)
            self.assertLess(run["distance_m"], 5.01)
            # no stop: no braking distance nor time
            self.assertEqual((row["braking_distance_m"], row["braking_time_s"]), ("", ""))
            for k, w in enumerate(run["wheels"]):
                self.assertEqual(row["w%d_max_creepage" % (k + 1)], "%.6g" % w["max_creepage"])
        md = self.run_tool(self.sweep, "--case", path, "--torques", "5").stdout
        self.assertIn("| car 2 wheel 4 |", md)
        self.assertIn("no stop (5.0 m in", md)
        # one car: the table as it was
        one = self.run_tool(self.sweep, "--speed-kmh", 30, "--torques", "5").stdout.splitlines()
        self.assertTrue(one[0].endswith("| wheel 1 | wheel 2 | wheel 3 | wheel 4 |"))

    def test_sweep_shows_the_running_resistance(self):
        # issue 26: a swept case with Davis keys has the resistance's work,
        # vtbrake-run's resistance_energy_J; without them the table is as it was
        davis = {"davis_a": 924.51, "davis_b": 6.487, "davis_c": 0.6523}
        for name, case in (("one", {"vehicle": davis}),
                           ("train", {"cars": [{}, {"vehicle": {"davis_a": 500.0}}]}),
                           ("lead", {"integrator": {"davis_lead_c": 3.4788}})):
            case = dict(case, integrator=dict(case.get("integrator", {}), speed=20.0),
                        run={"t_max": 3.0})
            path = self.write_json("davis-%s.json" % name, case)
            with self.subTest(case=name):
                rows = self.run_tool(self.sweep, "--case", path, "--torques", "5,9", "--format",
                                     "csv").stdout.splitlines()
                head = rows[0].split(",")
                self.assertEqual(head[-3:], ["time_s", "distance_m", "resistance_work_J"])
                for line, torque in zip(rows[1:], (5, 9)):
                    row = dict(zip(head, line.split(",")))
                    run = json.loads(self.run_tool(self.cli, "--case", path, "--torque-knm",
                                                   torque).stdout)
                    self.assertGreater(run["resistance_energy_J"], 0.0)
                    self.assertEqual(row["resistance_work_J"], "%.1f" % run["resistance_energy_J"])
                md = self.run_tool(self.sweep, "--case", path, "--torques", "9").stdout
                lines = md.splitlines()
                self.assertIn("| mean decel (m/s^2) | resistance work (J) |", lines[0])
                self.assertEqual(lines[1].count("|"), lines[0].count("|"))
                self.assertIn(" %.1f |" % run["resistance_energy_J"], lines[2])
                self.assertEqual(lines[2].count("|"), lines[0].count("|"))
        # no resistance: no column
        path = self.write_json("no-davis.json", {"integrator": {"speed": 20.0}, "run": {"t_max": 3.0}})
        csv = self.run_tool(self.sweep, "--case", path, "--torques", "5", "--format", "csv").stdout
        self.assertNotIn("resistance", csv)
        self.assertNotIn("resistance", self.run_tool(self.sweep, "--case", path).stdout)

    def same_files(self, cli_dir, py_dir, names):
        self.assertEqual(sorted(os.listdir(cli_dir)), sorted(names))
        self.assertEqual(sorted(os.listdir(py_dir)), sorted(names))
        for name in names:
            with open(os.path.join(cli_dir, name), "rb") as a, \
                    open(os.path.join(py_dir, name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)

    def test_run_case_out_writes_what_the_cli_writes(self):
        # run_case(..., out=DIR) writes vtbrake-run --out DIR's files, byte for byte
        d = lambda name: os.path.join(self.tmp.name, name)
        # flag keywords: a train with a monitor and the brake system on
        self.run_tool(self.cli, "--speed-kmh", 60, "--tmax", 0.3, "--cars", 2, "--monitor", 30,
                      "--wsp", "on", "--out", d("cli-flags"))
        s = vtbrake.run_case(speed_kmh=60, tmax=0.3, cars=2, monitor=30, wsp=True,
                             out=d("py-flags"))
        self.assertEqual(s["cars"], 2)
        self.same_files(d("cli-flags"), d("py-flags"),
                        ["run.csv", "wheels.csv", "rail.csv", "couplers.csv", "brakes.csv"])
        # a case file with the "rail" block: rail_envelope.csv too, from out=
        # (as --out over the file) or from the file's run.out
        case = {"track": {"resistance": {"law": "bilinear", "u0": 0.002, "unloaded": 20000.0,
                                         "loaded": 60000.0}},
                "integrator": {"speed": 20.0}, "run": {"t_max": 0.2}}
        path = self.write_json("rail-out.json", case)
        self.run_tool(self.cli, "--case", path, "--out", d("cli-rail"))
        files = ["run.csv", "wheels.csv", "rail_envelope.csv"]
        s = vtbrake.run_case(case, out=d("py-rail"))
        self.assertIn("rail", s)
        self.same_files(d("cli-rail"), d("py-rail"), files)
        vtbrake.run_case(dict(case, run=dict(case["run"], out=d("py-rail-file"))))
        self.same_files(d("cli-rail"), d("py-rail-file"), files)
        vtbrake.run_case(path, out=d("py-rail-path"))
        self.same_files(d("cli-rail"), d("py-rail-path"), files)
        # a directory that cannot be made: OSError with the CLI's line
        with open(d("a-file"), "w"):
            pass
        p = self.run_tool(self.cli, "--tmax", 0.01, "--out", d("a-file/x"), status=1)
        with self.assertRaises(OSError) as cm:
            vtbrake.run_case(tmax=0.01, out=d("a-file/x"))
        self.assertIn(str(cm.exception), p.stderr)
        # setup_case() runs as its caller runs it: no out
        with self.assertRaises(TypeError) as cm:
            vtbrake.setup_case(tmax=0.01, out=d("setup"))
        self.assertIn("run_case(out=DIR)", str(cm.exception))

    def test_no_stop_no_braking_distance(self):
        text = self.run_tool(self.cli, "--tmax", 1).stdout
        self.assertIn('"braking_distance_m": null,', text)
        self.assertIn('"braking_time_s": null,', text)
        run = json.loads(text)
        self.assertFalse(run["stopped"])
        s = vtbrake.run_case(tmax=1)
        self.assertIsNone(s["braking_distance_m"])
        self.assertIsNone(s["braking_time_s"])
        self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(text))
        stop = json.loads(self.run_tool(self.cli, "--speed-kmh", 30).stdout)
        self.assertTrue(stop["stopped"])
        self.assertGreater(stop["braking_distance_m"], 0.0)

    def test_progress_eta(self):
        # 8 s simulated at dt 2e-5 s, well over a second of wall time:
        # several lines, each with an ETA in tenths of a second that falls
        # as the run goes on
        p = self.run_tool(self.cli, "--tmax", 8, "--dt", 2e-5, "--progress")
        etas = [float(x) for x in re.findall(r"ETA ([0-9.]+) s", p.stderr)]
        self.assertGreater(len(etas), 0, p.stderr)
        self.assertNotIn("ETA 0 s", p.stderr)
        self.assertEqual(etas, sorted(etas, reverse=True))
        self.assertGreater(etas[0], 0.0)

    def test_load_case_refuses_what_the_cli_refuses(self):
        bad = [({"integrator": {"dt": -2e-4}}, "integrator.dt: "),
               ({"track": {"length": 100.1}}, "init: "),
               ({"cars": [{}, {"torque": -5}]}, "cars[1].torque: "),
               ({"cars": [{}, {"vehicle": {"mc": -1}}]}, "cars[1].vehicle.mc: ")]
        for k, (case, where) in enumerate(bad):
            with self.subTest(case=case):
                path = self.write_json("refused%d.json" % k, case)
                self.assertIn(path + ": " + where, self.same_refusal(path))

    def same_refusal(self, path):
        """vtbrake-run --case path fails with one line, and load_case(path)
        with that line (without "vtbrake-run: "): the message."""
        p = self.run_tool(self.cli, "--case", path, status=2)
        line = p.stderr.strip()
        self.assertEqual(len(line.splitlines()), 1)
        with self.assertRaises(ValueError) as cm:
            vtbrake.load_case(path)
        self.assertEqual("vtbrake-run: " + str(cm.exception), line)
        return str(cm.exception)

    def test_load_case_syntax_errors_are_the_clis_line(self):
        # issue 23 item 4: the one parser (libvtbcase), so the same line
        texts = ['{\n "run": }', '{"integrator": {"dt": 1e-4,}}', '{"run": {"t_max": 1',
                 '{"run": {"t_max": 1, "t_max": 2}}', '[1, 2]', '']
        for k, text in enumerate(texts):
            with self.subTest(text=text):
                path = os.path.join(self.tmp.name, "syntax%d.json" % k)
                with open(path, "w") as f:
                    f.write(text)
                self.same_refusal(path)
        self.same_refusal(os.path.join(self.tmp.name, "no-such.json"))

    def test_flag_keywords_are_the_clis_flags(self):
        # one flag table: a bad keyword value says the CLI's line
        for kw, args in [(dict(surface="icy"), ["--surface", "icy"]),
                         (dict(cars=0), ["--cars", "0"]),
                         (dict(seed=1.5), ["--seed", "1.5"]),
                         (dict(cars=3, car_torques_knm="7,7"),
                          ["--cars", "3", "--car-torques-knm", "7,7"])]:
            with self.subTest(kw=kw):
                p = self.run_tool(self.cli, *args, status=2)
                with self.assertRaises(ValueError) as cm:
                    vtbrake.run_case(**kw)
                self.assertTrue(str(cm.exception).endswith(p.stderr.strip()[len("vtbrake-run: "):]),
                                (str(cm.exception), p.stderr))
        # the flags beyond CASE_DEFAULTS are keywords too, as the CLI runs them
        kw = dict(tmax=2.0, hold_speed_kmh=100, wsp=True, distance_max=30.0)
        p = self.run_tool(self.cli, "--tmax", 2, "--hold-speed-kmh", 100, "--wsp", "on",
                          "--distance-max", 30)
        cli = json.loads(p.stdout)
        s = vtbrake.run_case(**kw)
        self.assertAlmostEqual(s["distance_m"], cli["distance_m"], places=3)
        self.assertEqual(s["steps"], cli["steps"])

    def test_print_case_is_the_clis(self):
        path = self.write_json("print.json", {"contact": {"surface": "wet"}, "cars": [{}, {}]})
        from vtbrake.casefile import print_case
        for form, flag in ((False, "--print-case"), (True, "--print-case=resolved")):
            with self.subTest(flag=flag):
                p = self.run_tool(self.cli, "--case", path, flag)
                with open(path) as f:
                    case = json.load(f)
                self.assertEqual(print_case(case, resolved=form) + "\n", p.stdout)

    def test_without_the_case_library(self):
        # a package without the tools: a clear ImportError, not a crash
        code = ("import vtbrake\n"
                "try:\n    vtbrake.run_case(tmax=0.01)\n"
                "except ImportError as e:\n    print('ImportError', e)\n")
        env = dict(os.environ, VTBRAKE_CASE_LIBRARY=os.path.join(self.tmp.name, "none.so"))
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env=env, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("ImportError", p.stdout)
        self.assertIn("-Dtools=true", p.stdout)

    def test_run_case_and_sweep_take_case_dicts_and_keywords_alike(self):
        wet = vtbrake.load_case(self.write_json("wet.json", {"contact": {"surface": "wet"},
                                                         "integrator": {"speed": 25.0},
                                                         "run": {"t_max": 1.0}}))
        train = vtbrake.load_case(self.write_json("train.json", {"cars": [{}, {"torque": 5000.0}],
                                                             "run": {"t_max": 0.5}}))
        self.assertTrue(vtbrake.is_case_file(wet))
        self.assertFalse(vtbrake.is_case_file(dict(cars=2, track="long")))
        a = vtbrake.run_case(wet)
        self.assertEqual(without_wall([vtbrake.run_case(**wet)]), without_wall([a]))
        keywords = dict(surface="wet", speed_kmh=90, tmax=1.0)
        cases = [wet, keywords, train]
        serial = vtbrake.sweep(cases, max_workers=1)
        self.assertFalse([r for r in serial if "error" in r], serial)
        self.assertEqual(without_wall(serial[:1]), without_wall([a]))
        self.assertEqual(without_wall(serial[1:2]), without_wall([vtbrake.run_case(**keywords)]))
        self.assertEqual(serial[2]["cars"], 2)
        # each is the CLI's run to the printed digit
        for case, s in zip((wet, train), (serial[0], serial[2])):
            path = self.write_json("again.json", case)
            text = self.run_tool(self.cli, "--case", path).stdout
            self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(text))

    @unittest.skipIf(distributed is None, "python3-distributed is not installed")
    def test_sweep_of_load_case_dicts_on_dask_is_serial_bit_for_bit(self):
        cases = []
        for k, (torque, surface) in enumerate(((5000.0, "dry"), (11000.0, "wet"),
                                               (7000.0, "dry"))):
            cases.append(vtbrake.load_case(self.write_json("dask%d.json" % k, {
                "cars": [{"torque": torque}, {"torque": torque}],
                "contact": {"surface": surface}, "run": {"t_max": 0.6}})))
        serial = vtbrake.sweep(cases, max_workers=1)
        self.assertFalse([r for r in serial if "error" in r], serial)
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                           silence_logs=logging.CRITICAL)
        try:
            with distributed.Client(cluster) as client:
                self.assertEqual(len(client.scheduler_info()["workers"]), 2)
                res = vtbrake.sweep(cases, client=client)
        finally:
            cluster.close()
        self.assertEqual(without_wall(res), without_wall(serial))


if __name__ == "__main__":
    unittest.main()
