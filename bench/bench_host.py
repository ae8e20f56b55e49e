#!/usr/bin/env python3
"""What the Python binding adds to a bridge host's staggered exchange
(issue 28 item 7).  Measures; asserts nothing.

    PYTHONPATH=build/python python3 bench/bench_host.py [--steps N] [--repeat N]

The set-up of bench_bridge (bench_bridge.c): the 1200 m long track (1999
supports), the paper's vehicle from 80 km/h at 7 kN m, started 10 m before
an 80 m deck whose 133 supports (chainages 500.4 .. 579.6 m, found by
Integrator.supports_between) exchange forces and base motion each step.
The host's own solve is left out (the base motion is a fixed small
settlement), so that only the library calls and the binding's cost differ:

  raw      ctypes straight on libvtbrake: get_support_range (forces only),
           update_support_motion, advance, with the arrays' addresses
           taken once before the loop -- the floor of any ctypes binding
  binding  Integrator.support_forces(first, n, out=(fv, fl)),
           update_support_motion(first, n, z, zd, x, xd), advance(1)
  old      1.2's binding calls: support_range(first, n) (three new arrays
           and the chainages each call), update_support_motion(first,
           z=..., zd=..., x=..., xd=...), advance(1)
  plain    advance(1) alone, for scale

Every mode starts from a fresh integrator and runs --steps steps; the modes
alternate --repeat times and the best process CPU time per step is
printed, with "binding - raw" and "old - raw", as one JSON line.
"""

import argparse
import ctypes
import json
import time

import numpy as np

import vtbrake
from vtbrake._lib import L


def make():
    return vtbrake.Integrator(track=vtbrake.Track("long", length=1200.0), speed=80 / 3.6,
                              torque=7e3, start_chainage=490.0).init()


def arrays(n):
    z = np.full(n, -1e-5)
    zd, x, xd = np.zeros(n), np.zeros(n), np.zeros(n)
    return z, zd, x, xd


def run(mode, steps):
    it = make()
    first, n = it.supports_between(500.0, 580.0)
    fv, fl = np.empty(n), np.empty(n)
    z, zd, x, xd = arrays(n)
    t0 = time.process_time()
    if mode == "raw":
        h = it._h
        read, update, advance = (L.vtb_integrator_get_support_range,
                                 L.vtb_integrator_update_support_motion,
                                 L.vtb_integrator_advance)
        pfv, pfl = fv.ctypes.data, fl.ctypes.data
        pz, pzd, px, pxd = z.ctypes.data, zd.ctypes.data, x.ctypes.data, xd.ctypes.data
        taken = ctypes.c_int64()
        ref = ctypes.byref(taken)
        for _ in range(steps):
            if read(h, first, n, None, pfv, pfl) != 0:
                raise RuntimeError("read")
            if update(h, first, n, pz, pzd, px, pxd) != 0:
                raise RuntimeError("update")
            if advance(h, 1, ref) != 0:
                raise RuntimeError("advance")
    elif mode == "binding":
        out = (fv, fl)
        for _ in range(steps):
            it.support_forces(first, n, out=out)
            it.update_support_motion(first, n, z, zd, x, xd)
            it.advance(1)
    elif mode == "old":
        for _ in range(steps):
            _, fv, fl = it.support_range(first, n)
            it.update_support_motion(first, z=z, zd=zd, x=x, xd=xd)
            it.advance(1)
    elif mode == "plain":
        for _ in range(steps):
            it.advance(1)
    dt = (time.process_time() - t0) / steps
    it.close()
    return dt * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    modes = ("plain", "raw", "binding", "old")
    best = {m: float("inf") for m in modes}
    for _ in range(a.repeat):
        for m in modes:
            best[m] = min(best[m], run(m, a.steps))
    out = {"steps": a.steps, "repeat": a.repeat}
    out.update({m + "_us": round(best[m], 3) for m in modes})
    out["binding_minus_raw_us"] = round(best["binding"] - best["raw"], 3)
    out["old_minus_raw_us"] = round(best["old"] - best["raw"], 3)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
