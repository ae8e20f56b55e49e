"""The trains study's closed forms (quasi-static checks) and the analysis of
the runs into the numbers tabulated and quoted."""

import math

import numpy as np

from .cases import CASE_ORDER, FAILED_CAR, G, LABELS, N_CARS

# ---------------------------------------------------------------------------
# Closed forms (quasi-static) used as checks
# ---------------------------------------------------------------------------


class Closed:
    def __init__(self, cfg):
        v = cfg["vehicle"]
        self.M = cfg["total_mass_kg"]
        self.mc, self.mt, self.mw = v["mc"], v["mt"], v["mw"]
        self.Jw, self.Rw = v["jw"], v["rw"]
        self.lc, self.lt = v["lc"], v["lt"]
        self.h1, self.h2, self.h3 = v["h1"], v["h2"], v["h3"]
        self.Meff = self.M + 4 * self.Jw / self.Rw ** 2
        self.T = cfg["torque_Nm"]
        self.B = 4 * self.T / self.Rw  # brake force of a car, N
        self.gi = G * cfg["gradient_permille"] / 1000.0
        self.v0 = cfg["v0"]
        self.n = cfg["n_cars"]
        self.hc = cfg["coupler"]["height"]
        self.body_height = self.Rw + self.h3 + self.h2 + self.h1
        self.e = self.body_height - self.hc

    def decel(self, braked_fraction=1.0):
        return (braked_fraction * self.B - self.M * self.gi) / self.Meff

    def stop(self, braked_fraction=1.0):
        a = self.decel(braked_fraction)
        return self.v0 ** 2 / (2 * a), self.v0 / a, a

    def delay_increase(self, delays):
        """First-order increase of distance and time for per-car delays."""
        f = self.B / (self.B - self.M * self.gi)
        md = float(np.mean(delays))
        return self.v0 * md * f, md * f

    def steady_coupler(self, braked):
        """Quasi-static coupler forces (tension positive) of a train whose
        cars brake with B * braked[k]: F_k = B [(k+1) nb/n - sum_{j<=k} b_j]."""
        n = len(braked)
        nb = sum(braked)
        return [self.B * ((k + 1) * nb / n - sum(braked[:k + 1])) for k in range(n - 1)]

    def runin_quasi_static(self):
        """Largest quasi-static compression while the brakes come on one car
        after another from the front: max over m braked cars and coupler k."""
        best = (0.0, None, None)
        for m in range(1, self.n + 1):
            f = self.steady_coupler([1] * m + [0] * (self.n - m))
            for k, x in enumerate(f):
                if -x > best[0]:
                    best = (-x, k, m)
        return best

    def lowest_mode(self, k, c):
        """Lowest longitudinal mode of n equal masses Meff (the wheels roll)
        joined by n - 1 springs k and dampers c, free at both ends:
        omega = 2 sqrt(k/Meff) sin(pi/(2n)), decay rate c omega^2 / (2k)."""
        w = 2 * math.sqrt(k / self.Meff) * math.sin(math.pi / (2 * self.n))
        w2 = math.sqrt(2 * k / self.Meff)  # two cars: sqrt(k / (Meff / 2))
        return dict(omega=w, period_s=2 * math.pi / w, decay_rate_per_s=c * w ** 2 / (2 * k),
                    damping_ratio=c * w / (2 * k),
                    two_car_damping_ratio=c / (2 * math.sqrt(k * self.Meff / 2)),
                    two_car_omega=w2)

    def wheel_loads(self, a, N):
        """Quasi-static load transfer of a car decelerating at a with net
        forward coupler force N on its body (MODEL.md sections 2 and 10):
        bogie sums (P1+P2)-(P3+P4) = [h1 mc (a+gi) + (h1-e) N]/lc; inside
        each bogie P_front - P_rear = [(h2+h3) S/2 + h3 mt (a+gi)]/lt with
        S = mc (a+gi) + N the secondary springs' longitudinal force; body
        pitch from the end deflections (secondary, primary, Hertz and rail
        left out)."""
        ag = a + self.gi
        db = (self.h1 * self.mc * ag + (self.h1 - self.e) * N) / self.lc
        S = self.mc * ag + N
        din = ((self.h2 + self.h3) * S / 2 + self.h3 * self.mt * ag) / self.lt
        return db, din, S


# ---------------------------------------------------------------------------
# Analysis
# ---------------------------------------------------------------------------


def steady_mask(h, cfg):
    v = h["car.speed"][:, 0]
    hi, lo = cfg["steady_speed_fraction"]
    return (v <= hi * cfg["v0"]) & (v >= lo * cfg["v0"])


