"""The cases of the Monte Carlo and of the grid, the Dask cluster, and the
mc, timing and grid phases."""

import csv
import json
import os
import subprocess
import sys
import time

from .case import MONITOR_X, peaks_case

QUICK = {"on": False}


#: Just below the smooth track's lock threshold (wheel 4: no lock up to
#: 8.75 kN m, locks from 9; docs/results.md study 3).
THRESHOLD_KNM = 8.75


def mc_cases(seeds, lock_seeds, threshold_seeds=0):
    base = dict(speed_kmh=185.0, gradient_permille=5.0, surface="dry", monitor=MONITOR_X)
    if QUICK["on"]:
        base["tmax"] = 1.0
    irr = dict(irregularity="german-low", short_wave=True)
    cases = [dict(base, torque_knm=7.0)] + [dict(base, torque_knm=9.0)]   # smooth references
    cases += [dict(base, torque_knm=7.0, seed=s, **irr) for s in range(1, seeds + 1)]
    cases += [dict(base, torque_knm=9.0, seed=s, **irr) for s in range(1, lock_seeds + 1)]
    if threshold_seeds:
        cases += [dict(base, torque_knm=THRESHOLD_KNM)]
        cases += [dict(base, torque_knm=THRESHOLD_KNM, seed=s, **irr)
                  for s in range(1, threshold_seeds + 1)]
    return cases


GRID_TORQUES = [3, 4, 5, 6, 7, 8, 8.5, 9, 9.5, 10, 10.5, 11, 13]
GRID_GRADIENTS = [0, 5, 20, 40]
GRID_SURFACES = ["dry", "wet"]
GRID_TMAX = 120.0  # vtbrake-sweep's run_until_stop(it, 120.0)


def grid_cases():
    if QUICK["on"]:
        return [dict(torque_knm=float(t), gradient_permille=float(g), surface=s, tmax=GRID_TMAX)
                for s in GRID_SURFACES[:1] for g in (0.0, 40.0) for t in (7.0, 11.0)]
    return [dict(torque_knm=float(t), gradient_permille=float(g), surface=s, tmax=GRID_TMAX)
            for s in GRID_SURFACES for g in GRID_GRADIENTS for t in GRID_TORQUES]


class Cluster:
    """A Client on a LocalCluster (or on --scheduler), closed on exit."""

    def __init__(self, args):
        self.args = args
        self.cluster = self.client = None

    def __enter__(self):
        from distributed import Client, LocalCluster
        t0 = time.perf_counter()
        if self.args.scheduler:
            self.client = Client(self.args.scheduler)
        else:
            self.cluster = LocalCluster(n_workers=self.args.workers, threads_per_worker=1,
                                        processes=True, host="127.0.0.1",
                                        dashboard_address="127.0.0.1:0")
            self.client = Client(self.cluster)
        self.startup = time.perf_counter() - t0
        n = len(self.client.scheduler_info()["workers"])
        print("cluster: %d workers (%s), up in %.1f s" % (n, self.args.scheduler or "local",
                                                         self.startup), flush=True)
        return self.client

    def __exit__(self, *exc):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        return False


def load_timing(out):
    p = os.path.join(out, "timing.json")
    if os.path.exists(p):
        with open(p) as f:
            return json.load(f)
    return {}


def save_timing(out, update):
    t = load_timing(out)
    t.update(update)
    t["machine"] = {"cpus": os.cpu_count(), "load_average": os.getloadavg()}
    with open(os.path.join(out, "timing.json"), "w") as f:
        json.dump(t, f, indent=2, sort_keys=True)
        f.write("\n")


def strip_wall(r):
    return {k: v for k, v in r.items() if k != "wall_time_s"}


# ---------------------------------------------------------------------------
# Phases
# ---------------------------------------------------------------------------

def case_key(c):
    return json.dumps(c, sort_keys=True)


