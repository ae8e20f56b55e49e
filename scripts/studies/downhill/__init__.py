"""Long-downhill operation with libvtbrake's brake system
(issue 13; docs/downhill.md gives the results and how to read them).

    PYTHONPATH=scripts python3 -m studies downhill --build build --out docs/downhill [--quick]

1. 30 km descents at 20 and 30 per mille holding 200 and 250 km/h with the
   friction brakes only (the built-in controller), dry rail, brake heat on:
   torque, disc temperature along the descent, against a documented limit;
2. the same on a wet rail with the WSP on;
3. an emergency stop (7 kN m per wheel) from 200 km/h on 20 per mille, wet
   rail, with and without WSP: speed, slip, torque, distance.

Writes descent_temperature.png, descent_torque.png, emergency_wet.png and
summary.csv into --out, and prints the numbers.  --quick: 3 km descents.
Needs numpy and matplotlib.

The modules: cases.py (the integrator of a case, a descent, an emergency
stop, the adhesion bound), run.py (the figures, summary.csv and the command
line).
"""
