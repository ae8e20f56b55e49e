"""The report phase: statistics, figures and tables from the CSVs."""

import json
import math
import os

from .case import MONITOR_X
from .phases import THRESHOLD_KNM, load_timing

PAPER = {"p_ratio": "3-4", "acc": 18.0, "disp_mm": 0.033}


def t_quantile(n):
    try:
        from scipy.stats import t
        return float(t.ppf(0.975, n - 1))
    except ImportError:  # the normal quantile: good enough for n of 30 and more
        return 1.96


def wilson(k, n, z=1.96):
    """Wilson 95 % interval of a proportion k / n."""
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def stats(x):
    import numpy as np
    x = np.asarray(x, dtype=float)
    n = x.size
    m = float(x.mean())
    s = float(x.std(ddof=1)) if n > 1 else 0.0
    h = t_quantile(n) * s / math.sqrt(n) if n > 1 else float("nan")
    q = np.percentile(x, [5, 50, 95])
    return dict(n=n, mean=m, std=s, ci_low=m - h, ci_high=m + h, min=float(x.min()),
                p5=float(q[0]), median=float(q[1]), p95=float(q[2]), max=float(x.max()))


def phase_report(args, vtbrake):
    import pandas as pd
    from ..common import plt, save

    # m/s^2, the library's gravity (G_ACC in lib/integrator/integrator_impl.h;
    # not in the API)
    G = 9.81
    with vtbrake.Vehicle() as v:
        static = v.total_mass * G / 4.0
    df = pd.read_csv(os.path.join(args.out, "seeds.csv"), float_precision="round_trip")
    failed = df["braking_distance_m"].isna()
    if failed.any():
        print("report: %d failed cases left out (see mc_results.jsonl)" % failed.sum())
        df = df[~failed]
    smooth = df[df["case_irregularity"].isna()].set_index("case_torque_knm")
    irr = df[df["case_irregularity"].notna()]
    d7 = irr[irr["case_torque_knm"] == 7.0].sort_values("case_seed")
    d9 = irr[irr["case_torque_knm"] == 9.0].sort_values("case_seed")
    s7, s9 = smooth.loc[7.0], smooth.loc[9.0]
    dth = irr[irr["case_torque_knm"] == THRESHOLD_KNM].sort_values("case_seed")
    sth = smooth.loc[THRESHOLD_KNM] if THRESHOLD_KNM in smooth.index else None
    wheels = [1, 2, 3, 4]

    quantities = []  # (key, label, unit, scale, column)
    for k in wheels:
        quantities.append(("P%d_max_kN" % k, "peak P, wheel %d" % k, "kN", 1e-3,
                           "wheel%d_max_vertical_force_N" % k))
    for k in wheels:
        quantities.append(("P%d_max_static" % k, "peak P / static load, wheel %d" % k, "-",
                           1.0 / static, "wheel%d_max_vertical_force_N" % k))
    quantities += [
        ("F1_max_kN", "peak F, wheel 1", "kN", 1e-3, "wheel1_max_longitudinal_force_N"),
        ("rail_acc", "rail peak long. acceleration, as sampled", "m/s²", 1.0,
         "rail_peak_long_acc_m_s2"),
        ("rail_acc_lp", "rail peak long. acceleration, ≤ 500 Hz", "m/s²", 1.0,
         "rail_peak_long_acc_lp_m_s2"),
        ("rail_disp", "rail peak long. displacement", "mm", 1e3, "rail_peak_long_disp_m"),
        ("rail_vert", "rail peak vertical displacement", "mm", 1e3, "rail_peak_vert_disp_m"),
        ("distance", "braking distance", "m", 1.0, "braking_distance_m"),
        ("time", "braking time", "s", 1.0, "braking_time_s"),
    ]
    rows = []
    for key, label, unit, scale, col in quantities:
        st = stats(d7[col] * scale)
        rows.append(dict(torque_knm=7.0, quantity=key, label=label, unit=unit,
                         smooth=float(s7[col] * scale), seed1=float(d7[col].iloc[0] * scale),
                         **st))
    lock_cols = []
    for k in wheels:
        lock_cols.append(("locked_w%d" % k, "locked time, wheel %d" % k, "s", 1.0,
                          "wheel%d_locked_time_s" % k))
    for key, label, unit, scale, col in lock_cols + [q for q in quantities
                                                      if q[0] in ("distance", "time",
                                                                  "P1_max_kN", "P4_max_kN")]:
        st = stats(d9[col] * scale)
        rows.append(dict(torque_knm=9.0, quantity=key, label=label, unit=unit,
                         smooth=float(s9[col] * scale), seed1=float(d9[col].iloc[0] * scale),
                         **st))
    if len(dth) and sth is not None:
        for key, label, unit, scale, col in lock_cols + [q for q in quantities
                                                          if q[0] in ("distance", "time")]:
            st = stats(dth[col] * scale)
            rows.append(dict(torque_knm=THRESHOLD_KNM, quantity=key, label=label, unit=unit,
                             smooth=float(sth[col] * scale),
                             seed1=float(dth[col].iloc[0] * scale), **st))
    summary = pd.DataFrame(rows)
    summary.to_csv(os.path.join(args.out, "summary.csv"), index=False, float_format="%.6g")

    # locks at 9 kN m: which wheels, first lock times
    lock = []
    for T, d, sm in ((9.0, d9, s9), (THRESHOLD_KNM, dth, sth)):
        if not len(d) or sm is None:
            continue
        for k in wheels:
            ev = d["wheel%d_lock_events" % k]
            fl = d["wheel%d_first_lock_time_s" % k]
            lt = d["wheel%d_locked_time_s" % k]
            locked = fl[fl >= 0]
            n_lock = int((ev > 0).sum())
            lo, hi = wilson(n_lock, len(d))
            lock.append(dict(torque_knm=T, wheel=k, seeds=len(d), seeds_locking=n_lock,
                             p_lock_ci_low=lo, p_lock_ci_high=hi,
                             smooth_locks=int(sm["wheel%d_lock_events" % k] > 0),
                             smooth_locked_time_s=float(sm["wheel%d_locked_time_s" % k]),
                             smooth_first_lock_s=float(sm["wheel%d_first_lock_time_s" % k]),
                             locked_time_mean_s=float(lt.mean()),
                             locked_time_max_s=float(lt.max()),
                             first_lock_median_s=float(locked.median()) if len(locked) else -1,
                             first_lock_min_s=float(locked.min()) if len(locked) else -1,
                             first_lock_max_s=float(locked.max()) if len(locked) else -1))
    order = {}
    for _, r in d9.iterrows():
        fl = [(r["wheel%d_first_lock_time_s" % k], k) for k in wheels
              if r["wheel%d_first_lock_time_s" % k] >= 0]
        o = "".join(str(k) for _, k in sorted(fl)) or "none"
        order[o] = order.get(o, 0) + 1
    lockdf = pd.DataFrame(lock)
    lockdf.to_csv(os.path.join(args.out, "locks.csv"), index=False, float_format="%.6g")
    any7 = int(sum((d7["wheel%d_lock_events" % k] > 0) for k in wheels).astype(bool).sum())

    # convergence of the mean with the number of seeds
    conv_q = [("P1_max_kN", "wheel1_max_vertical_force_N", 1e-3, d7, "peak P wheel 1 (kN), 7 kN m"),
              ("P4_max_kN", "wheel4_max_vertical_force_N", 1e-3, d7, "peak P wheel 4 (kN), 7 kN m"),
              ("rail_acc_lp", "rail_peak_long_acc_lp_m_s2", 1.0, d7,
               "rail peak long. acc. ≤ 500 Hz (m/s²), 7 kN m"),
              ("rail_disp", "rail_peak_long_disp_m", 1e3, d7, "rail peak long. displ. (mm), 7 kN m"),
              ("distance9", "braking_distance_m", 1.0, d9, "braking distance (m), 9 kN m"),
              ("locked_w4", "wheel4_locked_time_s", 1.0, d9, "locked time wheel 4 (s), 9 kN m")]
    conv = []
    ns = sorted(set([2, 3, 5, 10, 20, 30, 50, 75, 100, 150, 200, 300, 500] + [len(d7), len(d9)]))
    for key, col, scale, d, _ in conv_q:
        x = (d[col] * scale).to_numpy()
        for n in ns:
            if n <= len(x):
                st = stats(x[:n])
                conv.append(dict(quantity=key, seeds=n, mean=st["mean"], ci_low=st["ci_low"],
                                 ci_high=st["ci_high"], half_width=st["ci_high"] - st["mean"]))
    convdf = pd.DataFrame(conv)
    convdf.to_csv(os.path.join(args.out, "convergence.csv"), index=False, float_format="%.6g")

    # ---- figures
    def hist(ax, x, ref=None, seed1=None, paper=None, xlabel=""):
        ax.hist(x, bins=30, color="tab:blue", alpha=0.75)
        if ref is not None:
            ax.axvline(ref, color="k", lw=1.5, label="smooth track")
        if seed1 is not None:
            ax.axvline(seed1, color="tab:orange", lw=1.2, ls="--", label="seed 1 (docs/results.md)")
        if paper is not None:
            ax.axvline(paper, color="tab:red", lw=1.2, ls=":", label="paper")
        ax.set(xlabel=xlabel, ylabel="seeds")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)

    n7, n9 = len(d7), len(d9)
    fig, axs = plt.subplots(2, 2, figsize=(11, 7.5))
    for ax, k in zip(axs.flat, wheels):
        col = "wheel%d_max_vertical_force_N" % k
        hist(ax, d7[col] / 1e3, s7[col] / 1e3, d7[col].iloc[0] / 1e3,
             xlabel="peak vertical force P, wheel %d (kN)" % k)
        sec = ax.secondary_xaxis("top", functions=(lambda p: p * 1e3 / static,
                                                   lambda r: r * static / 1e3))
        sec.set_xlabel("multiple of the static load %.2f kN" % (static / 1e3))
    fig.suptitle("Peak vertical wheel-rail force over the stop, %d random profiles "
                 "(German low + short wave), 185 km/h, 7 kN m, 5 ‰, dry" % n7)
    fig.tight_layout()
    save(fig, os.path.join(args.out, "peak_vertical_force.png"))

    fig, axs = plt.subplots(2, 2, figsize=(11, 7.5))
    hist(axs[0][0], d7["rail_peak_long_acc_m_s2"], s7["rail_peak_long_acc_m_s2"],
         d7["rail_peak_long_acc_m_s2"].iloc[0],
         xlabel="rail peak longitudinal acceleration, as sampled (m/s²)")
    hist(axs[0][1], d7["rail_peak_long_acc_lp_m_s2"], s7["rail_peak_long_acc_lp_m_s2"],
         d7["rail_peak_long_acc_lp_m_s2"].iloc[0],
         xlabel="rail peak longitudinal acceleration, ≤ 500 Hz (m/s²)  [paper: 18 m/s²]")
    hist(axs[1][0], d7["rail_peak_long_disp_m"] * 1e3, s7["rail_peak_long_disp_m"] * 1e3,
         d7["rail_peak_long_disp_m"].iloc[0] * 1e3, PAPER["disp_mm"],
         xlabel="rail peak longitudinal displacement (mm)")
    b0 = s7["braking_distance_m"]
    hist(axs[1][1], (d7["braking_distance_m"] - b0) * 1e3, 0.0,
         (d7["braking_distance_m"].iloc[0] - b0) * 1e3,
         xlabel="braking distance minus the smooth track's %.3f m (mm)" % b0)
    fig.suptitle("Rail response at ring chainage %g m and braking distance, %d profiles, 7 kN m"
                 % (MONITOR_X, n7))
    fig.tight_layout()
    save(fig, os.path.join(args.out, "rail_and_distance.png"))

    fig, axs = plt.subplots(1, 3, figsize=(15, 4.2))
    data = [d9["wheel%d_locked_time_s" % k] for k in wheels]
    axs[0].boxplot(data, labels=["wheel %d" % k for k in wheels], showfliers=True)
    axs[0].plot(wheels, [s9["wheel%d_locked_time_s" % k] for k in wheels], "k_", ms=25,
                mew=2, label="smooth track")
    axs[0].set(ylabel="locked time (s)", title="(a) locked time at 9 kN m, %d profiles" % n9)
    axs[0].legend(fontsize=8)
    axs[0].grid(alpha=0.3)
    b0 = s9["braking_distance_m"]
    hist(axs[1], d9["braking_distance_m"] - b0, 0.0, d9["braking_distance_m"].iloc[0] - b0,
         xlabel="braking distance at 9 kN m minus the smooth track's %.1f m (m)" % b0)
    axs[1].set_title("(b) braking distance at 9 kN m")
    fl = d9["wheel4_first_lock_time_s"]
    hist(axs[2], fl, s9["wheel4_first_lock_time_s"], fl.iloc[0],
         xlabel="first lock of wheel 4 at 9 kN m (s after brake application)")
    n_l = int(sum((dth["wheel%d_lock_events" % k] > 0) for k in wheels).astype(bool).sum()) \
        if len(dth) else 0
    axs[2].set_title("(c) when wheel 4 locks (at %g kN m: %d of %d profiles lock)"
                     % (THRESHOLD_KNM, n_l, len(dth)), fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(args.out, "locks.png"))

    fig, axs = plt.subplots(2, 3, figsize=(13, 7))
    for ax, (key, col, scale, d, title) in zip(axs.flat, conv_q):
        c = convdf[convdf["quantity"] == key]
        ax.fill_between(c["seeds"], c["ci_low"], c["ci_high"], color="tab:blue", alpha=0.25,
                        label="95 % CI of the mean")
        ax.plot(c["seeds"], c["mean"], "o-", color="tab:blue", ms=3, label="mean")
        ax.set(xscale="log", xlabel="number of seeds", title=title)
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Mean and its 95 % confidence interval against the number of random profiles")
    fig.tight_layout()
    save(fig, os.path.join(args.out, "convergence.png"))

    # ---- the grid: lock torques and the shortest stop per surface and gradient
    nan = float("nan")
    gp = os.path.join(args.out, "grid.csv")
    grid_rows = []
    if os.path.exists(gp):
        g = pd.read_csv(gp, float_precision="round_trip")
        g["locks"] = sum(g["wheel%d_lock_events" % k] for k in wheels) > 0
        for (surf, grad), d in g.groupby(["case_surface", "case_gradient_permille"]):
            d = d.sort_values("case_torque_knm")
            free = d[~d["locks"]]["case_torque_knm"]
            lk = d[d["locks"]]["case_torque_knm"]
            best = d.loc[d["braking_distance_m"].idxmin()]
            at7 = d[d["case_torque_knm"] == 7.0]
            at13 = d[d["case_torque_knm"] == 13.0]["wheel4_locked_time_s"]
            grid_rows.append(dict(
                surface=surf, gradient_permille=grad,
                no_lock_up_to_knm=float(free[free < lk.min()].max()) if len(lk) else
                float(free.max()),
                locks_from_knm=float(lk.min()) if len(lk) else float("nan"),
                shortest_stop_knm=float(best["case_torque_knm"]),
                shortest_stop_m=float(best["braking_distance_m"]),
                distance_7knm_m=float(at7["braking_distance_m"].iloc[0]) if len(at7) else nan,
                time_7knm_s=float(at7["braking_time_s"].iloc[0]) if len(at7) else nan,
                locked_time_w4_13knm_s=float(at13.iloc[0]) if len(at13) else nan))
        pd.DataFrame(grid_rows).to_csv(os.path.join(args.out, "grid_summary.csv"), index=False,
                                       float_format="%.6g")

    # ---- tables on stdout, for docs/monte-carlo.md
    print("static load %.1f N; %d seeds at 7 kN m, %d at 9 kN m, %d at %g kN m"
          % (static, n7, n9, len(dth), THRESHOLD_KNM))
    print("\n| quantity | smooth | seed 1 | mean [95 % CI] | std | min | 5 % | median | 95 % | max |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        f = "%.4g"
        print("| %s (%s), %g kN m | %s | %s | %s [%s, %s] | %s | %s | %s | %s | %s | %s |"
              % (r["label"], r["unit"], r["torque_knm"], f % r["smooth"], f % r["seed1"],
                 f % r["mean"], f % r["ci_low"], f % r["ci_high"], f % r["std"], f % r["min"],
                 f % r["p5"], f % r["median"], f % r["p95"], f % r["max"]))
    print("\nlocks at 9 and %g kN m:" % THRESHOLD_KNM)
    print(lockdf.to_string(index=False))
    if len(dth):
        anyl = sum((dth["wheel%d_lock_events" % k] > 0) for k in wheels).astype(bool)
        lo, hi = wilson(int(anyl.sum()), len(dth))
        print("%g kN m: a wheel locks in %d of %d seeds (95 %% CI %.2f-%.2f); smooth: %s"
              % (THRESHOLD_KNM, anyl.sum(), len(dth), lo, hi,
                 [int(sth["wheel%d_lock_events" % k]) for k in wheels]))
        dd = dth["braking_distance_m"] - sth["braking_distance_m"]
        print("braking distance minus smooth at %g kN m: %.3f .. %.3f m (mean %.3f)"
              % (THRESHOLD_KNM, dd.min(), dd.max(), dd.mean()))
    print("lock orders at 9 kN m (first lock time order):", dict(sorted(order.items(),
                                                             key=lambda kv: -kv[1])))
    print("seeds with any lock at 7 kN m: %d of %d" % (any7, n7))
    for k in wheels:
        r = d7["wheel%d_max_vertical_force_N" % k] / static
        print("wheel %d: peak P >= 1.5 static in %d seeds, >= 2 in %d, >= 3 in %d; max %.2f"
              % (k, (r >= 1.5).sum(), (r >= 2).sum(), (r >= 3).sum(), r.max()))
    print("rail disp above smooth in %d of %d seeds; >= paper 0.033 mm in %d"
          % ((d7["rail_peak_long_disp_m"] > s7["rail_peak_long_disp_m"]).sum(), n7,
             (d7["rail_peak_long_disp_m"] >= 0.033e-3).sum()))
    print("rail acc (<=500 Hz) >= 18 m/s2 in %d seeds; raw >= 18 in %d"
          % ((d7["rail_peak_long_acc_lp_m_s2"] >= 18).sum(),
             (d7["rail_peak_long_acc_m_s2"] >= 18).sum()))
    dd = d7["braking_distance_m"] - s7["braking_distance_m"]
    print("braking distance minus smooth at 7 kN m: %.3f .. %.3f m (mean %.3f)"
          % (dd.min(), dd.max(), dd.mean()))
    dd = d9["braking_distance_m"] - s9["braking_distance_m"]
    print("braking distance minus smooth at 9 kN m: %.3f .. %.3f m (mean %.3f)"
          % (dd.min(), dd.max(), dd.mean()))
    print("P1 mean > P4 mean at 7 kN m (peak):", d7["wheel1_max_vertical_force_N"].mean() >
          d7["wheel4_max_vertical_force_N"].mean())
    if grid_rows:
        print("\n| surface | gradient (‰) | no lock up to (kN m) | locks from (kN m) | "
              "shortest stop | 7 kN m: distance / time | wheel 4 locked at 13 kN m (s) |")
        print("|---|---|---|---|---|---|---|")
        for r in grid_rows:
            print("| %s | %g | %g | %g | %g kN m, %.1f m | %.1f m / %.2f s | %.1f |"
                  % (r["surface"], r["gradient_permille"], r["no_lock_up_to_knm"],
                     r["locks_from_knm"], r["shortest_stop_knm"], r["shortest_stop_m"],
                     r["distance_7knm_m"], r["time_7knm_s"], r["locked_time_w4_13knm_s"]))
    print("\nconvergence:")
    print(convdf.to_string(index=False))
    print("\ntiming:", json.dumps(load_timing(args.out), indent=1))
