"""The case file's `structures` and `staged` keys (issue 25 item 2,
docs/cases.md "Bridge decks") through vtbrake-run: refused input names its
key path on one line (exit 2), --print-case is a fixed point that keeps
them, --out writes bearings.csv, structures_rail.csv and code_check.txt
consistent with the JSON, vtbrake-sweep refuses decks, and a dynamic run
of slowly ramped code loads reaches the static answer.

Environment: VTBRAKE_RUN, VTBRAKE_SWEEP = the tools.
"""
import csv
import json
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
E13 = os.path.join(HERE, '..', '..', 'examples', 'cases', 'uic-774-3', 'e1-3.json')
RUN = os.environ.get('VTBRAKE_RUN', 'build/tools/vtbrake-run')
SWEEP = os.environ.get('VTBRAKE_SWEEP', 'build/tools/vtbrake-sweep')

DECK = {"kind": "deck", "x_begin": 10, "spans": [30],
        "bearings": [{"at": 0, "kind": "fixed", "kx": 1e9, "kz": 1e10},
                     {"at": 1, "kind": "sliding", "kz": 1e10}]}


def tool(*args, status=0):
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=600)
    if p.returncode != status:
        raise AssertionError('%s: exit %d, stderr %s' % (args, p.returncode, p.stderr))
    return p


