"""The bridge braking study's runs, summary and figures:
`python3 -m studies bridge-braking [options]` (scripts/ on sys.path)."""
import argparse
import csv
import json
import multiprocessing
import os
import subprocess
import time

from . import __doc__ as STUDY_DOC
from . import cases


def vtbrake_run(build, case, out=None):
    """vtbrake-run on a case (written to OUT.json, its --out to OUT/); the
    summary is kept in OUT.summary.json, and a run whose summary is there
    is not run again (a study stopped part way resumes)."""
    os.makedirs(os.path.dirname(out) if out else ".", exist_ok=True)
    done = out + ".summary.json" if out else None
    if done and os.path.exists(done):
        with open(done) as f:
            return json.load(f)
    path = (out or "case") + ".json"
    with open(path, "w") as f:
        json.dump(case, f, indent=1)
    args = [os.path.join(build, "tools", "vtbrake-run"), "--case", path]
    if out:
        args += ["--out", out]
    t0 = time.time()
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: %s" % (path, p.stderr.strip()))
    s = json.loads(p.stdout)
    s["_wall_s"] = time.time() - t0
    if done:
        with open(done, "w") as f:
            json.dump(s, f)
    return s


def figures_of(s, bridge):
    """The figures of one summary (dynamic or the code's)."""
    d = s["structures"][0]
    b = d["bearings"][cases.BRIDGES[bridge]["fixed"]]
    peak = b["force_max_kN"] if abs(b["force_max_kN"]) >= abs(b["force_min_kN"]) \
        else b["force_min_kN"]
    an = s["structures_analysis"]
    return {"bearing_kN": peak,
            "stress_max_MPa": an["additional_rail_stress_max_MPa"],
            "stress_min_MPa": an["additional_rail_stress_min_MPa"],
            "relative_mm": d["traffic"]["rail_deck_relative_displacement_max_mm"],
            "deck_end_mm": d["traffic"]["deck_end_displacement_max_mm"],
            "slipped": s["rail"]["slipped_supports"]}


def one(job):
    build, out, key = job
    b, v, k, sc, g = key
    name = cases.name(*key)
    dist = None
    if sc == "stop":
        r = vtbrake_run(build, cases.rigid_case(v, k, g), os.path.join(out, "runs", name + "-rigid"))
        dist = r["braking_distance_m"]
    s = vtbrake_run(build, cases.dynamic_case(b, v, k, sc, g, dist), os.path.join(out, "runs", name))
    return name, key, dist, s


def slip_zone(out, name, u0):
    """The supports whose |rail - base| reached the law's elastic limit u0
    (m) during the run (rail_envelope.csv's envelope): their count and the
    first and last chainage.  (The rail block's slipped_supports also
    counts the supports whose u_p moved when they turned loaded under the
    passing train, docs/cases.md, so it is not "the track slipped".)"""
    xs = []
    with open(os.path.join(out, "runs", name, "rail_envelope.csv")) as f:
        for r in csv.DictReader(f):
            if r["relative_displacement_max_mm"] and \
                    float(r["relative_displacement_max_mm"]) >= 1e3 * u0 * (1.0 - 1e-9):
                xs.append(float(r["x_m"]))
    return (len(xs), min(xs), max(xs)) if xs else (0, None, None)