def oscillation(t, f, t0, mean):
    """Period (mean of the upward zero crossings of f - mean) and decay rate
    (fit of the log of the 2.5 s window maxima of |f - mean| while above 2 %
    of the first) of a coupler force after t0."""
    x = f - mean
    m = t >= t0
    tt, xx = t[m], x[m]
    up = tt[1:][(xx[:-1] < 0) & (xx[1:] >= 0)]
    period = float(np.mean(np.diff(up[:12]))) if len(up) > 2 else float("nan")
    env = []
    w = t0
    while w + 2.5 <= tt[-1]:
        sel = (tt >= w) & (tt < w + 2.5)
        env.append((w + 1.25, float(np.abs(xx[sel]).max())))
        w += 2.5
    keep = [(a, b) for a, b in env if env and b > 0.02 * env[0][1]]
    rate = float("nan")
    if len(keep) >= 3:
        rate = -float(np.polyfit([a for a, _ in keep], np.log([b for _, b in keep]), 1)[0])
    return dict(t0=t0, period_s=period, decay_rate_per_s=rate, envelope=env, fit_windows=len(keep))


def analyse(cfg, runs, cl):
    out = {}
    single = runs["single"]
    s1 = single["summary"]
    for name in CASE_ORDER:
        r = runs[name]
        s = r["summary"]
        h = r["hist"]
        n = r["spec"]["cars"]
        m = steady_mask(h, cfg)
        t = h["time"]
        P = h["wheel.vertical_force"]
        F = h["wheel.creep_force"]
        cr = h["wheel.creepage"]
        locks = []
        for j, w in enumerate(s["wheels"]):
            if w["lock_events"] > 0:
                tl = r["first_lock_time_s"][j]
                c = j // 4
                locks.append(dict(wheel=w["wheel"], car=c + 1, lock_events=w["lock_events"],
                                  release_events=w["release_events"],
                                  locked_time_s=w["locked_time_s"], first_lock_time_s=tl,
                                  car_speed_at_first_lock_ms=float(np.interp(tl, t, h["car.speed"][:, c])),
                                  lead_speed_at_first_lock_ms=float(np.interp(tl, t, h["car.speed"][:, 0])),
                                  time_to_stop_s=s["time_s"] - tl))
        a = dict(
            label=LABELS[name], cars=n, delay_s=r["spec"]["delay"], slack_m=r["spec"]["slack"],
            torque_per_car_Nm=r["spec"]["torque"], brake_delays_s=r["brake_delays"],
            braking_distance_m=s["braking_distance_m"], braking_time_s=s["braking_time_s"],
            mean_deceleration_ms2=s["mean_deceleration_ms2"], stopped=s["stopped"],
            time_s=s["time_s"], steps=s["steps"], mean_iterations=s["mean_iterations"],
            energy_residual_rel=s["energy_residual_rel"], lib_wall_s=s["wall_time_s"],
            process_wall_s=r["process_wall_s"],
            car_distance_m=r["car_distance_m"], car_max_deceleration_ms2=r["car_max_deceleration"],
            distance_vs_single_m=s["braking_distance_m"] - s1["braking_distance_m"],
            time_vs_single_s=s["braking_time_s"] - s1["braking_time_s"],
            locks=locks,
            wheel_max_creepage=[w["max_creepage"] for w in s["wheels"]],
            wheel_max_vertical_force_N=[w["max_vertical_force_N"] for w in s["wheels"]],
            wheel_min_vertical_force_N=list(P.min(axis=0)),
            wheel_max_creep_force_N=[w["max_longitudinal_force_N"] for w in s["wheels"]],
            steady_window_s=[float(t[m][0]), float(t[m][-1])] if m.any() else None,
            steady_samples=int(m.sum()),
        )
        # steady part, per car and wheel
        a["steady"] = dict(
            pitch_rad=list(h["car.pitch"][m].mean(axis=0)),
            decel_ms2=list(h["car.deceleration"][m].mean(axis=0)),
            P_N=list(P[m].mean(axis=0)),
            P_std_N=list(P[m].std(axis=0)),
            creep_N=list(F[m].mean(axis=0)),
            creepage=list(cr[m].mean(axis=0)),
            adhesion=list((F[m] / P[m]).mean(axis=0)),
        )
        Pm = np.array(a["steady"]["P_N"]).reshape(n, 4)
        a["steady"]["bogie_diff_N"] = list(Pm[:, 0] + Pm[:, 1] - Pm[:, 2] - Pm[:, 3])
        a["steady"]["in_bogie1_N"] = list(Pm[:, 0] - Pm[:, 1])
        a["steady"]["in_bogie2_N"] = list(Pm[:, 2] - Pm[:, 3])
        if n > 1:
            C = h["coupler_force"]
            lib = r["couplers_lib"]
            a["coupler_max_tension_N"] = lib["max_tension"]
            a["coupler_max_compression_N"] = lib["max_compression"]
            a["coupler_max_elongation_m"] = lib["max_elongation"]
            a["coupler_min_elongation_m"] = lib["min_elongation"]
            a["coupler_dissipated_J"] = lib["dissipated_energy"]
            a["coupler_sampled_max_tension_N"] = list(np.maximum(C.max(axis=0), 0.0))
            a["coupler_sampled_max_compression_N"] = list(np.maximum(-C.min(axis=0), 0.0))
            a["coupler_t_max_tension_s"] = list(t[C.argmax(axis=0)])
            a["coupler_t_max_compression_s"] = list(t[C.argmin(axis=0)])
            kt = int(np.argmax(lib["max_tension"]))
            kc = int(np.argmax(lib["max_compression"]))
            a["peak_tension"] = dict(coupler=kt + 1, force_N=lib["max_tension"][kt],
                                     time_s=a["coupler_t_max_tension_s"][kt],
                                     sampled_N=a["coupler_sampled_max_tension_N"][kt])
            a["peak_compression"] = dict(coupler=kc + 1, force_N=lib["max_compression"][kc],
                                         time_s=a["coupler_t_max_compression_s"][kc],
                                         sampled_N=a["coupler_sampled_max_compression_N"][kc])
            # the largest compression and tension inside the run-in window
            w = t <= cfg["runin_window_s"]
            a["runin_max_compression_N"] = float(max(0.0, -C[w].min()))
            a["runin_max_tension_N"] = float(max(0.0, C[w].max()))
            a["steady"]["coupler_N"] = list(C[m].mean(axis=0))
            a["steady"]["coupler_std_N"] = list(C[m].std(axis=0))
            a["steady"]["coupler_absmax_N"] = list(np.abs(C[m]).max(axis=0))
            Fc = np.array(a["steady"]["coupler_N"])
            front = np.concatenate([[0.0], Fc])
            rear = np.concatenate([Fc, [0.0]])
            a["steady"]["net_coupler_force_on_car_N"] = list(front - rear)
            # rms of the coupler forces after the last brake applied + 2 s, per 5 s
            tl = max(r["brake_delays"]) + 2.0
            a["ringing"] = [dict(t0=t0, t1=t0 + 5.0,
                                 max_abs_N=float(np.abs(C[(t >= t0) & (t < t0 + 5.0)]).max()))
                            for t0 in np.arange(tl, s["time_s"] - 5.0, 5.0)]
            a["oscillation"] = oscillation(t, C[:, (N_CARS - 1) // 2], tl, a["steady"]["coupler_N"][(N_CARS - 1) // 2])
        else:
            a["steady"]["net_coupler_force_on_car_N"] = [0.0]
        out[name] = a

    # closed forms
    d1, t1, a1 = cl.stop(1.0)
    nb = N_CARS - 1
    d7, t7, a7 = cl.stop(nb / N_CARS)
    dd, dt = cl.delay_increase(runs["delay"]["brake_delays"])
    rq = cl.runin_quasi_static()
    braked = [0 if k == FAILED_CAR else 1 for k in range(N_CARS)]
    qs = cl.steady_coupler(braked)
    closed = dict(
        B_N=cl.B, Meff_kg=cl.Meff, M_kg=cl.M, e_m=cl.e, body_height_m=cl.body_height,
        coupler_height_m=cl.hc,
        single=dict(distance_m=d1, time_s=t1, decel_ms2=a1),
        failed=dict(distance_m=d7, time_s=t7, decel_ms2=a7, coupler_N=qs),
        delay=dict(distance_increase_m=dd, time_increase_s=dt,
                   mean_delay_s=float(np.mean(runs["delay"]["brake_delays"]))),
        runin_quasi_static=dict(compression_N=rq[0], coupler=rq[1] + 1, cars_braked=rq[2]),
        lowest_mode=cl.lowest_mode(cfg["coupler"]["stiffness"], cfg["coupler"]["damping"]),
    )
    # wheel-load estimates per car (single car, and each train car from its
    # own simulated steady deceleration and net coupler force)
    est = {}
    for name in ("single", "intact", "delay", "failed"):
        a = out[name]
        rows = []
        for k in range(a["cars"]):
            db, din, S = cl.wheel_loads(a["steady"]["decel_ms2"][k],
                                        a["steady"]["net_coupler_force_on_car_N"][k])
            rows.append(dict(bogie_diff_N=db, in_bogie_N=din, secondary_force_N=S))
        est[name] = rows
    closed["wheel_loads"] = est
    out["_closed"] = closed
    return out


# ---------------------------------------------------------------------------
# CSV helpers
# ---------------------------------------------------------------------------