def seeds_frame(df):
    """The columns of seeds.csv (those the report uses), of a to_frame() frame."""
    keep = ["case_torque_knm", "case_irregularity", "case_seed", "braking_distance_m",
            "braking_time_s", "mean_deceleration_ms2", "steps", "mean_iterations",
            "energy_residual_rel", "wall_time_s"]
    keep += [c for c in df.columns if c.startswith("rail_")]
    keep += ["wheel%d_%s" % (k, f) for k in (1, 2, 3, 4)
             for f in ("max_vertical_force_N", "max_longitudinal_force_N", "max_creepage",
                       "locked_time_s", "lock_events", "release_events", "first_lock_time_s")]
    return df[[c for c in keep if c in df.columns]]


#: the cases the check phase reruns: seed 1 at 7 kN m and at 9 kN m (a few
#: seconds each)
CHECK_CASES = 2


def check_cases():
    return [c for c in mc_cases(1, 1) if "seed" in c][:CHECK_CASES]


def _rows(frame):
    import io
    buf = io.StringIO()
    seeds_frame(frame).to_csv(buf, index=False, float_format="%.10g")
    return buf.getvalue()


def _differences(fresh, committed):
    """{seed label: [(column, committed, fresh)]} of the rows of fresh
    against the same cases' rows in committed (every column but the wall time)."""
    key = ("case_torque_knm", "case_irregularity", "case_seed")
    out = {}
    for row in fresh:
        old = [r for r in committed if all(r.get(k) == row[k] for k in key)]
        label = "seed %s at %s kN m" % (row["case_seed"], row["case_torque_knm"])
        out[label] = [(k, old[0].get(k) if old else "(no row)", row[k])
                      for k in row if k != "wall_time_s" and (not old or old[0].get(k) != row[k])]
    return out


def phase_check(args, vtbrake):
    """Reruns seed 1 at 7 and at 9 kN m in this process (no cluster, a few
    seconds each) and compares every column but the wall time, as seeds.csv
    writes them (%.10g), with <out>/rerun.csv, the same cases' rows as the
    code gave them when rerun.csv was written (by the mc phase, from its
    runs, or by --write-rerun): exits 1 on a difference, so a drift of the
    code shows (scripts/check_docs.py runs it).  It also says whether
    seeds.csv itself has those rows (the study is deterministic per seed: a
    difference there means seeds.csv is from older code), and prints a few
    of the figures both give."""
    cases = check_cases()
    text = _rows(vtbrake.to_frame([peaks_case(**c) for c in cases], cases))
    fresh = list(csv.DictReader(text.splitlines()))
    path = os.path.join(args.out, "rerun.csv")
    if args.write_rerun:
        with open(path, "w") as f:
            f.write(text)
        print("wrote %s" % path)
    with open(path, newline="") as f:
        bad = _differences(fresh, list(csv.DictReader(f)))
    with open(os.path.join(args.out, "seeds.csv"), newline="") as f:
        seeds = list(csv.DictReader(f))
    stale = _differences(fresh, seeds)
    key = ("case_torque_knm", "case_irregularity", "case_seed")
    for row in fresh:
        label = "seed %s at %s kN m" % (row["case_seed"], row["case_torque_knm"])
        old = [r for r in seeds if all(r.get(k) == row[k] for k in key)]
        print("%s: %s rerun.csv; seeds.csv %s" % (
            label, "differs from" if bad[label] else "as in",
            "as the code gives it" if not stale[label] else
            "from older code, %d of %d columns differ" % (len(stale[label]), len(row) - 1)))
        for k, was, now in bad[label]:
            print("  %s: rerun.csv %s, rerun %s" % (k, was, now))
        for k in ("braking_distance_m", "wheel1_max_vertical_force_N", "rail_peak_long_acc_m_s2",
                  "wheel4_lock_events"):
            print("  %s: rerun %s, seeds.csv %s" % (k, row[k], old[0].get(k) if old else "-"))
    n_bad = sum(1 for v in bad.values() if v)
    print("monte-carlo check: %d of %d rerun seeds as in rerun.csv, %d as in seeds.csv"
          % (len(fresh) - n_bad, len(fresh), sum(1 for v in stale.values() if not v)))
    if n_bad:
        sys.exit(1)


