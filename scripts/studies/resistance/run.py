"""The resistance study's command line and summary.csv:
`python3 -m studies resistance [options]` (with scripts/ on sys.path)."""

import argparse
import csv
import multiprocessing
import os

from . import __doc__ as STUDY_DOC


def plots(out_dir, descents):
    from ..common import plt, save
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for d in descents:
        x = [r[0] for r in d["rows"]]
        a1.plot(x, [r[1] for r in d["rows"]], label=d["case"])
        a2.plot(x, [r[2] for r in d["rows"]], label=d["case"])
    a1.set_ylabel("torque per wheel, N m")
    a2.set_ylabel("hottest disc (bulk), C")
    a2.set_xlabel("distance down the grade, km")
    a1.legend(fontsize=7)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.suptitle("Holding speed with and without running resistance")
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "descent_resistance.png"))


def stop_row(s):
    """A stop's row of summary.csv (with its step-by-step reference)."""
    from .cases import step_by_step
    sd, stime = step_by_step(s["cars"], s["kmh"], s["torque"], s["davis"], s["lead"])
    return [s["case"], "%.2f" % s["distance"], "%.3f" % s["time"], "%.2f" % sd,
            "%.3f" % stime, "%.3f" % (s["resistance_J"] / 1e6),
            "%.3f" % (s["brake_J"] / 1e6), "%.3f" % (s["kinetic0_J"] / 1e6),
            "%.2e" % s["residual_rel"]]


def check(out_dir, stops):
    """Rerun the cheap stops (one car, a second or two each) and compare
    their rows with OUT/summary.csv: 0 when every field reads the same, 1
    (printing both rows) when the code's results drifted from the CSV."""
    from .cases import stop
    with open(os.path.join(out_dir, "summary.csv"), newline="") as f:
        committed = {r[0]: r for r in csv.reader(f) if r}
    bad = 0
    for s in map(stop, stops):
        row = stop_row(s)
        print(",".join(row))
        if committed.get(row[0]) != row:
            bad += 1
            print("  differs from %s: %s" % (os.path.join(out_dir, "summary.csv"),
                                             ",".join(committed.get(row[0], ["(no such row)"]))))
    derived(out_dir)
    print("studies resistance --check: %d of %d rerun stops as in the CSV"
          % (len(stops) - bad, len(stops)))
    return 1 if bad else 0