def plots(out, code, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for bridge in cases.BRIDGES:
        runs = [(n, key, s) for n, key, _, s in results if key[0] == bridge]
        if not runs:
            continue
        fig, axes = plt.subplots(3, 1, figsize=(10, 11))
        ax = axes[0]
        cx = code[bridge]["x0"]
        env = _columns(os.path.join(out, "runs", "code-" + bridge, "structures_rail.csv"))
        ax.plot([x - cx for x in env["x_m"]], env["additional_max_MPa"], "k", lw=1.5,
                label="code model (static), max")
        ax.plot([x - cx for x in env["x_m"]], env["additional_min_MPa"], "k--", lw=1.5,
                label="code model, min")
        for n, key, s in runs:
            x0 = s["structures"][0]["x_begin_m"]
            e = _columns(os.path.join(out, "runs", n, "structures_rail.csv"))
            ax.plot([x - x0 for x in e["x_m"]], e["additional_max_MPa"], lw=0.8, label=n)
            ax.plot([x - x0 for x in e["x_m"]], e["additional_min_MPa"], lw=0.8,
                    color=ax.lines[-1].get_color())
        L = cases.bridge_length(bridge)
        ax.axvspan(0, L, color="0.9", zorder=0)
        ax.set_xlim(-300, L + 300)
        ax.set_xlabel("chainage from the bridge's first end, m")
        ax.set_ylabel("additional rail stress, MPa")
        ax.set_title("Bridge %s (%s): rail stress envelopes" % (bridge, cases.BRIDGES[bridge]["title"]))
        ax.legend(fontsize=6, ncol=2)
        bx = axes[1]
        for n, key, s in runs:
            h = _columns(os.path.join(out, "runs", n, "bearings.csv"))
            col = [c for c in h if "fixed" in c][0]
            bx.plot(h["time_s"], h[col], lw=0.8, label=n)
        cb = figures_of(code[bridge]["summary"], bridge)["bearing_kN"]
        bx.axhline(cb, color="k", ls="--", label="code model %.0f kN" % cb)
        bx.set_xlabel("time, s")
        bx.set_ylabel("fixed bearing force on the deck, kN")
        bx.legend(fontsize=6, ncol=2)
        sx = axes[2]
        for n, key, s in runs:
            x0 = s["structures"][0]["x_begin_m"]
            e = _columns(os.path.join(out, "runs", n, "rail_envelope.csv"))
            xs = [x - x0 for x, p in zip(e["x_m"], e["relative_displacement_max_mm"]) if p == p]
            ps = [p for p in e["relative_displacement_max_mm"] if p == p]
            sx.plot(xs, ps, lw=0.8, label=n)
        u0 = 1e3 * cases.BRIDGES[bridge]["resistance"]["u0"]
        sx.axhline(u0, color="k", ls="--", label="u0 = %.1f mm: slip above" % u0)
        sx.axvspan(0, L, color="0.9", zorder=0)
        sx.set_xlim(-300, L + 300)
        sx.set_xlabel("chainage from the bridge's first end, m")
        sx.set_ylabel("largest |rail - base|, mm")
        sx.legend(fontsize=6, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "bridge_%s.png" % bridge), dpi=110)
        plt.close(fig)


def _columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) if r[k] != "" else float("nan") for r in rows] for k in rows[0]}


TABLE_COLUMNS = ["run", "braking_distance_m", "bearing_kN", "bearing_ratio", "stress_max_MPa",
                 "stress_max_ratio", "stress_min_MPa", "stress_min_ratio", "relative_mm",
                 "relative_ratio", "deck_end_mm", "deck_end_ratio", "supports_at_slip_limit"]
FIGURES = ["bearing", "stress_max", "stress_min", "relative", "deck_end"]


def table(rows, header):
    """The results table of docs/track-bridge.md (and summary.md), as lines."""
    idx = [header.index(c) for c in TABLE_COLUMNS]
    return (["| " + " | ".join(TABLE_COLUMNS) + " |", "|" + "---|" * len(TABLE_COLUMNS)] +
            ["| " + " | ".join(str(r[i]) for i in idx) + " |" for r in rows])