class CaseStructures(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, case, name='case.json'):
        path = os.path.join(self.tmp.name, name)
        with open(path, 'w') as f:
            json.dump(case, f)
        return path

    def test_refused_input_names_the_key(self):
        def deck(**kw):
            d = json.loads(json.dumps(DECK))
            d.update(kw)
            return d
        long_track = {"kind": "long"}
        cases = [
            ({"cars": [], "track": long_track, "structures": [deck(eaa=1)]},
             'structures[0].eaa: unknown key (known here: ea, ei, mass,'),
            ({"cars": [], "track": long_track, "structures": [deck(ea="stiff")]},
             'structures[0].ea: must be a number, got a string'),
            ({"cars": [], "track": long_track, "structures": [deck(continuous=1)]},
             'structures[0].continuous: must be true or false, got a number'),
            ({"cars": [], "track": long_track, "structures": {}},
             'structures: must be an array of decks, got an object'),
            ({"cars": [], "track": long_track,
              "structures": [deck(bearings=[{"at": 0, "kind": "fixed", "kx": 1, "kz": 1,
                                             "kxx": 1}])]},
             'structures[0].bearings[0].kxx: unknown key (known here: at, kind, kx, kz, '
             'pier_kx, side)'),
            ({"cars": [], "track": long_track, "structures": [deck()], "run": {"mode": "static"},
              "staged": {"tol": 1}},
             'staged.tol: unknown key (known here: load_shifts, tolerance, max_iterations)'),
            ({"cars": [], "track": long_track, "structures": [deck(kind="bridge")]},
             'structures[0].kind: must be one of deck, got "bridge"'),
            ({"cars": [], "track": long_track, "structures": [deck(spans=[])]},
             'structures[0].spans: must hold 1..32 span lengths (m), got 0'),
            ({"cars": [], "track": long_track,
              "structures": [deck(bearings=[{"at": 2, "kind": "fixed", "kx": 1, "kz": 1}])]},
             'structures[0].bearings[0].at: must be a whole number in 0..1, got 2'),
            ({"cars": [], "track": long_track,
              "structures": [deck(bearings=[{"at": 0, "kind": "fixed", "kz": 1}])]},
             'structures[0].bearings[0]: a fixed bearing needs kx (N/m)'),
            ({"cars": [], "track": long_track,
              "structures": [deck(bearings=[{"at": 0, "kind": "roller", "kz": 1}])]},
             'structures[0].bearings[0].kind: must be one of fixed, sliding, got "roller"'),
            ({"cars": [], "track": long_track, "structures": [deck(share=2)]},
             'structures[0].share:'),
            ({"cars": [], "track": {"kind": "circular"}, "structures": [deck()]},
             'structures: decks need a long track'),
            ({"cars": [], "track": long_track, "structures": [deck()], "staged": {}},
             'staged: the staged analysis is a static run'),
            ({"cars": [], "track": long_track, "run": {"mode": "static"},
              "structures": [deck(bearings=[{"at": 0, "kind": "sliding", "kz": 1e10},
                                            {"at": 1, "kind": "sliding", "kz": 1e10}])]},
             'singular'),
            ({"staged": {"load_shifts": {"from": 0, "to": 10}}},
             'staged.load_shifts: needs from, to and step (m)'),
            ({"staged": {}}, 'staged: needs decks'),
        ]
        for case, text in cases:
            with self.subTest(text=text):
                p = tool(RUN, '--case', self.write(case), status=2)
                self.assertEqual(p.stdout, '')
                self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
                self.assertIn(text, p.stderr)

    def test_print_case_is_a_fixed_point(self):
        printed = tool(RUN, '--case', E13, '--print-case').stdout
        again = tool(RUN, '--case', self.write(json.loads(printed)), '--print-case').stdout
        self.assertEqual(printed, again)
        c = json.loads(printed)
        self.assertEqual(c['structures'][0]['spans'], [60.0])
        self.assertEqual(c['structures'][0]['bearings'][1]['kind'], 'sliding')
        self.assertEqual(c['staged']['load_shifts'], [10.0 * k for k in range(16)])

    def test_sweep_refuses_decks(self):
        c = json.load(open(E13))
        c['cars'] = [{}]
        c['run'] = {'mode': 'dynamic'}
        del c['staged']
        p = tool(SWEEP, '--case', self.write(c), status=2)
        self.assertIn('structures: decks are not swept', p.stderr)

    def test_out_files_match_the_json(self):
        c = json.load(open(E13))
        c['staged']['load_shifts'] = [0.0, 60.0, 120.0]
        out = os.path.join(self.tmp.name, 'out')
        s = json.loads(tool(RUN, '--case', self.write(c), '--out', out).stdout)
        with open(os.path.join(out, 'bearings.csv')) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([float(r['load_shift_m']) for r in rows], [0.0, 60.0, 120.0])
        fixed = [float(r['deck1_pier0_fixed_kN']) for r in rows]
        b = s['structures'][0]['bearings'][0]
        self.assertAlmostEqual(max(fixed), b['force_max_kN'], places=3)
        self.assertAlmostEqual(min(fixed), b['force_min_kN'], places=3)
        with open(os.path.join(out, 'structures_rail.csv')) as f:
            rail = list(csv.DictReader(f))
        an = s['structures_analysis']
        self.assertAlmostEqual(max(float(r['additional_max_MPa']) for r in rail),
                               an['additional_rail_stress_max_MPa'], places=4)
        self.assertAlmostEqual(min(float(r['additional_min_MPa']) for r in rail),
                               an['additional_rail_stress_min_MPa'], places=4)
        # the additional stress is the stress less the restrained one of +50 K,
        # -E alpha dT = -126 MPa
        for r in rail:
            self.assertAlmostEqual(float(r['stress_max_MPa']) - float(r['additional_max_MPa']),
                                   -126.0, places=5)
        with open(os.path.join(out, 'code_check.txt')) as f:
            text = f.read()
        checks = s['code_check']
        self.assertEqual([k['limit'] for k in checks], [92.0, 72.0, 4.0, 5.0])
        for k in checks:
            self.assertIn(k['check'], text)
            self.assertEqual(k['pass'], k['value'] <= k['limit'])
            self.assertTrue(k['source'])

    def test_ramped_code_loads_reach_the_static_answer_energy_closes(self):
        """Dynamics (issue 25 tests): 20 kN/m braking with 80 kN/m over
        60..360 m on the E1-3 deck, no temperature, ramped over 6 s and held
        1 s: the bearing force, the deck end and the rail's additional
        stress at the end against the coupled static solve of the same
        case.  2 % (test_struct_coupled (h) measures the same ramp on the
        library's calls: 1.8 %)."""
        c = json.load(open(E13))
        del c['staged']
        c['track']['rail_temperature_change'] = 0.0
        c['structures'][0]['temperature_change'] = 0.0
        c['loads'] = [{"x_begin": 60.0, "x_end": 360.0, "qx": 20000.0, "qz": 80000.0,
                       "ramp": 6.0}]
        c['run'] = {'mode': 'static'}
        st = json.loads(tool(RUN, '--case', self.write(c, 'static.json')).stdout)
        c['run'] = {'mode': 'dynamic', 't_max': 7.0, 'sample_rate': 100.0}
        out = os.path.join(self.tmp.name, 'dyn')
        dy = json.loads(tool(RUN, '--case', self.write(c, 'dyn.json'), '--out', out).stdout)
        with open(os.path.join(out, 'bearings.csv')) as f:
            rows = list(csv.DictReader(f))
        hold = [float(r['deck1_pier0_fixed_kN']) for r in rows if float(r['time_s']) > 6.0]
        mean = sum(hold) / len(hold)
        ref = st['structures'][0]['bearings'][0]['force_max_kN']
        print('ramped: bearing %.3f kN (mean over the hold) against static %.3f kN: %+.2f %%; '
              'peak %.3f kN' % (mean, ref, 100 * (mean / ref - 1),
                                dy['structures'][0]['bearings'][0]['force_max_kN']))
        self.assertLess(abs(mean / ref - 1), 0.02)
        self.assertEqual(dy['structures_analysis']['dynamic'], True)
        # The coupled system's energy closes (issue 25, Dynamics): the track
        # side's own account (energy_residual_J), the deck's own
        # (decks_residual_J), and the interface: the work the pads did on
        # the deck by libvtbrake's count (VTB_Q_ENERGY_INTERFACE_WORK)
        # equals the deck's energy change plus its damping, to the
        # staggered scheme's one-step lag (measured 6.4e-5 of 18.2 kJ).
        en = dy['structures_energy']
        account = en['decks_energy_change_J'] + en['decks_dissipated_J']
        print('energy: deck %.3f J + damping against the interface work %.3f J: %.2g; '
              'deck residual %.2g J, track residual %.2g J'
              % (en['decks_energy_change_J'], en['interface_work_J'],
                 account / en['interface_work_J'] - 1, en['decks_residual_J'],
                 dy['energy_residual_J']))
        self.assertGreater(en['interface_work_J'], 1e4)
        self.assertLess(abs(account / en['interface_work_J'] - 1), 5e-4)
        self.assertLess(abs(en['decks_residual_J']), 1e-7 * en['interface_work_J'])
        self.assertLess(abs(dy['energy_residual_J']), 1e-7 * en['interface_work_J'])
        self.assertAlmostEqual(en['decks_support_work_J'], en['decks_work_J'], delta=1e-6)
        # the time history's rows are the dynamic run's samples
        self.assertAlmostEqual(float(rows[-1]['time_s']), 7.0, places=3)

    def test_dynamic_start_is_the_static_equilibrium(self):
        """A dynamic run starts from the coupled static equilibrium under the
        train at rest and the temperatures: 8 cars without brake torque on
        a 3 x 32 m continuous deck at +20 K (bilinear law): over 0.2 s the
        fixed bearing's force stays within 1.5 % of the start's (measured
        0.9 %: the train rolls 5.6 m along the deck; a start that gave the
        longitudinal base motion before init swung from 205 to 16 kN; with
        the train's brakes on the force swings by +-200 kN: the deck's
        longitudinal mode, 2.8 Hz, under the braking)."""
        c = {"format": "vtbrake-case 1", "cars": [{}] * 8,
             "track": {"kind": "long", "length": 900.0,
                       "resistance": {"law": "bilinear", "u0": 0.0005, "unloaded": 40000.0,
                                      "loaded": 60000.0}},
             "integrator": {"speed": 27.78},
             "structures": [{"kind": "deck", "x_begin": 150.0, "spans": [32.0, 32.0, 32.0],
                             "ea": 1.554e11, "ei": 5.439e11, "mass": 20000.0,
                             "rail_above_neutral_axis": 1.21,
                             "bearings_below_neutral_axis": 4.79, "temperature_change": 20.0,
                             "bearings": [{"at": 0, "kind": "sliding", "kz": 1e11},
                                          {"at": 1, "kind": "fixed", "kx": 6e8, "kz": 1e11},
                                          {"at": 2, "kind": "sliding", "kz": 1e11},
                                          {"at": 3, "kind": "sliding", "kz": 1e11}]}],
             "run": {"t_max": 0.2}}
        s = json.loads(tool(RUN, '--case', self.write(c), '--torque-knm', 0).stdout)
        b = s['structures'][0]['bearings'][1]
        print('train at rest on the deck at +20 K: fixed bearing %.3f .. %.3f kN over 0.2 s'
              % (b['force_min_kN'], b['force_max_kN']))
        self.assertGreater(b['force_max_kN'], 150.0)
        self.assertLess(b['force_max_kN'] - b['force_min_kN'], 0.015 * b['force_max_kN'])


if __name__ == '__main__':
    unittest.main()
