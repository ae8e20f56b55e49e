"""`python3 -m studies stop [options]`: the cases, summary.csv, the table."""

import argparse
import csv
import os

from . import __doc__ as STUDY_DOC

#: case name -> keyword arguments of run_case
CASES = [
    ("switch at 0.01 m/s (default)", {}),
    ("switch at 1e-3 m/s", {"stop_speed": 1e-3}),
    ("switch at 1e-4 m/s", {"stop_speed": 1e-4}),
    ("default, dt 1e-4 s", {"dt": 1e-4}),
    ("step release at 1 m/s", {"release_at": 1.0}),
    ("hold at rest, switch at 0.01 m/s", {"hold_at_rest": 1}),
    ("hold at rest, dt 1e-4 s", {"hold_at_rest": 1, "dt": 1e-4}),
]


def run_case(vtbrake, np, kmh=20.0, torque=7000.0, stand=2.0, release_at=None, stop_speed=None, dt=None,
             hold_at_rest=0):
    """One run: arrays t, car body speed, sum of support fl, max pad fv; and
    the index of the event (the step the train starts to stand, or the
    release).  hold_at_rest: VTB_OPT_STAND_HOLD_AT_REST."""
    opts = dict(speed=kmh / 3.6, torque=torque, stand_time=0.0 if release_at else stand)
    if hold_at_rest:
        opts["stand_hold_at_rest"] = hold_at_rest
    if stop_speed is not None:
        opts["stop_speed"] = stop_speed
    if dt is not None:
        opts["dt"] = dt
    t_end = None
    rows = []
    with vtbrake.Integrator(vtbrake.Vehicle(), vtbrake.Track("circular"), vtbrake.Contact(surface="dry"),
                            **opts) as it:
        it.init()
        n = it.support_count
        fv = np.empty(n)
        fl = np.empty(n)
        event = None
        while not it.get("stopped") and (t_end is None or it.get("time") < t_end):
            if release_at is not None and event is None and it.get("speed") < release_at:
                it.set_brake_torque(0.0)
                event = len(rows)
                t_end = it.get("time") + stand
            it.support_forces(0, n, out=(fv, fl))
            rows.append((it.get("time"), it.get("speed"), fl.sum(), fv.max()))
            it.step(1)
            if release_at is None and event is None and it.get("speed") < it.get_option("stop_speed"):
                event = len(rows)  # the next step is the first with held wheels
        dist = it.get("braking_distance")
    a = np.array(rows)
    return a, event, dist


def main(argv=None):
    p = argparse.ArgumentParser(prog="studies stop", description=STUDY_DOC.split("\n\n")[0],
                                epilog=STUDY_DOC.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build", help="meson build tree (its python/ is imported)")
    p.add_argument("--out", default=None, help="folder for summary.csv (none: print only)")
    p.add_argument("--figure", default=None, help="write the figure (PNG) here")
    args = p.parse_args(argv)
    from ..cli import use_build_package
    vtbrake = use_build_package(args.build, "studies stop")
    import numpy as np

    results = []
    for name, kw in CASES:
        a, ev, dist = run_case(vtbrake, np, **kw)
        t, v, fl, pad = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
        steady = (v > 2.0) & (v < 4.0)
        fb = np.median(fl[steady])
        # the transient: from the first step after the event's own step (the
        # switch, or the release) or the first departure from the braking
        # force by more than 0.5 kN below 0.5 m/s, whichever comes first
        off = np.nonzero((v < 0.5) & (np.abs(fl - fb) > 500.0))[0]
        ev = min(ev, off[0]) if len(off) else ev
        row = dict(case=name, braking_distance_m=dist, braking_fl_kN=fb / 1e3,
                   braking_pad_kN=pad[steady].max() / 1e3,
                   t_event_s=t[ev], v_event_ms=v[ev],
                   max_fl_after_kN=fl[ev:].max() / 1e3, min_fl_after_kN=fl[ev:].min() / 1e3,
                   max_pad_after_kN=pad[ev:].max() / 1e3)
        # the spike: the largest force after the event above the braking value
        row["spike_kN"] = max(0.0, fl[ev:].max() / 1e3 - row["braking_fl_kN"])
        results.append((row, t - t[ev], fl))
    keys = list(results[0][0].keys())
    print("| case | braking distance (m) | braking: sum fl (kN) | braking: max pad (kN) | transient from (s) | car body speed then (m/s) "
          "| peak above braking (kN) | after: max sum fl (kN) | after: min sum fl (kN) | after: max pad (kN) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for row, _, _ in results:
        d = f"{row['braking_distance_m']:.5f}" if row['braking_distance_m'] > 0 else "- (rolls on)"
        print(f"| {row['case']} | {d} | {row['braking_fl_kN']:.2f} | {row['braking_pad_kN']:.2f} | {row['t_event_s']:.4f} | "
              f"{row['v_event_ms']:.2e} | {row['spike_kN']:+.2f} | {row['max_fl_after_kN']:.2f} | "
              f"{row['min_fl_after_kN']:.2f} | {row['max_pad_after_kN']:.2f} |")
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, "summary.csv"), "w", newline="") as f:
            wr = csv.DictWriter(f, keys)
            wr.writeheader()
            for row, _, _ in results:
                wr.writerow({k: (f"{x:.6g}" if isinstance(x, float) else x) for k, x in row.items()})
    if args.figure:
        from ..common import plt, save
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6))
        for row, tt, fl in results:
            # the continuous passage (VTB_OPT_STAND_HOLD_AT_REST) dashed
            style = dict(ls="--", lw=1.6) if row["case"].startswith("hold at rest") else dict(lw=1)
            a1.plot(tt, fl / 1e3, label=row["case"], **style)
            a2.plot(tt * 1e3, fl / 1e3, label=row["case"], **style)
        a1.set_xlim(-0.1, 0.6)
        a2.set_xlim(-0.5, 5.0)
        a1.set_xlabel("time from the event, s")
        a2.set_xlabel("time from the event, ms")
        for ax in (a1, a2):
            ax.set_ylabel("sum of support fl, kN")
            ax.grid(alpha=0.3)
        a1.legend(fontsize=7)
        a1.set_title("The stop: longitudinal force on the ground, 7 kN m from 20 km/h, ring")
        fig.tight_layout()
        save(fig, args.figure)
    return 0
