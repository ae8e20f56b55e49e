"""The Monte Carlo's command line: `python3 -m studies monte-carlo [options]`
(with scripts/ on sys.path; see the package's docstring)."""

import argparse
import os
import sys
import time

from . import __doc__ as STUDY_DOC
from . import case
from .phases import QUICK, THRESHOLD_KNM, phase_check, phase_grid, phase_mc, phase_timing
from .report import phase_report

#: the source tree (scripts/studies/monte_carlo/ is three folders below it)
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SCRIPTS = os.path.join(ROOT, "scripts")


def use_build(build):
    """Put the build tree's package first (here and in every local worker)."""
    pkg = os.path.join(os.path.abspath(build), "python")
    if not os.path.isdir(os.path.join(pkg, "vtbrake")):
        sys.exit("studies monte-carlo: no vtbrake package in %s (build first: meson compile -C %s)"
                 % (pkg, build))
    sys.path.insert(0, pkg)
    # scripts/ too: the local process pools (spawn) import the case function
    # by its name, studies.monte_carlo.case.peaks_case
    os.environ["PYTHONPATH"] = os.pathsep.join([pkg, SCRIPTS, os.environ.get("PYTHONPATH", "")])
    # Dask (cloudpickle) ships the case function's module by value: the
    # workers need their vtbrake, not this package
    try:
        import cloudpickle
        cloudpickle.register_pickle_by_value(case)
    except ImportError:  # no Dask: the cluster phases say so when they start
        pass


def main(argv=None):
    ap = argparse.ArgumentParser(prog="studies monte-carlo", description=STUDY_DOC.split("\n\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"),
                    help="meson build tree whose package and vtbrake-sweep to use (default "
                         "build); with --scheduler the workers use their installed package")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "monte-carlo"),
                    help="figures and CSV tables (docs/monte-carlo)")
    ap.add_argument("--work", default=None,
                    help="raw results, mc_results.jsonl (appended as cases finish: a run "
                         "resumes where it stopped) and mc_results.csv (default "
                         "<build>/monte-carlo)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers (2)")
    ap.add_argument("--scheduler", default=None,
                    help="address of a running dask scheduler, e.g. tcp://host:8786")
    ap.add_argument("--seeds", type=int, default=200, help="seeds at 7 kN m (200)")
    ap.add_argument("--lock-seeds", type=int, default=200, help="seeds at 9 kN m (200)")
    ap.add_argument("--threshold-seeds", type=int, default=100,
                    help="seeds at %g kN m, just below the smooth track's lock threshold (100)"
                         % THRESHOLD_KNM)
    ap.add_argument("--timing-seeds", type=int, default=16,
                    help="cases of the serial / pool / cluster timing (16)")
    ap.add_argument("--phase", default="all",
                    help="mc,timing,grid,report or all; check alone reruns seed 1 at 7 and "
                         "9 kN m and compares them with <out>/rerun.csv (seconds)")
    ap.add_argument("--write-rerun", action="store_true",
                    help="with --phase check: write <out>/rerun.csv from the rerun first")
    ap.add_argument("--quick", action="store_true",
                    help="a smoke test: 1 s runs, a grid of 4 cases (write to another --out)")
    args = ap.parse_args(argv)
    QUICK["on"] = args.quick
    if args.work is None:
        args.work = os.path.join(args.build, "monte-carlo" + ("-quick" if args.quick else ""))
    use_build(args.build)
    import vtbrake
    os.makedirs(args.out, exist_ok=True)
    phases = ["mc", "timing", "grid", "report"] if args.phase == "all" else args.phase.split(",")
    for p in phases:
        t0 = time.perf_counter()
        {"mc": phase_mc, "timing": phase_timing, "grid": phase_grid,
         "report": phase_report, "check": phase_check}[p](args, vtbrake)
        print("phase %s: %.0f s" % (p, time.perf_counter() - t0), flush=True)
