"""The trains study's cases: its constants, the configuration read from the
library's defaults, the seven cases and one run (in a worker process)."""

import math
import time

import numpy as np

import vtbrake

# LOCAL SHIM: the library's gravity (G_ACC in
# lib/integrator/integrator_impl.h); neither the C API nor the package names
# it.  Used only for the closed forms.
G = 9.81
RATED_N = 1000e3  # Fuxing intermediate coupler, rated tension (issue 11)
N_CARS = 8
FAILED_CAR = 3  # 0-based: the 4th car of 8
DELAY = 0.3  # s per car (assumed pneumatic propagation)
SLACKS = (0.0, 0.010, 0.020, 0.050)  # m, total free play

CASE_ORDER = ["single", "intact", "delay", "failed", "delay_s10", "delay_s20", "delay_s50"]
LABELS = {
    "single": "single car",
    "intact": "8 cars, braked at once",
    "delay": "8 cars, 0.3 s/car delay",
    "failed": "8 cars, car 4 unbraked",
    "delay_s10": "delay, slack 10 mm",
    "delay_s20": "delay, slack 20 mm",
    "delay_s50": "delay, slack 50 mm",
}
COLOURS = {"single": "k", "intact": "tab:blue", "delay": "tab:orange", "failed": "tab:red",
           "delay_s10": "tab:green", "delay_s20": "tab:purple", "delay_s50": "tab:brown"}

HIST_QUANTITIES = ["car.speed", "car.distance", "car.deceleration", "car.pitch",
                   "wheel.vertical_force", "wheel.creep_force", "wheel.creepage", "wheel.locked"]


# ---------------------------------------------------------------------------
# Configuration and cases
# ---------------------------------------------------------------------------


def ring_length(n, length, lc, lt, spacing):
    """The shortest ring of whole support spacings that holds the wheel span
    of n cars of length `length` plus 20 m each side (MODEL.md section 10;
    the rule of vtbrake-run and tests/physics/test_trains.c)."""
    span = (n - 1) * length + 2.0 * (lc + lt)
    return spacing * math.ceil((span + 40.0) / spacing - 1e-9)


def make_config(args):
    with vtbrake.Vehicle() as v, vtbrake.Track() as tr, vtbrake.Coupler() as cp, \
            vtbrake.Contact() as ct:
        veh = v.parameters()
        M = v.total_mass
        track = tr.parameters()
        coupler = cp.parameters()
        contact = ct.parameters()
    with vtbrake.Integrator() as it:
        dt = it.dt
        opts = it.options() if hasattr(it, "options") else {}
    ring = ring_length(N_CARS, veh["length"], veh["lc"], veh["lt"], track["spacing"])
    cfg = dict(
        quick=args.quick,
        speed_kmh=80.0 if args.quick else 300.0,
        gradient_permille=20.0,
        torque_Nm=7e3,
        delay_s=DELAY,
        slacks_m=list(SLACKS),
        n_cars=N_CARS,
        failed_car=FAILED_CAR + 1,
        ring_m=ring,
        dt_s=dt,
        rate_hz=args.rate,
        runin_rate_hz=args.runin_rate,
        runin_window_s=args.runin_window,
        t_max_s=args.t_max,
        steady_speed_fraction=(0.8, 0.2),
        vehicle=veh,
        total_mass_kg=M,
        track=track,
        coupler=coupler,
        contact=contact,
        integrator_options={k: float(v) for k, v in dict(opts).items()} if opts else {},
        rated_tension_N=RATED_N,
    )
    cfg["v0"] = cfg["speed_kmh"] / 3.6
    return cfg


def cases(cfg):
    T = cfg["torque_Nm"]
    out = {
        "single": dict(cars=1, torque=[T], delay=0.0, slack=0.0),
        "intact": dict(cars=N_CARS, torque=[T] * N_CARS, delay=0.0, slack=0.0),
        "delay": dict(cars=N_CARS, torque=[T] * N_CARS, delay=DELAY, slack=0.0),
        "failed": dict(cars=N_CARS, torque=[0.0 if k == FAILED_CAR else T for k in range(N_CARS)],
                       delay=0.0, slack=0.0),
    }
    for s in SLACKS[1:]:
        out["delay_s%d" % round(s * 1000)] = dict(cars=N_CARS, torque=[T] * N_CARS, delay=DELAY,
                                                  slack=s)
    return out


# ---------------------------------------------------------------------------
# One run (in a worker process)
# ---------------------------------------------------------------------------


def run_case(name, spec, cfg):
    t0 = time.monotonic()
    n = spec["cars"]
    track = vtbrake.Track("circular", length=cfg["ring_m"], gradient=cfg["gradient_permille"])
    contact = vtbrake.Contact()
    if n == 1:
        it = vtbrake.Integrator(vtbrake.Vehicle(), track, contact, torque=spec["torque"][0],
                                speed=cfg["v0"])
    else:
        coupler = vtbrake.Coupler(slack=spec["slack"])
        # the leading car at 50 m, as the published tables were run (Train's
        # default before 1.3; since then 50 m + the train's length)
        it = vtbrake.Train(n, track, contact, couplers=coupler, torque=spec["torque"],
                           brake_delay=spec["delay"], speed=cfg["v0"], start_chainage=50.0)
        coupler.close()
    track.close()
    contact.close()
    with it:
        it.init()
        delays = it.car_values("brake_delay")
        targets = it.wheel_values("target_torque")
        h1 = it.history(HIST_QUANTITIES, interval=1.0 / cfg["runin_rate_hz"],
                        t_max=cfg["runin_window_s"])
        h2 = it.history(HIST_QUANTITIES, interval=1.0 / cfg["rate_hz"], t_max=cfg["t_max_s"])
        hist = {}
        for k in h1:
            a, b = np.asarray(h1[k]), np.asarray(h2[k])
            hist[k] = np.concatenate([a, b[1:]]) if len(b) > 1 else a
        s = it.summary()
        res = dict(name=name, spec=spec, summary=s, brake_delays=list(delays),
                   target_torques=list(targets), energy=it.energy())
        res["first_lock_time_s"] = list(it.wheel_values("first_lock_time"))
        res["car_distance_m"] = list(it.car_values("distance"))
        res["car_max_deceleration"] = list(it.car_values("max_deceleration"))
        res["car_offset_m"] = list(it.car_values("offset"))
        if n > 1:
            res["couplers_lib"] = {q: list(it.coupler_values(q)) for q in (
                "max_tension", "max_compression", "max_elongation", "min_elongation",
                "dissipated_energy")}
    res["hist"] = hist
    res["process_wall_s"] = time.monotonic() - t0
    return res


# ---------------------------------------------------------------------------
# Closed forms (quasi-static) used as checks
# ---------------------------------------------------------------------------
