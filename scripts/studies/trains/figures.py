"""The trains study's figures (*.png) and the CSVs of the numbers they plot
and the tables give."""

import os

import numpy as np

from ..common import plt, save, write_table
from .cases import CASE_ORDER, COLOURS, FAILED_CAR, N_CARS, RATED_N

def decimate(t, window, rate_in, rate_out):
    """Indices of the samples at rate_out Hz in t <= window and rate_out/10
    after it (t comes at rate_in Hz up to window and a lower rate after)."""
    idx = []
    last = -1e9
    for i, ti in enumerate(t):
        step = 1.0 / rate_in if ti <= window + 1e-9 else 1.0 / rate_out
        if ti - last >= step - 1e-9:
            idx.append(i)
            last = ti
    if idx[-1] != len(t) - 1:
        idx.append(len(t) - 1)
    return np.array(idx)


def kN(x):
    return np.asarray(x) / 1e3


def coupler_series(runs, cfg, out):
    """The coupler forces plotted: 100 Hz over the run-in window, 10 Hz after;
    written to coupler_forces_<case>.csv (force N, tension positive)."""
    series = {}
    for name in CASE_ORDER[1:]:
        h = runs[name]["hist"]
        t = h["time"]
        idx = decimate(t, cfg["runin_window_s"], 100.0, 10.0)
        C = h["coupler_force"][idx]
        series[name] = (t[idx], C)
        write_table(os.path.join(out, f"coupler_forces_{name}.csv"),
                  ["time_s"] + [f"c{k + 1}_force_N" for k in range(C.shape[1])],
                  [[t[i]] + list(row) for i, row in zip(idx, C)], digits=7)
    return series


def fig_coupler_forces(series, res, cfg, path):
    cmap = plt.get_cmap("viridis")
    names = ["intact", "delay", "failed"]
    fig, axs = plt.subplots(len(names), 2, figsize=(14, 10), squeeze=False)
    W = cfg["runin_window_s"]
    for row, name in enumerate(names):
        t, C = series[name]
        for col in range(2):
            ax = axs[row][col]
            sel = t <= W if col == 0 else slice(None)
            scale, unit = (1.0, "N") if name == "intact" else (1e-3, "kN")
            for k in range(C.shape[1]):
                ax.plot(t[sel], 2 * scale * C[sel, k], color=cmap(k / (C.shape[1] - 1)), lw=1,
                        label=f"coupler {k + 1} (cars {k + 1}-{k + 2})")
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(alpha=0.3)
            ax.set_xlabel("time since brake command (s)")
            ax.set_ylabel(f"2F, full coupler ({unit})\n(+ tension, - compression)")
            span = "first %g s" % W if col == 0 else "whole stop"
            ax.set_title(f"{res[name]['label']}: {span}", fontsize=10)
        if row == 0:
            axs[row][1].legend(fontsize=7, ncol=2)
    fig.suptitle(f"Coupler forces, 8 cars, {cfg['speed_kmh']:g} km/h, "
                 f"{cfg['gradient_permille']:g} ‰ downhill, {cfg['torque_Nm'] / 1e3:g} kN m per "
                 f"wheel; 2F = twice the half-vehicle model's force (rated tension 1000 kN)")
    fig.tight_layout()
    save(fig, path)


def fig_coupler_maxima(res, path):
    fig, axs = plt.subplots(1, 2, figsize=(13, 4.8))
    ks = np.arange(1, N_CARS)
    for name in CASE_ORDER[1:]:
        a = res[name]
        for ax, key in ((axs[0], "coupler_max_tension_N"), (axs[1], "coupler_max_compression_N")):
            ax.plot(ks, 2 * kN(a[key]), "o-", ms=4, color=COLOURS[name], label=a["label"])
    for ax, what in ((axs[0], "tension"), (axs[1], "compression")):
        ax.axhline(RATED_N / 1e3, color="r", ls="--", lw=1.2,
                   label="Fuxing intermediate coupler, rated tension 1000 kN")
        ax.set_xlabel("coupler (between cars k and k+1)")
        ax.set_ylabel(f"largest {what}, 2F (kN)")
        ax.set_ylim(0, 1100)
        ax.set_xticks(ks)
        ax.grid(alpha=0.3)
        ax.set_title(f"largest {what} over the stop (every step)", fontsize=10)
    axs[1].legend(fontsize=7)
    fig.suptitle("Coupler maxima against the rated force (2F: the full coupler, twice the "
                 "half-vehicle force)")
    fig.tight_layout()
    save(fig, path)


