"""A printed case you can edit (issue 23 item 1): `vtbrake-run --print-case`
gives the presets by name and a value only where it differs from its
default or preset, so that a key changed alone in it changes the run as
the flag does; `--print-case=resolved` gives every value, labelled not for
editing.  Numbers print in their shortest round-trip form, the on/off keys
as booleans."""

import json
import os
import re
import unittest

import vtbtest

EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples",
                        "cases")
TMAX = "0.3"


class PrintCase(vtbtest.ToolTest):
    def tool(self, *args, status=0):
        return self.run_tool(self.cli, *args, status=status)

    def printed(self, *flags):
        return json.loads(self.tool(*flags, "--print-case").stdout)

    def resolved(self, *flags):
        return json.loads(self.tool(*flags, "--print-case=resolved").stdout)

    def run_json(self, *args):
        out = json.loads(self.tool(*args, "--tmax", TMAX).stdout)
        del out["wall_time_s"]
        return out

    def test_defaults_pin_nothing(self):
        c = self.printed()
        self.assertEqual(c["format"], "vtbrake-case 1")
        self.assertEqual(c["contact"], {"surface": "dry"})  # the preset by name, not its values
        self.assertEqual(c["cars"], [{}])
        for block in ("vehicle", "couplers", "track", "integrator", "brake", "run"):
            self.assertNotIn(block, c)

    def test_each_preset_key_changed_alone_follows_as_the_flag(self):
        base = ("--torque-knm", "6", "--gradient-permille", "4")
        edits = [
            (lambda c: c["contact"].update(surface="wet"), ("--surface", "wet")),
            (lambda c: c["contact"].update(law="rigid"), ("--contact", "rigid")),
            (lambda c: c.setdefault("track", {}).update(kind="long"), ("--track", "long")),
            (lambda c: c.setdefault("integrator", {}).update(speed=120 / 3.6),
             ("--speed-kmh", "120")),
            (lambda c: c.update(cars=c["cars"] * 4), ("--cars", "4")),
        ]
        printed = self.printed(*base)
        self.assertNotIn("mu0", printed["contact"])
        for k, (edit, flags) in enumerate(edits):
            with self.subTest(flags=flags):
                c = json.loads(json.dumps(printed))
                edit(c)
                path = self.write_json("edit%d.json" % k, c)
                by_file = self.run_json("--case", path)
                by_flag = self.run_json(*(base + flags))
                self.assertEqual(by_file, by_flag)
                # and it is a different case from the printed one, and, but for
                # the long track (whose 0.3 s summary equals the ring's to the
                # printed digit, as it should), a different run
                self.assertNotEqual(self.resolved("--case", path), self.resolved(*base))
                if flags != ("--track", "long"):
                    self.assertNotEqual(by_file, self.run_json(*base))
                # the resolved view of both is the same case
                self.assertEqual(self.resolved("--case", path), self.resolved(*(base + flags)))

    def test_one_car_changed_to_four_cars_is_the_four_car_train(self):
        # a printed 1-car case pins no couplers, ring length nor start
        printed = self.printed("--surface", "wet", "--coupler-slack", "0.02")
        self.assertNotIn("length", printed.get("track", {}))
        self.assertNotIn("start_chainage", printed.get("integrator", {}))
        self.assertEqual(printed["couplers"], [{"slack": 0.02}])  # one for all
        printed["cars"] = printed["cars"] * 4
        path = self.write_json("four.json", printed)
        four = self.run_json("--case", path)
        self.assertEqual(four["cars"], 4)
        self.assertEqual(four, self.run_json("--surface", "wet", "--coupler-slack", "0.02",
                                             "--cars", "4"))

    def test_printed_cases_read_back_as_the_same_case(self):
        flag_sets = [(), ("--cars", "3", "--surface", "wet", "--car-torques-knm", "5,6,7"),
                     ("--track", "long", "--monitor", "400", "--irregularity", "german-low"),
                     ("--wsp", "on", "--heat", "on", "--hold-speed-kmh", "80"),
                     ("--gradient-profile", "0:0,100:12", "--brake-delay", "0.1", "--cars", "2"),
                     ("--ring-length", "150",)]
        flag_sets += [("--case", os.path.join(EXAMPLES, f)) for f in sorted(os.listdir(EXAMPLES))
                      if f.endswith(".json")]
        for k, flags in enumerate(flag_sets):
            with self.subTest(flags=flags):
                text = self.tool(*flags, "--print-case").stdout
                path = os.path.join(self.tmp.name, "again%d.json" % k)
                with open(path, "w") as f:
                    f.write(text)
                self.assertEqual(self.tool("--case", path, "--print-case").stdout, text)
                self.assertEqual(self.resolved("--case", path), self.resolved(*flags))

    def test_pinned_values_stay_pinned(self):
        c = self.printed("--ring-length", "150", "--cars", "2")
        self.assertEqual(c["track"]["length"], 150.0)
        self.assertEqual(self.printed("--surface", "wet", "--cars", "2")["contact"],
                         {"surface": "wet"})

    def test_shortest_numbers_and_booleans(self):
        text = self.tool("--wsp", "on", "--print-case=resolved").stdout
        self.assertNotIn("0.40000000000000002", text)
        self.assertIn('"ks": 0.4,', text)
        self.assertIn('"speed": 51.388888888888886,', text)
        self.assertIn('"wsp": true,', text)
        self.assertIn('"heat": false,', text)
        self.assertIsNone(re.search(r"\d{17,}", text))
        for m in re.finditer(r"(-?\d[\d.eE+-]*)", text):  # every number reads back as printed
            x = float(m.group(1))
            self.assertLessEqual(len(repr(x).rstrip("0")), len(m.group(1)) + 2, m.group(1))

    def test_resolved_says_it_is_not_for_editing(self):
        c = self.resolved("--cars", "2")
        self.assertIn("not for editing", c["format"])
        self.assertEqual(len(c["couplers"]), 1)
        self.assertGreater(c["track"]["length"], 0.0)
        self.assertEqual(c["integrator"]["start_chainage"], 75.0)
        path = self.write_json("resolved.json", c)  # it still reads back
        self.assertEqual(self.resolved("--case", path), c)
        p = self.tool("--print-case=all", status=2)
        self.assertIn("--print-case=resolved", p.stderr)


if __name__ == "__main__":
    unittest.main()