def derived(out_dir):
    """Print the figures docs/resistance.md derives from the fit and from
    OUT/summary.csv (differences, shares, the hold torque's closed form), for
    scripts/check_docs.py."""
    import vtbrake
    from .cases import N_CARS, SUMO_ICE3_KN, davis_fit, per_car
    (A, B, C), dev = davis_fit()
    p = per_car()

    def R(v):
        return A + B * v + C * v * v

    rel = max(abs(R(i * 10 / 3.6) - 1e3 * t) / (1e3 * t) for i, t in enumerate(SUMO_ICE3_KN))
    veh = vtbrake.Vehicle()
    M, Rw = veh.total_mass, veh.rw
    veh.close()
    print("fit: A %.1f N, B %.3f N s/m, C %.4f N s^2/m^2, max deviation %.0f N (%.2f %%)"
          % (A, B, C, dev, 100 * rel))
    print("per car: a %.2f N, b %.3f N s/m, c_car %.4f, c_lead %.4f, c_mean %.4f N s^2/m^2"
          % (p["a"], p["b"], p["c_car"], p["c_lead"], p["c_mean"]))
    print("SUMO's table: %.1f kN at rest, %.1f kN at 200 km/h, %.1f kN at 300 km/h"
          % (SUMO_ICE3_KN[0], SUMO_ICE3_KN[20], SUMO_ICE3_KN[30]))
    print("unit: 420 t / %d = %.1f t a car; the model's car %.1f t"
          % (N_CARS, 420.0 / N_CARS, 2 * M / 1e3))
    print("fit at 300 km/h: %.1f kN, %.3f m/s^2 on 420 t; at 200 km/h: %.2f N/kN of a model car"
          % (R(300 / 3.6) / 1e3, R(300 / 3.6) / 420e3,
             1e3 * R(200 / 3.6) / N_CARS / (2 * M * 9.81)))
    print("lead share: %.2f of the train's %.2f N s^2/m^2; A / 8 a wheel %.1f N, "
          "7 kN m a wheel %.1f kN" % (p["c_lead"], C, p["a"] / 8, 7000.0 / Rw / 1e3))
    for g, kmh in ((20.0, 200.0), (30.0, 250.0)):
        v = kmh / 3.6
        half = 0.5 * (p["a"] + p["b"] * v + p["c_mean"] * v * v)
        mgi = M * 9.81 * g / 1000.0
        print("hold %g per mille %g km/h: R/2 %.1f N, M g i %.1f N, (M g i - R/2) Rw / 4 %.2f N m"
              % (g, kmh, half, mgi, (mgi - half) * Rw / 4))
    with open(os.path.join(out_dir, "summary.csv"), newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    stops = {r[0]: r for r in rows[1:5]}
    for plain in [k for k in stops if "resistance" not in k]:
        with_r = [k for k in stops if k.startswith(plain + ", resistance")][0]
        a, b = stops[plain], stops[with_r]
        d = float(b[1]) - float(a[1])
        print("%s: with resistance %+.2f m (%+.1f %%), %+.3f s; resistance work %.1f %% of %.2f MJ"
              % (plain, d, 100 * d / float(a[1]), float(b[2]) - float(a[2]),
                 100 * float(b[5]) / float(b[7]), float(b[7])))
    gaps = [(float(r[1]) - float(r[3]), (float(r[1]) - float(r[3])) / float(r[3]))
            for r in stops.values()]
    print("simulation - step by step: %.2f to %.2f m, at most %.3f %%; residual at most %.1e"
          % (min(g for g, _ in gaps), max(g for g, _ in gaps), 100 * max(r for _, r in gaps),
             max(abs(float(r[8])) for r in stops.values())))
    descents = {r[0]: r for r in rows[6:]}
    for g, kmh in ((20, 200), (30, 250)):
        base = "%d per mille %d km/h" % (g, kmh)
        plain = descents[base + ", no resistance"]
        res = descents[base + ", resistance"]
        tun = [r for k, r in descents.items() if k.startswith(base + ", resistance, tunnel")][0]
        print("%s: resistance cools the disc by %.1f K, the tunnel by %.1f K more"
              % (base, float(plain[5]) - float(res[5]), float(res[5]) - float(tun[5])))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="studies resistance",
                                 description=STUDY_DOC.split("\n\n")[0])
    ap.add_argument("--build", default="build",
                    help="meson build tree whose python/vtbrake to use (else an installed one)")
    ap.add_argument("--out", default="docs/resistance")
    ap.add_argument("--quick", action="store_true", help="3 km descents, no 8-car stops")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--dt-descent", type=float, default=1e-3)
    ap.add_argument("--check", action="store_true",
                    help="rerun only the one-car stops (seconds) and compare them with "
                         "OUT/summary.csv (scripts/check_docs.py); writes nothing")
    a = ap.parse_args(argv)
    from ..cli import use_build_package
    use_build_package(a.build, "studies resistance")
    from .cases import davis_fit, descent, per_car, stop
    os.makedirs(a.out, exist_ok=True)
    (A, B, C), dev = davis_fit()
    p = per_car()
    mean_car = (p["a"], p["b"], p["c_mean"])
    inter = (p["a"], p["b"], p["c_car"])
    stops = [("paper car, 185 km/h, 7 kN m", 1, 185.0, 7000.0, None, 0.0, "circular"),
             ("paper car, 185 km/h, 7 kN m, resistance (1/8 ICE 3)", 1, 185.0, 7000.0,
              mean_car, 0.0, "circular")]
    if a.check:
        return check(a.out, stops)
    if not a.quick:
        stops += [("8 cars, 300 km/h, 7 kN m", 8, 300.0, 7000.0, None, 0.0, "circular"),
                  ("8 cars, 300 km/h, 7 kN m, resistance (ICE 3)", 8, 300.0, 7000.0, inter,
                   p["c_lead"], "circular")]
    length = 3000.0 if a.quick else 30000.0
    tunnel = (length / 3.0, 2.0 * length / 3.0, 1.5)
    descents = []
    for g, v in ((20.0, 200.0), (30.0, 250.0)):
        descents += [("%g per mille %g km/h, no resistance" % (g, v), g, v, length, None, None,
                      a.dt_descent),
                     ("%g per mille %g km/h, resistance" % (g, v), g, v, length, mean_car, None,
                      a.dt_descent),
                     ("%g per mille %g km/h, resistance, tunnel x1.5 over the middle third"
                      % (g, v), g, v, length, mean_car, tunnel, a.dt_descent)]
    with multiprocessing.Pool(a.jobs) as pool:
        d_async = pool.map_async(descent, descents)
        st = pool.map(stop, stops)
        ds = d_async.get()
    plots(a.out, ds)
    with open(os.path.join(a.out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["# Davis fit of SUMO's ICE 3 table, whole unit: A %.1f N, B %.3f N s/m, "
                    "C %.4f N s^2/m^2 (max deviation %.0f N)" % (A, B, C, dev)])
        w.writerow(["# per car: A %.2f N, B %.4f N s/m, C intermediate %.4f, lead extra %.4f, "
                    "mean %.4f N s^2/m^2" % (p["a"], p["b"], p["c_car"], p["c_lead"],
                                             p["c_mean"])])
        w.writerow(["stop", "distance_m", "time_s", "step_by_step_m", "step_by_step_s",
                    "resistance_MJ", "brake_MJ", "kinetic0_MJ", "residual_rel"])
        for s in st:
            w.writerow(stop_row(s))
        w.writerow(["descent", "length_km", "mean_torque_Nm", "brake_MJ", "resistance_MJ",
                    "disc_max_C", "error_max_kmh"])
        for d in ds:
            w.writerow([d["case"], d["length"] / 1e3, "%.2f" % d["mean_torque"],
                        "%.2f" % d["brake_MJ"], "%.2f" % d["resistance_MJ"],
                        "%.1f" % d["T_max_C"], "%.4f" % d["error_max_kmh"]])
    with open(os.path.join(a.out, "summary.csv")) as f:
        print(f.read())
    return 0