def check_page(out, page):
    """The page's table against OUT/summary.csv and summary.md, then the
    figures the page's prose derives from the CSV: 0 when both tables are
    the CSV's, 1 otherwise."""
    with open(os.path.join(out, "summary.csv"), newline="") as f:
        header, *rows = list(csv.reader(f))
    want = table(rows, header)
    with open(os.path.join(out, "summary.md")) as f:
        md = f.read().rstrip("\n").split("\n")
    with open(page) as f:
        lines = f.read().split("\n")
    start = lines.index(want[0]) if want[0] in lines else -1
    got = lines[start:start + len(want)] if start >= 0 else []
    bad = 0
    for what, have in (("summary.md", md), (page, got)):
        if have != want:
            bad += 1
            print("%s: the results table is not summary.csv's; first difference:" % what)
            for w, h in zip(want + [""] * len(have), have + ["(missing)"] * len(want)):
                if w != h:
                    print("  csv:  " + w + "\n  page: " + h)
                    break
    R = [dict(zip(header, r)) for r in rows]
    runs = [r for r in R if not r["run"].startswith("code-")]
    code = {r["bridge"]: r for r in R if r["run"].startswith("code-")}
    print("runs: %d, the code model on %d bridges" % (len(runs), len(code)))
    ratios = []
    for fig in FIGURES:
        v = [float(r[fig + "_ratio"]) for r in runs]
        ratios += v
        print("%s_ratio: %.3f-%.3f" % (fig, min(v), max(v)))
    print("safe side by a factor %.1f-%.1f" % (1 / max(ratios), 1 / min(ratios)))
    for b in sorted(code):
        v = [float(r["bearing_ratio"]) for r in runs if r["bridge"] == b]
        d = [float(r["deck_end_mm"]) for r in runs if r["bridge"] == b]
        print("bridge %s: bearing_ratio %.3f-%.3f, deck_end_mm %.4f-%.4f, code relative_mm %s"
              % (b, min(v), max(v), min(d), max(d), code[b]["relative_mm"]))
    # the train's braking per metre against the code's 20 kN/m
    import vtbrake
    veh = vtbrake.Vehicle()
    rw = veh.rw
    veh.close()
    q = 8 * 4 * 7000.0 / rw / 200.0
    print("7 kN m: %.1f kN a wheel, %.2f kN/m of one rail, %.2f kN/m of track, code / train %.2f, "
          "train / code %.3f" % (7.0 / rw, q / 1e3, 2 * q / 1e3, 20e3 / (2 * q), 2 * q / 20e3))

    cols = ["bearing_kN", "stress_max_MPa", "stress_min_MPa", "relative_mm", "deck_end_mm"]

    def rel(a, b):
        return max(abs(float(a[c]) - float(b[c])) / abs(float(b[c])) for c in cols)

    by = {r["run"]: r for r in runs}
    for brake in ("service", "emergency"):
        v = [rel(by["%s-300-%s-stop-%s" % (b, brake, g)], by["%s-200-%s-stop-%s" % (b, brake, g)])
             for b in code for g in ("flat", "down20")]
        print("stops from 300 against 200 km/h, %s: at most %.2f %%" % (brake, 100 * max(v)))
    v = [rel(by["%s-%d-%s-stop-down20" % (b, k, br)], by["%s-%d-%s-stop-flat" % (b, k, br)])
         for b in code for k in (300, 200) for br in ("service", "emergency")]
    print("stops, 20 per mille against flat: at most %.2f %%" % (100 * max(v)))
    print("largest bearing force of a run: %s kN (%s, ratio %s), its stress_max %s MPa"
          % tuple(max(((r["bearing_kN"], r["run"], r["bearing_ratio"], r["stress_max_MPa"])
                       for r in runs), key=lambda t: abs(float(t[0])))))
    print("studies bridge-braking --check-page: %s" % ("tables differ" if bad else "tables as in the CSV"))
    return 1 if bad else 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="studies bridge-braking", description=STUDY_DOC.split("\n\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="out/studies/bridge-braking")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--only", nargs="*", help="run names (see --list); default: all")
    ap.add_argument("--list", action="store_true", help="print the run names and stop")
    ap.add_argument("--summarize", action="store_true",
                    help="run nothing: the summary and figures of the runs already done")
    ap.add_argument("--check-page", metavar="PAGE",
                    help="run nothing: PAGE's results table must be OUT/summary.csv's (as "
                         "summary.md writes it), and print the figures PAGE derives from the "
                         "CSV (scripts/check_docs.py runs it on docs/track-bridge.md)")
    a = ap.parse_args(argv)
    if a.check_page:
        from ..cli import use_build_package
        use_build_package(a.build, "studies bridge-braking")
        return check_page(a.out, a.check_page)
    keys = cases.all_runs()
    if a.list:
        for k in keys:
            print(cases.name(*k))
        return 0
    if a.only:
        keys = [k for k in keys if cases.name(*k) in a.only]
        missing = set(a.only) - {cases.name(*k) for k in keys}
        if missing:
            raise SystemExit("unknown runs: %s (see --list)" % ", ".join(sorted(missing)))
    os.makedirs(os.path.join(a.out, "runs"), exist_ok=True)
    build = os.path.abspath(a.build)
    code = {}
    for bridge in sorted({k[0] for k in keys}):
        s = vtbrake_run(build, cases.code_case(bridge), os.path.join(a.out, "runs", "code-" + bridge))
        code[bridge] = {"summary": s, "x0": cases.code_case(bridge)["structures"][0]["x_begin"]}
        print("code model, bridge %s: %s (%.0f s)" % (bridge, figures_of(s, bridge), s["_wall_s"]),
              flush=True)
    # the cheap runs first (running over, 200 km/h), so that a study
    # stopped part way has the most runs
    keys.sort(key=lambda k: (k[3] == "stop", k[1], k[2] == "service", k[4], k[0]))
    results = []
    if a.summarize:
        for k in sorted(keys, key=cases.all_runs().index):
            n = cases.name(*k)
            path = os.path.join(a.out, "runs", n + ".summary.json")
            if os.path.exists(path):
                with open(path) as f:
                    results.append((n, k, None, json.load(f)))
        print("summarizing %d of %d runs" % (len(results), len(keys)))
    else:
        jobs = [(build, a.out, k) for k in keys]
        with multiprocessing.Pool(max(1, a.jobs)) as pool:
            for n, key, dist, s in pool.imap_unordered(one, jobs):
                results.append((n, key, dist, s))
                print("%s: %.0f s wall" % (n, s["_wall_s"]), flush=True)
        order = {cases.name(*k): i for i, k in enumerate(cases.all_runs())}
        results.sort(key=lambda r: order[r[0]])
    rows = []
    header = ["run", "bridge", "speed_kmh", "brake", "scenario", "gradient_permille",
              "braking_distance_m", "stopped", "bearing_kN", "bearing_ratio", "stress_max_MPa",
              "stress_max_ratio", "stress_min_MPa", "stress_min_ratio", "relative_mm",
              "relative_ratio", "deck_end_mm", "deck_end_ratio", "supports_at_slip_limit",
              "slip_from_m", "slip_to_m", "wall_s"]
    for bridge in code:
        f = figures_of(code[bridge]["summary"], bridge)
        rows.append(["code-" + bridge, bridge, "", "20 kN/m + 80 kN/m", "static", 0.0, "", "",
                     f["bearing_kN"], 1.0, f["stress_max_MPa"], 1.0, f["stress_min_MPa"], 1.0,
                     f["relative_mm"], 1.0, f["deck_end_mm"], 1.0, "", "", "",
                     round(code[bridge]["summary"]["_wall_s"], 1)])
    for n, key, dist, s in results:
        b = key[0]
        f, c = figures_of(s, b), figures_of(code[b]["summary"], b)
        zone = slip_zone(a.out, n, cases.BRIDGES[b]["resistance"]["u0"])
        x0 = s["structures"][0]["x_begin_m"]
        rows.append([n, b, key[1], key[2], key[3], key[4],
                     round(s["braking_distance_m"], 1), s["stopped"],
                     round(f["bearing_kN"], 2), round(f["bearing_kN"] / c["bearing_kN"], 3),
                     round(f["stress_max_MPa"], 3), round(f["stress_max_MPa"] / c["stress_max_MPa"], 3),
                     round(f["stress_min_MPa"], 3), round(f["stress_min_MPa"] / c["stress_min_MPa"], 3),
                     round(f["relative_mm"], 4), round(f["relative_mm"] / c["relative_mm"], 3),
                     round(f["deck_end_mm"], 4), round(f["deck_end_mm"] / c["deck_end_mm"], 3),
                     zone[0], round(zone[1] - x0, 1) if zone[0] else "",
                     round(zone[2] - x0, 1) if zone[0] else "", round(s["_wall_s"], 1)])
    with open(os.path.join(a.out, "summary.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    for r in rows:
        print(",".join(str(x) for x in r))
    # the table of docs/track-bridge.md
    with open(os.path.join(a.out, "summary.md"), "w") as fh:
        fh.write("\n".join(table(rows, header)) + "\n")
    plots(a.out, code, results)
    print("summary: %s; figures: %s" % (os.path.join(a.out, "summary.csv"),
                                        os.path.join(a.out, "bridge_*.png")))
    return 0
