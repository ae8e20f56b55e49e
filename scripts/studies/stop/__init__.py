"""The stop: what the ground (a host's deck) sees when a braked car comes to
rest and its wheels are held (issue 28 item 10; docs/bridge.md section 10).

    PYTHONPATH=scripts python3 -m studies stop --build build [--out DIR] [--figure PNG]

The paper's car braked at 7 kN m a wheel from 20 km/h on the flat 120 m
ring, dry rail, standing 2 s after the stop (VTB_OPT_STAND_TIME; while it
stands every wheel is held, section "held wheels" of MODEL.md 6).  Every
step it reads the sum of the longitudinal support forces over the whole
ring (what the ground under the track carries; a deck under the whole
vehicle carries the same) and the largest vertical pad force, and prints,
for each case, the braking value before the stop and the extremes after it:

- the default passage, wheels held from the step the car body falls below
  VTB_OPT_STOP_SPEED = 0.01 m/s;
- the same with the switch at 1e-3 and 1e-4 m/s (the wheels then stop
  rolling at almost zero speed: the passage from creep to held wheels is
  what a Coulomb stop does, kinetic friction giving way to static in a
  step of the force, not of the speed);
- the default at dt = 1e-4 s (an artefact of the switch depends on the
  step);
- for scale, a step release of the brake while rolling (torque to 0 at
  1 m/s): the braking force goes, the wheels roll free;
- the continuous passage, VTB_OPT_STAND_HOLD_AT_REST = 1, at the default
  stop speed and at dt = 1e-4 s: each wheel stays on the Polach law until
  it has come to rest (1e-4 m/s) and is held from then on.

Writes summary.csv (one row a case) into --out, the figure if asked, and
prints the table.  Needs numpy (matplotlib for the figure).  About 5 s.
"""