def phase_mc(args, vtbrake):
    """Runs the cases not yet in <work>/mc_results.jsonl (one JSON result a
    line, appended as each case finishes: an interrupted run resumes), then
    writes <work>/mc_results.csv (every column) and <out>/seeds.csv (the
    columns the report uses) from all of them."""
    cases = mc_cases(args.seeds, args.lock_seeds, args.threshold_seeds)
    os.makedirs(args.work, exist_ok=True)
    store = os.path.join(args.work, "mc_results.jsonl")
    done = {}
    if os.path.exists(store):
        with open(store) as f:
            for line in f:
                if line.strip():
                    d = json.loads(line)
                    done[case_key(d["case"])] = d["result"]
    todo = [c for c in cases if case_key(c) not in done]
    print("mc: %d cases, %d done before, %d to run" % (len(cases), len(cases) - len(todo),
                                                      len(todo)), flush=True)
    wall = 0.0
    if todo:
        with open(store, "a") as f, Cluster(args) as client:
            def save(i, r):
                f.write(json.dumps({"case": todo[i], "result": r}) + "\n")
                f.flush()

            t0 = time.perf_counter()
            res = vtbrake.sweep(todo, client=client, progress=True, function=peaks_case,
                                on_result=save)
            wall = time.perf_counter() - t0
        for c, r in zip(todo, res):
            done[case_key(c)] = r
    res = [done[case_key(c)] for c in cases]
    errors = [r for r in res if "error" in r]
    print("mc: %.0f s wall, %d errors" % (wall, len(errors)), flush=True)
    for e in errors[:5]:
        print("  ", e)
    df = vtbrake.to_frame(res, cases)
    df.to_csv(os.path.join(args.work, "mc_results.csv"), index=False)
    seeds_frame(df).to_csv(os.path.join(args.out, "seeds.csv"), index=False, float_format="%.10g")
    # the check phase's reference: the same cases' rows, as these runs gave them
    check = check_cases()
    with open(os.path.join(args.out, "rerun.csv"), "w") as f:
        f.write(_rows(vtbrake.to_frame([done[case_key(c)] for c in check], check)))
    if todo:
        runs = load_timing(args.out).get("mc_runs", [])
        runs.append({"cases": len(todo), "wall_s": wall, "workers": args.workers,
                     "scheduler": args.scheduler or "LocalCluster",
                     "run_time_sum_s": float(sum(done[case_key(c)].get("wall_time_s", 0.0)
                                                 for c in todo)),
                     "errors": len(errors), "load_average_after": os.getloadavg()})
        save_timing(args.out, {"mc_runs": runs})


def phase_timing(args, vtbrake):
    n = args.timing_seeds
    cases = mc_cases(n, 0)[2:]
    print("timing: %d cases serially, in the pool and on the cluster" % n, flush=True)
    t0 = time.perf_counter()
    ser = vtbrake.sweep(cases, max_workers=1, function=peaks_case)
    t_ser = time.perf_counter() - t0
    t0 = time.perf_counter()
    pool = vtbrake.sweep(cases, max_workers=args.workers, function=peaks_case)
    t_pool = time.perf_counter() - t0
    with Cluster(args) as client:
        t0 = time.perf_counter()
        dask = vtbrake.sweep(cases, client=client, function=peaks_case)
        t_dask = time.perf_counter() - t0
    same_pool = [strip_wall(a) for a in ser] == [strip_wall(b) for b in pool]
    same_dask = [strip_wall(a) for a in ser] == [strip_wall(b) for b in dask]
    same_mc = None
    p = os.path.join(args.work, "mc_results.jsonl")
    if os.path.exists(p):
        stored = {}
        with open(p) as f:
            for line in f:
                if line.strip():
                    d = json.loads(line)
                    stored[case_key(d["case"])] = d["result"]
        if all(case_key(c) in stored for c in cases):
            same_mc = [strip_wall(stored[case_key(c)]) for c in cases] == \
                [strip_wall(a) for a in ser]
    print("timing: serial %.1f s, pool %.1f s, cluster %.1f s; same bits: pool %s, cluster %s, "
          "mc phase %s" % (t_ser, t_pool, t_dask, same_pool, same_dask, same_mc), flush=True)
    runs = load_timing(args.out).get("timing_runs", [])
    runs.append({"cases": n, "serial_s": t_ser, "pool_s": t_pool, "cluster_s": t_dask,
                 "workers": args.workers, "same_bits_pool": same_pool,
                 "same_bits_cluster": same_dask, "same_bits_mc_phase": same_mc,
                 "run_time_sum_serial_s": sum(r["wall_time_s"] for r in ser),
                 "load_average_after": os.getloadavg()})
    save_timing(args.out, {"timing_runs": runs})


