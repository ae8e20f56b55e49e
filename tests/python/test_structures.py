"""Bridge decks from Python (issue 25 item 5): load_case and run_case of a
case with `structures`/`staged` give what vtbrake-run gives (they run it:
vtbrake.structures), refused input the CLI's one-line message, and the
--out readers; the example examples/python/bridge_envelope.py runs."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import vtbrake
import vtbtest

HERE = os.path.dirname(os.path.abspath(__file__))
E13 = os.path.join(HERE, "..", "..", "examples", "cases", "uic-774-3", "e1-3.json")


class Structures(vtbtest.ToolTest):
    def setUp(self):
        super().setUp()
        os.environ["VTBRAKE_RUN"] = self.cli

    def test_load_case_is_the_printed_case(self):
        printed = json.loads(subprocess.run([self.cli, "--case", E13, "--print-case=resolved"],
                                            capture_output=True, text=True,
                                            check=True).stdout)
        self.assertEqual(vtbrake.load_case(E13), printed)

    def test_run_case_equals_the_cli(self):
        c = vtbrake.load_case(E13)
        c["staged"]["load_shifts"] = [0.0, 90.0]
        path = os.path.join(self.tmp.name, "c.json")
        with open(path, "w") as f:
            json.dump(c, f)
        cli = json.loads(subprocess.run([self.cli, "--case", path], capture_output=True,
                                        text=True, check=True).stdout)
        for s in (vtbrake.run_case(c), vtbrake.run_case(path)):
            for key in ("rail", "structures", "structures_analysis", "code_check"):
                self.assertEqual(s[key], cli[key], key)
        out = os.path.join(self.tmp.name, "out")
        s = vtbrake.structures.run(c, out=out)
        env = vtbrake.structures.read_envelope(out)
        self.assertAlmostEqual(max(env["additional_max_MPa"]),
                               s["structures_analysis"]["additional_rail_stress_max_MPa"], 4)
        b = vtbrake.structures.read_bearings(out)
        self.assertEqual(b["load_shift_m"], [0.0, 90.0])
        self.assertAlmostEqual(max(b["deck1_pier0_fixed_kN"]),
                               s["structures"][0]["bearings"][0]["force_max_kN"], 3)

    def test_refused_as_the_cli_refuses(self):
        c = vtbrake.load_case(E13)
        c["structures"][0]["bearings"][0]["kind"] = "roller"
        with self.assertRaises(ValueError) as cm:
            vtbrake.run_case(c)
        self.assertEqual(str(cm.exception),
                         'structures[0].bearings[0].kind: must be one of fixed, sliding, got "roller"')

    def test_example_plots_the_envelope(self):
        example = os.path.join(HERE, "..", "..", "examples", "python", "bridge_envelope.py")
        out = os.path.join(self.tmp.name, "fig")
        env = dict(os.environ, PYTHONPATH=os.environ.get("PYTHONPATH", ""))
        p = subprocess.run([sys.executable, example, E13, "--step", "75", "--out", out],
                           capture_output=True, text=True, env=env, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("additional rail stress", p.stdout)
        if "matplotlib not available" not in p.stdout:
            self.assertTrue(os.path.exists(os.path.join(out, "rail_stress_envelope.png")))


if __name__ == "__main__":
    unittest.main()
