"""Case files (issue 14): vtbrake-run --print-case / --case, the bad files,
vtbrake-sweep --case, the Python load_case()/run_case() against the CLI,
the examples in examples/cases/, and every flag of both tools with a bad
value (exit 2, a message naming the flag)."""

import json
import os
import re
import unittest

import vtbrake
import vtbtest

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples", "cases")


class CaseFiles(vtbtest.ToolTest):
    def write(self, name, text):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_default_round_trip_reproduces_the_default_run(self):
        printed = self.run_tool(self.cli, "--print-case=resolved").stdout
        path = self.write("defaults.json", printed)
        # the printed case is a fixed point
        self.assertEqual(self.run_tool(self.cli, "--case", path, "--print-case=resolved").stdout, printed)
        plain = json.loads(self.run_tool(self.cli).stdout)
        again = json.loads(self.run_tool(self.cli, "--case", path).stdout)
        self.assertGreater(plain["braking_distance_m"], 0.0)
        for d in (plain, again):
            del d["wall_time_s"]
        self.assertEqual(list(plain), list(again))
        for key in plain:
            self.assertEqual(plain[key], again[key], key)

    def test_flags_override_the_file(self):
        wet = os.path.join(EXAMPLES, "wet-rail.json")
        c = json.loads(self.run_tool(self.cli, "--case", wet, "--print-case=resolved").stdout)
        self.assertEqual(c["contact"]["surface"], "wet")
        self.assertEqual(c["contact"]["mu0"], 0.25)
        self.assertEqual(c["cars"][0]["torque"], 5000.0)
        c = json.loads(self.run_tool(self.cli, "--case", wet, "--surface", "dry",
                                     "--torque-knm=8", "--print-case=resolved").stdout)
        self.assertEqual(c["contact"]["surface"], "dry")
        self.assertEqual(c["contact"]["mu0"], 0.5)
        self.assertEqual(c["cars"][0]["torque"], 8000.0)
        self.assertEqual(c["track"]["gradient"], [[0.0, 5.0]])  # the file's, kept

    def test_bad_files(self):
        cases = [
            (os.path.join(self.tmp.name, "missing.json"), "No such file"),
            (self.write("syntax.json", '{"track":\n  {"kz1": 1,,}}'), "line 2 column"),
            (self.write("unknown.json", '{"track": {"kzz": 1}}'), "track.kzz: unknown key"),
            (self.write("deep.json", '{"cars": [{}, {"vehicle": {"mcc": 1}}]}'),
             "cars[1].vehicle.mcc: unknown key"),
            (self.write("type.json", '{"contact": {"mu0": "high"}}'),
             "contact.mu0: must be a number, got a string"),
            (self.write("kind.json", '{"track": {"kind": "slab"}}'), "track.kind: must be one of"),
            (self.write("dup.json", '{"run": {"t_max": 1, "t_max": 2}}'), "duplicate"),
            (self.write("refused.json", '{"track": {"kz1": -1}}'),
             "track.kz1: track kz1 must be finite and > 0"),
            (self.write("couplers.json", '{"cars": [{}, {}, {}], "couplers": [{}, {}, {}]}'),
             "couplers: 3 couplers for 3 cars"),
            (self.write("top.json", "[1, 2]"), "must be an object"),
        ]
        for path, text in cases:
            with self.subTest(path=os.path.basename(path)):
                p = self.run_tool(self.cli, "--case", path, status=2)
                self.assertEqual(p.stdout, "")  # nothing run
                self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
                self.assertIn(text, p.stderr)
                self.assertIn(os.path.basename(path), p.stderr)
                p = self.run_tool(self.sweep, "--case", path, status=2)
                self.assertEqual(p.stdout, "")
                self.assertIn(text, p.stderr)

    def test_python_load_case_errors_name_the_key(self):
        bad = self.write("pyunknown.json", '{"brake": {"wsp": 1, "wsp_slip": 2}}')
        with self.assertRaises(ValueError) as cm:
            vtbrake.load_case(bad)
        self.assertIn("brake.wsp_slip: unknown key", str(cm.exception))
        with self.assertRaises(ValueError) as cm:
            vtbrake.load_case(self.write("pysyntax.json", '{\n "run": }'))
        self.assertIn("line 2 column", str(cm.exception))

    def test_examples_python_equals_cli(self):
        names = sorted(f for f in os.listdir(EXAMPLES) if f.endswith(".json"))
        self.assertEqual(names, ["ballastless-braking.json", "eight-car-unit.json",
                                 "ice3-resistance.json", "long-track-monitor.json",
                                 "paper.json", "rail-break-static.json", "wet-rail.json"])
        for name in names:
            with self.subTest(example=name):
                path = os.path.join(EXAMPLES, name)
                printed = json.loads(self.run_tool(self.cli, "--case", path,
                                                   "--print-case=resolved").stdout)
                case = vtbrake.load_case(path)
                self.assertEqual(case, printed)
                # a short run of each: the same numbers, every printed digit
                text = self.run_tool(self.cli, "--case", path, "--tmax", 0.3).stdout
                case["run"]["t_max"] = 0.3
                s = vtbrake.run_case(case)
                self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(text))
        train = vtbrake.load_case(os.path.join(EXAMPLES, "eight-car-unit.json"))
        self.assertEqual(len(train["cars"]), 8)
        self.assertEqual(len(train["couplers"]), 7)
        # printed as the leading car's vehicle and each car's differences
        self.assertEqual(train["vehicle"]["mc"], 23000.0)
        self.assertEqual(train["cars"][1]["vehicle"], {"mc": 19400.0})
        self.assertNotIn("vehicle", train["cars"][7])
        self.assertEqual([c["brake_delay"] for c in train["cars"]][:3], [0.0, 0.15, 0.3])
        mon = json.loads(self.run_tool(self.cli, "--case",
                                       os.path.join(EXAMPLES, "long-track-monitor.json"),
                                       "--print-case=resolved").stdout)
        self.assertEqual(mon["track"]["monitors"], [400.0])

    def test_brake_keys_and_distance_python_equals_cli(self):
        # the brake system's keys (speed holding, WSP, heat) and a distance
        # limit, given in the file in the library's units
        path = self.write("brake.json", json.dumps({
            "contact": {"surface": "wet"},
            "integrator": {"speed": 100 / 3.6},
            "brake": {"hold_speed": 100 / 3.6, "wsp": True, "heat": 1,
                      "heat_ambient": 283.15, "heat_fade": 1e-3},
            "run": {"distance_max": 12.0}}))
        text = self.run_tool(self.cli, "--case", path).stdout
        cli = json.loads(text)
        self.assertGreaterEqual(cli["distance_m"], 12.0)
        self.assertLess(cli["distance_m"], 12.1)
        self.assertIn("wheel_brakes", cli)
        self.assertAlmostEqual(cli["wheel_brakes"][0]["disc_temperature_C"], 10.0, delta=1.0)
        s = vtbrake.run_case(vtbrake.load_case(path))
        self.assertEqual(vtbtest.format_like_cli(s), vtbtest.without_wall_time(text))

    def test_cars_without_couplers_take_the_default_couplers(self):
        path = self.write("three.json", '{"cars": [{}, {"torque": 5000}, {}]}')
        c = json.loads(self.run_tool(self.cli, "--case", path, "--print-case=resolved").stdout)
        self.assertEqual(len(c["couplers"]), 2)
        self.assertEqual(c["couplers"][1]["stiffness"], 5e6)
        self.assertEqual([car["torque"] for car in c["cars"]], [7000.0, 5000.0, 7000.0])
        # the shortest ring of whole 0.6 m spans holding the wheel span, 2 x 25 m
        # + 20 m, plus 20 m each side: 110.4 m, as --cars 3 gives
        self.assertGreaterEqual(c["track"]["length"], 110.0)
        self.assertLess(c["track"]["length"], 110.6)
        flags = json.loads(self.run_tool(self.cli, "--cars", 3, "--print-case=resolved").stdout)
        self.assertEqual(c["track"]["length"], flags["track"]["length"])
        self.assertEqual(c["integrator"]["start_chainage"], 100.0)
        self.assertEqual(vtbrake.load_case(path), c)
        self.run_tool(self.cli, "--case", path, "--tmax", 0.01)

    def test_eight_cars_differ_from_identical_cars(self):
        # the per-car data matter: heavier end cars and delays change the run
        path = os.path.join(EXAMPLES, "eight-car-unit.json")
        a = json.loads(self.run_tool(self.cli, "--case", path, "--tmax", 0.5).stdout)
        b = json.loads(self.run_tool(self.cli, "--cars", 8, "--tmax", 0.5).stdout)
        self.assertEqual(a["cars"], 8)
        self.assertNotEqual(a["couplers"][0]["max_tension_N"], b["couplers"][0]["max_tension_N"])

    def test_sweep_takes_the_case_as_base(self):
        path = self.write("sweep-base.json",
                          '{"contact": {"surface": "wet"}, "integrator": {"speed": 20.0},'
                          ' "run": {"t_max": 30}}')
        csv = self.run_tool(self.sweep, "--case", path, "--torques", "3", "--format",
                            "csv").stdout.splitlines()
        row = dict(zip(csv[0].split(","), csv[1].split(",")))
        self.assertEqual(row["surface"], "wet")
        run = json.loads(self.run_tool(self.cli, "--case", path, "--torque-knm", 3).stdout)
        self.assertTrue(run["stopped"])
        self.assertAlmostEqual(float(row["braking_distance_m"]), run["braking_distance_m"],
                               places=3)

    def test_version_and_conventions(self):
        for tool in (self.cli, self.sweep):
            v = self.run_tool(tool, "--version").stdout
            self.assertIn(vtbrake.version(), v)
            self.assertIn("libvtbrake", v)
            p = self.run_tool(tool, "--bogus-flag", status=2)
            self.assertIn("unknown option: --bogus-flag", p.stderr)
            p = self.run_tool(tool, "--speed-kmh", status=2)
            self.assertIn("missing value for --speed-kmh", p.stderr)
            self.assertIn("Exit status", self.run_tool(tool, "--help").stdout)
        p = self.run_tool(self.cli, "--tmax=0.01", "--no-progress")
        self.assertEqual(json.loads(p.stdout)["time_s"], 0.01)

    def test_progress_on_stderr_only(self):
        # 8 s simulated at dt 2e-5 s (400 000 steps) take well over a
        # second, several times the 0.25 s between two progress lines (the
        # default dt's 12 s took about 0.25 s once the step got faster)
        p = self.run_tool(self.cli, "--tmax", 8, "--dt", 2e-5, "--progress")
        self.assertRegex(p.stderr, r"t [0-9.]+ s  v [0-9.]+ km/h  [0-9.]+ m  [0-9]+ steps/s  ETA")
        self.assertEqual(json.loads(p.stdout)["time_s"], 8.0)  # stdout: one JSON object
        self.assertEqual(self.run_tool(self.cli, "--tmax", 3).stderr, "")  # not a terminal
        self.assertEqual(self.run_tool(self.cli, "--tmax", 3, "--progress",
                                       "--no-progress").stderr, "")
        p = self.run_tool(self.sweep, "--speed-kmh", 30, "--torques", "9,11", "--progress")
        self.assertIn("2/2 cases done", p.stderr)
        self.assertTrue(p.stdout.startswith("| T (kN m)"))

    def test_readme_quick_start_shows_the_paper_case_file(self):
        with open(os.path.join(HERE, "..", "..", "README.md")) as f:
            readme = f.read()
        block = re.search(r"```json\n(.*?)```", readme, re.S).group(1)
        with open(os.path.join(EXAMPLES, "paper.json")) as f:
            self.assertEqual(block, f.read())
        # the file is the case run-paper-case.sh ran with flags before
        flags = self.run_tool(self.cli, "--speed-kmh", 185, "--torque-knm", 7,
                              "--gradient-permille", 0, "--surface", "dry",
                              "--print-case=resolved").stdout
        paper = self.run_tool(self.cli, "--case", os.path.join(EXAMPLES, "paper.json"),
                              "--print-case=resolved").stdout
        self.assertEqual(paper, flags)

    def test_docs_list_every_key(self):
        with open(os.path.join(HERE, "..", "..", "docs", "cases.md")) as f:
            doc = f.read()
        c = json.loads(self.run_tool(self.cli, "--cars", 2, "--print-case=resolved").stdout)
        paths = []
        for group, value in c.items():
            if group in ("cars", "couplers"):
                paths += ["%s[k].%s" % (group, k) for k in value[0]]
            elif isinstance(value, dict):
                for k, v in value.items():
                    if isinstance(v, dict):
                        paths += ["%s.%s.%s" % (group, k, j) for j in v]
                    else:
                        paths.append("%s.%s" % (group, k))
        self.assertGreater(len(paths), 100)
        for path in paths:
            self.assertIn("`%s`" % path, doc)

    def test_man_pages_document_every_flag(self):
        for tool, page in ((self.cli, "vtbrake-run.1"), (self.sweep, "vtbrake-sweep.1")):
            with open(os.path.join(HERE, "..", "..", "tools", page)) as f:
                roff = f.read().replace("\\-", "-")
            with self.subTest(page=page):
                self.assertIn(".SH EXIT STATUS", roff)
                for flag in self.flags_of(tool):
                    self.assertIn(flag, roff)

    def flags_of(self, tool):
        text = self.run_tool(tool, "--help").stdout
        return set(re.findall(r"(--[a-z][a-z0-9-]+)", text))

    def test_every_flag_with_a_bad_value(self):
        bad_run = {
            "--speed-kmh": "-5", "--torque-knm": "-1", "--gradient-permille": "x",
            "--surface": "icy", "--contact": "coulomb", "--decel": "-1", "--track": "slab",
            "--ring-length": "3", "--track-length": "10", "--dt": "0", "--tmax": "-1",
            "--tolerance": "-1", "--brake-rise": "-1", "--monitor": "x",
            "--irregularity": "german", "--short-wave": "yes", "--seed": "-1",
            "--profile-length": "0", "--gradient-profile": "0:0,0:1",
            "--out": "", "--sample-rate": "0", "--cars": "0", "--car-torques-knm": "7,x",
            "--coupler-stiffness": "-1", "--coupler-damping": "-1", "--coupler-slack": "2",
            "--brake-delay": "-1", "--hold-speed-kmh": "-10", "--distance-max": "-1",
            "--wsp": "maybe", "--heat": "maybe", "--ambient-c": "-300",
            "--disc-initial-c": "-300", "--discs-per-wheel": "0", "--emissivity": "2",
            "--fade-per-k": "5", "--mode": "quasi", "--rail-temperature-change": "x",
            "--davis": "1,2", "--davis-lead-c": "-1",
            "--case": os.path.join(self.tmp.name, "nope.json"),
        }
        no_value = {"--print-case", "--progress", "--no-progress", "--version", "--help"}
        self.assertEqual(self.flags_of(self.cli) - no_value, set(bad_run))
        for flag, value in bad_run.items():
            with self.subTest(flag=flag):
                args = [flag, value, "--tmax", "0.01"]
                if flag == "--track-length":
                    args = ["--track", "long"] + args
                if flag == "--profile-length":  # used only with a random profile
                    args = ["--irregularity", "german-low"] + args
                p = self.run_tool(self.cli, *args, status=2)
                self.assertEqual(p.stdout, "")
                name = "nope.json" if flag == "--case" else flag
                self.assertIn(name, p.stderr)
        bad_sweep = {"--torques": "-1", "--gradients": "x", "--surface": "icy",
                     "--speed-kmh": "-5", "--threads": "0", "--format": "xml",
                     "--case": os.path.join(self.tmp.name, "nope.json")}
        self.assertEqual(self.flags_of(self.sweep) - no_value, set(bad_sweep))
        for flag, value in bad_sweep.items():
            with self.subTest(sweep_flag=flag):
                p = self.run_tool(self.sweep, flag, value, status=2)
                self.assertEqual(p.stdout, "")
                self.assertIn("nope.json" if flag == "--case" else flag, p.stderr)


if __name__ == "__main__":
    unittest.main()