def speed_series(runs, out):
    rows = []
    series = {}
    for name in CASE_ORDER:
        h = runs[name]["hist"]
        t = h["time"]
        idx = decimate(t, 0.0, 2.0, 2.0)
        v = h["car.speed"][idx, 0]
        d = h["car.distance"][idx, 0]
        series[name] = (t[idx], d, v)
        rows += [[name, t[i], di, vi] for i, di, vi in zip(idx, d, v)]
    write_table(os.path.join(out, "speed_distance.csv"),
              ["case", "time_s", "lead_car_distance_m", "lead_car_speed_ms"], rows)
    return series


def fig_speed(series, res, path):
    fig, axs = plt.subplots(1, 2, figsize=(13, 4.6))
    for name in CASE_ORDER:
        t, d, v = series[name]
        ls = "-" if name in ("single", "intact", "delay", "failed") else ":"
        for ax, x in ((axs[0], t), (axs[1], d)):
            ax.plot(x, v * 3.6, ls, color=COLOURS[name], lw=1.2,
                    label=f"{res[name]['label']}: {res[name]['braking_distance_m']:.1f} m, "
                          f"{res[name]['braking_time_s']:.2f} s")
    axs[0].set(xlabel="time (s)", ylabel="leading car speed (km/h)")
    axs[1].set(xlabel="leading car travel since brake command (m)", ylabel="speed (km/h)")
    for ax in axs:
        ax.grid(alpha=0.3)
    axs[1].legend(fontsize=7)
    fig.suptitle("Stops of the single car and of the 8-car trains (braking distance and time "
                 "are the leading car's)")
    fig.tight_layout()
    save(fig, path)


