"""Monte Carlo over random track profiles, and the paper's torque x gradient x
surface grid as one sweep, run with vtbrake.sweep() on Dask (docs/monte-carlo.md).

    PYTHONPATH=scripts python3 -m studies monte-carlo [--build build]
        [--workers 2 | --scheduler tcp://HOST:8786] [--seeds 200] [--lock-seeds 200]
        [--phase all]

Phases (--phase, comma-separated; "all" = mc,timing,grid,report):

  mc      185 km/h, 5 per mille, dry, German low-interference spectrum
          (1-80 m) plus the short wave (0.1-1 m), seeds 1..--seeds at
          7 kN m, 1..--lock-seeds at 9 kN m (just above the smooth track's
          lock threshold) and 1..--threshold-seeds at 8.75 kN m (just below
          it), plus the smooth track at each torque; every case records the rail
          at a monitor point (ring chainage 100 m) on every step.
          -> mc_results.csv
  timing  the first --timing-seeds seeds at 7 kN m serially in this process,
          in the local process pool and on the cluster: the wall times, and
          a check that the three give the same bits (and the mc phase's).
          -> timing.json
  grid    torques x gradients x {dry, wet}, one vtbrake.sweep() on the
          cluster, against vtbrake-sweep (C threads) on the same grid, every
          printed digit.  -> grid.csv, timing.json
  report  statistics, figures and tables from the CSVs.  -> summary.csv,
          convergence.csv, locks.csv, grid_summary.csv, *.png, and the tables on stdout.

Without --scheduler the cluster is a LocalCluster(n_workers=--workers,
threads_per_worker=1, processes=True) on this machine.  With --scheduler,
the script connects to a running scheduler (`dask scheduler` on one node,
`dask worker tcp://HOST:8786 --nthreads 1 --nworkers N` on each node, with
libvtbrake and the vtbrake package installed there, `meson install`); the
case function is shipped to the workers by Dask (cloudpickle), the package
and the library are the workers' own.

The modules: case.py (the case function the workers run: standard library
at import, shipped by value to Dask workers), phases.py (the cases, the
cluster and the mc, timing and grid phases), report.py (statistics, figures
and tables), run.py (the command line).
"""