SWEEP_FIELDS = ["braking_distance_m", "braking_time_s", "mean_deceleration_ms2"]


def sweep_exe(build):
    p = os.path.join(build, "tools", "vtbrake-sweep")
    if not os.access(p, os.X_OK):
        sys.exit("studies monte-carlo: %s not built" % p)
    return p


def phase_grid(args, vtbrake):
    cases = grid_cases()
    print("grid: %d cases" % len(cases), flush=True)
    with Cluster(args) as client:
        t0 = time.perf_counter()
        res = vtbrake.sweep(cases, client=client, progress=True)
        t_dask = time.perf_counter() - t0
    df = vtbrake.to_frame(res, cases)
    df.to_csv(os.path.join(args.out, "grid.csv"), index=False)
    # vtbrake-sweep: one run a surface, C threads in one process
    exe = sweep_exe(args.build)
    rows = {}
    t0 = time.perf_counter()
    torques = sorted({c["torque_knm"] for c in cases})
    gradients = sorted({c["gradient_permille"] for c in cases})
    for surface in sorted({c["surface"] for c in cases}):
        p = subprocess.run([exe, "--torques", ",".join("%g" % t for t in torques),
                            "--gradients", ",".join("%g" % g for g in gradients),
                            "--surface", surface, "--threads", str(args.workers),
                            "--format", "csv"], capture_output=True, text=True, check=True)
        for r in csv.DictReader(p.stdout.splitlines()):
            rows[(float(r["torque_kNm"]), float(r["gradient_permille"]), r["surface"])] = r
    t_c = time.perf_counter() - t0
    # vtbrake-sweep's CSV formats: %.4f distance, %.5f time, %.6f deceleration,
    # %.5f locked time, %d events, %.6g max creepage and frictional work
    compared = mismatches = 0
    bad = []
    for c, r in zip(cases, res):
        row = rows[(c["torque_knm"], c["gradient_permille"], c["surface"])]
        stopped = r["stopped"]  # without a stop: None here, empty in the CSV
        mine = {"status": "0", "stopped": "%d" % stopped,
                "braking_distance_m": "%.4f" % r["braking_distance_m"] if stopped else "",
                "braking_time_s": "%.5f" % r["braking_time_s"] if stopped else "",
                "mean_deceleration_ms2": "%.6f" % r["mean_deceleration_ms2"]}
        for k, w in enumerate(r["wheels"], 1):
            mine["w%d_locked_time_s" % k] = "%.5f" % w["locked_time_s"]
            mine["w%d_lock_events" % k] = "%d" % w["lock_events"]
            mine["w%d_release_events" % k] = "%d" % w["release_events"]
            mine["w%d_max_creepage" % k] = "%.6g" % w["max_creepage"]
            mine["w%d_frictional_work_J" % k] = "%.6g" % w["frictional_work_J"]
        for k, v in mine.items():
            compared += 1
            if row[k] != v:
                mismatches += 1
                bad.append((c, k, row[k], v))
    print("grid: vtbrake.sweep on the cluster %.1f s, vtbrake-sweep (%d threads) %.1f s; "
          "%d fields compared, %d differ" % (t_dask, args.workers, t_c, compared, mismatches),
          flush=True)
    for b in bad[:10]:
        print("   ", b)
    save_timing(args.out, {"grid": {"cases": len(cases), "cluster_s": t_dask,
                                    "vtbrake_sweep_s": t_c, "threads": args.workers,
                                    "fields_compared": compared, "fields_differing": mismatches,
                                    "run_time_sum_s": float(df["wall_time_s"].sum())}})


# ---------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------