def fig_failed(series, res, closed, cfg, path):
    a = res["failed"]
    s1 = res["single"]
    fig, axs = plt.subplots(2, 2, figsize=(14, 9))
    t, C = series["failed"]
    cmap = plt.get_cmap("viridis")
    ax = axs[0][0]
    for k in range(C.shape[1]):
        ax.plot(t, 2 * kN(C[:, k]), color=cmap(k / (C.shape[1] - 1)), lw=1, label=f"coupler {k + 1}")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="time (s)", ylabel="2F (kN)")
    ax.set_title("(a) coupler forces, car 4 unbraked (couplers 3 and 4 are its ends)", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    ax = axs[0][1]
    ks = np.arange(1, N_CARS)
    ax.bar(ks - 0.2, 2 * kN(a["steady"]["coupler_N"]), 0.4, label="simulated, mean over the steady part")
    ax.bar(ks + 0.2, 2 * kN(closed["failed"]["coupler_N"]), 0.4,
           label="quasi-static: F_k = B[(k+1)·7/8 − braked cars ≤ k]")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="coupler", ylabel="2F (kN)", xticks=ks)
    ax.set_title("(b) steady coupler forces (+ tension)", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    wk = np.arange(1, 4 * N_CARS + 1)
    ax = axs[1][0]
    ax.bar(wk, kN(a["steady"]["creep_N"]), color=["tab:red" if (w - 1) // 4 == FAILED_CAR else "tab:blue"
                                                   for w in wk])
    ax.axhline(kN(np.mean(s1["steady"]["creep_N"])), color="k", ls="--", lw=1,
               label=f"single car, mean of its 4 wheels ({kN(np.mean(s1['steady']['creep_N'])):.3f} kN)")
    ax.set(xlabel="wheel through the train (car = (wheel-1)//4 + 1)", ylabel="creep force (kN)")
    ax.set_title("(c) creep force per wheel, steady part (red: car 4)", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax = axs[1][1]
    adh = np.array(a["steady"]["adhesion"])
    single = np.array(s1["steady"]["adhesion"])
    ax.bar(wk, adh, color=["tab:red" if (w - 1) // 4 == FAILED_CAR else "tab:blue" for w in wk],
           label="train, car 4 unbraked")
    ax.plot(wk, np.tile(single, N_CARS), "k_", ms=10, mew=2, label="single car, same wheel")
    ax.set(xlabel="wheel through the train", ylabel="creep force / wheel load")
    ax.set_title("(d) adhesion used F/P, steady part", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.suptitle(f"Car 4 of 8 unbraked, {cfg['speed_kmh']:g} km/h, {cfg['gradient_permille']:g} ‰, "
                 f"{cfg['torque_Nm'] / 1e3:g} kN m on the other cars' wheels")
    fig.tight_layout()
    save(fig, path)


def fig_slack(series, res, cfg, path):
    names = ["delay", "delay_s10", "delay_s20", "delay_s50"]
    sl = np.array([res[n]["slack_m"] for n in names]) * 1e3
    fig, axs = plt.subplots(2, 2, figsize=(14, 9))
    ax = axs[0][0]
    comp = np.array([res[n]["peak_compression"]["force_N"] for n in names])
    ten = np.array([res[n]["peak_tension"]["force_N"] for n in names])
    ax.plot(sl, 2 * kN(comp), "o-", color="tab:red", label="largest compression (any coupler)")
    ax.plot(sl, 2 * kN(ten), "s-", color="tab:blue", label="largest tension (any coupler)")
    for x, c, n in zip(sl, comp, names):
        ax.annotate(f"c{res[n]['peak_compression']['coupler']}", (x, 2 * c / 1e3),
                    textcoords="offset points", xytext=(4, 4), fontsize=7)
    for x, c, n in zip(sl, ten, names):
        ax.annotate(f"c{res[n]['peak_tension']['coupler']}", (x, 2 * c / 1e3),
                    textcoords="offset points", xytext=(4, -10), fontsize=7)
    ax.set(xlabel="total coupler slack (mm)", ylabel="run-in peak, 2F (kN)", ylim=(0, None))
    ax.set_title("(a) run-in peaks against slack (label: the coupler that carries it)", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax = axs[0][1]
    ks = np.arange(1, N_CARS)
    for n in names:
        ax.plot(ks, 2 * kN(res[n]["coupler_max_compression_N"]), "o-", color=COLOURS[n],
                label=f"{res[n]['slack_m'] * 1e3:g} mm")
    ax.set(xlabel="coupler", ylabel="largest compression, 2F (kN)", xticks=ks)
    ax.set_title("(b) largest compression along the train", fontsize=10)
    ax.legend(fontsize=7, title="slack")
    ax.grid(alpha=0.3)
    ax = axs[1][0]
    for n in names:
        t, C = series[n]
        k = res[n]["peak_compression"]["coupler"] - 1
        sel = t <= cfg["runin_window_s"]
        ax.plot(t[sel], 2 * kN(C[sel, k]), color=COLOURS[n], lw=1,
                label=f"{res[n]['slack_m'] * 1e3:g} mm, coupler {k + 1}")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="time (s)", ylabel="2F (kN)")
    ax.set_title("(c) the coupler of the peak compression, run-in", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax = axs[1][1]
    for n in names:
        tc = res[n]["coupler_t_max_compression_s"]
        ax.plot(ks, tc, "o-", color=COLOURS[n], label=f"{res[n]['slack_m'] * 1e3:g} mm")
    ax.plot(ks, [k * cfg["delay_s"] for k in ks], "k:", lw=1,
            label="brake application of car k+1 (k·0.3 s)")
    ax.set(xlabel="coupler k (cars k, k+1)", ylabel="time of its largest compression (s)", xticks=ks)
    ax.set_title("(d) when each coupler sees its largest compression", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.suptitle("Slack: 0.3 s per car brake delay, default couplers with 0-50 mm total free play")
    fig.tight_layout()
    save(fig, path)


def fig_wheel_loads(res, closed, path):
    names = ["intact", "delay", "failed"]
    s1 = res["single"]["steady"]
    cars = np.arange(1, N_CARS + 1)
    fig, axs = plt.subplots(2, 2, figsize=(14, 9))
    axs = axs.ravel()
    w = 0.25
    fe = closed["wheel_loads"]["failed"]
    fs = closed["wheel_loads"]["single"][0]
    for j, n in enumerate(names):
        st = res[n]["steady"]
        x = cars + (j - 1) * w
        axs[0].bar(x, (np.array(st["pitch_rad"]) - s1["pitch_rad"][0]) * 1e6, w, color=COLOURS[n],
                   label=res[n]["label"])
        axs[1].bar(x, kN(np.array(st["bogie_diff_N"]) - s1["bogie_diff_N"][0]), w, color=COLOURS[n],
                   label=res[n]["label"])
        axs[2].bar(x, kN(np.array(st["in_bogie1_N"]) - s1["in_bogie1_N"][0]), w, color=COLOURS[n],
                   label=res[n]["label"] + ", bogie 1")
        axs[2].plot(x, kN(np.array(st["in_bogie2_N"]) - s1["in_bogie2_N"][0]), "k.", ms=5,
                    label="bogie 2 (each case)" if j == 0 else None)
    axs[1].plot(cars + w, kN([r["bogie_diff_N"] - fs["bogie_diff_N"] for r in fe]), "kx", ms=7,
                label="quasi-static estimate, car 4 unbraked")
    axs[2].plot(cars + w, kN([r["in_bogie_N"] - fs["in_bogie_N"] for r in fe]), "kx", ms=7,
                label="quasi-static estimate, car 4 unbraked")
    st = res["failed"]["steady"]
    wk = np.arange(1, 4 * N_CARS + 1)
    dP = np.array(st["P_N"]) - np.tile(s1["P_N"], N_CARS)
    axs[3].bar(wk, kN(dP), color=["tab:red" if (k - 1) // 4 == FAILED_CAR else "tab:blue" for k in wk])
    axs[0].set(xlabel="car", ylabel="body pitch minus the single car's (µrad, nose-up +)", xticks=cars)
    axs[0].set_title(f"(a) car body pitch against the single car's {s1['pitch_rad'][0] * 1e3:.4f} mrad",
                     fontsize=10)
    axs[1].set(xlabel="car", ylabel="Δ[(P1+P2) − (P3+P4)] (kN)", xticks=cars)
    axs[1].set_title(f"(b) front minus rear bogie load, against the single car's "
                     f"{kN(s1['bogie_diff_N'][0]):.3f} kN", fontsize=10)
    axs[2].set(xlabel="car", ylabel="Δ(P_front − P_rear) inside a bogie (kN)", xticks=cars)
    axs[2].set_title(f"(c) load transfer inside each bogie, against the single car's "
                     f"{kN(s1['in_bogie1_N'][0]):.3f} / {kN(s1['in_bogie2_N'][0]):.3f} kN", fontsize=10)
    axs[3].set(xlabel="wheel through the train (car = (wheel-1)//4 + 1)",
               ylabel="P minus the single car's same wheel (kN)")
    axs[3].set_title("(d) car 4 unbraked: each wheel's load against the single car (red: car 4)",
                     fontsize=10)
    for ax in axs:
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(alpha=0.3)
    for ax in axs[:3]:
        ax.legend(fontsize=7)
    fig.suptitle("Wheel loads in the steady part of the stop (leading car between 80 % and 20 % of "
                 "the initial speed), against the single car under the same conditions")
    fig.tight_layout()
    save(fig, path)


# ---------------------------------------------------------------------------
# Tables (CSV) and the document
# ---------------------------------------------------------------------------


def write_tables(res, closed, cfg, out):
    rows = []
    for n in CASE_ORDER:
        a = res[n]
        rows.append([n, a["cars"], a["delay_s"], a["slack_m"],
                     ",".join(str(k + 1) for k, T in enumerate(a["torque_per_car_Nm"]) if T == 0.0),
                     a["braking_distance_m"], a["braking_time_s"], a["mean_deceleration_ms2"],
                     a["distance_vs_single_m"], a["time_vs_single_s"],
                     len(a["locks"]), a["energy_residual_rel"], a["steps"],
                     a["lib_wall_s"], a["process_wall_s"]])
    write_table(os.path.join(out, "summary.csv"),
              ["case", "cars", "delay_per_car_s", "slack_m", "unbraked_cars", "braking_distance_m",
               "braking_time_s", "mean_deceleration_ms2", "distance_minus_single_m",
               "time_minus_single_s", "wheels_that_locked", "energy_residual_rel", "steps",
               "library_wall_s", "process_wall_s"], rows)
    rows = []
    for n in CASE_ORDER[1:]:
        a = res[n]
        for k in range(N_CARS - 1):
            rows.append([n, k + 1, a["coupler_max_tension_N"][k], a["coupler_max_compression_N"][k],
                         2 * a["coupler_max_tension_N"][k] / 1e3, 2 * a["coupler_max_compression_N"][k] / 1e3,
                         100 * 2 * a["coupler_max_tension_N"][k] / RATED_N,
                         100 * 2 * a["coupler_max_compression_N"][k] / RATED_N,
                         a["coupler_t_max_tension_s"][k], a["coupler_t_max_compression_s"][k],
                         a["coupler_max_elongation_m"][k], a["coupler_min_elongation_m"][k],
                         a["coupler_dissipated_J"][k]])
    write_table(os.path.join(out, "coupler_maxima.csv"),
              ["case", "coupler", "max_tension_N", "max_compression_N", "max_tension_2F_kN",
               "max_compression_2F_kN", "max_tension_2F_pct_of_1000kN",
               "max_compression_2F_pct_of_1000kN", "t_max_tension_s", "t_max_compression_s",
               "max_elongation_m", "min_elongation_m", "dissipated_energy_J"], rows)
    rows = []
    for n in ("delay", "delay_s10", "delay_s20", "delay_s50"):
        a = res[n]
        pc, pt = a["peak_compression"], a["peak_tension"]
        rows.append([a["slack_m"] * 1e3, pc["force_N"], 2 * pc["force_N"] / 1e3, pc["coupler"], pc["time_s"],
                     pt["force_N"], 2 * pt["force_N"] / 1e3, pt["coupler"], pt["time_s"],
                     a["braking_distance_m"], a["braking_time_s"], sum(a["coupler_dissipated_J"])])
    write_table(os.path.join(out, "slack_peaks.csv"),
              ["slack_mm", "peak_compression_N", "peak_compression_2F_kN", "coupler", "time_s",
               "peak_tension_N", "peak_tension_2F_kN", "coupler", "time_s", "braking_distance_m",
               "braking_time_s", "coupler_dissipated_energy_J"], rows)
    rows = []
    for n in ("single", "intact", "delay", "failed"):
        a = res[n]
        st = a["steady"]
        for c in range(a["cars"]):
            e = closed["wheel_loads"][n][c]
            rows.append([n, c + 1, st["decel_ms2"][c], st["pitch_rad"][c],
                         st["net_coupler_force_on_car_N"][c], st["bogie_diff_N"][c], e["bogie_diff_N"],
                         st["in_bogie1_N"][c], st["in_bogie2_N"][c], e["in_bogie_N"]]
                        + [st["P_N"][4 * c + w] for w in range(4)]
                        + [st["creep_N"][4 * c + w] for w in range(4)]
                        + [st["creepage"][4 * c + w] for w in range(4)]
                        + [st["adhesion"][4 * c + w] for w in range(4)])
    write_table(os.path.join(out, "steady_cars.csv"),
              ["case", "car", "decel_ms2", "body_pitch_rad", "net_coupler_force_on_car_N",
               "bogie_diff_N", "bogie_diff_estimate_N", "in_bogie1_N", "in_bogie2_N",
               "in_bogie_estimate_N"] + [f"P{w}_N" for w in range(1, 5)]
              + [f"F{w}_N" for w in range(1, 5)] + [f"creepage{w}" for w in range(1, 5)]
              + [f"F{w}_over_P{w}" for w in range(1, 5)], rows)
