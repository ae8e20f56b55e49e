"""The trains study of issue 11 with libvtbrake 1.1 (docs/trains.md).

    meson setup build -Dwerror=true && meson compile -C build
    PYTHONPATH=scripts /usr/bin/python3 -m studies trains --build build --out docs/trains

An 8-car unit of default cars and couplers braking from 300 km/h on a
20 per mille downhill grade at 7 kN m per wheel, against one car under the
same conditions:

  single        one car
  intact        8 cars, every car braked at once
  delay         8 cars, car k (0..7) braked k * 0.3 s late (assumed delay)
  failed        8 cars at once, car 4 (1-based) unbraked
  delay_s10/20/50  the delay case with 10, 20, 50 mm total coupler slack

It runs the cases in a pool of --jobs processes (default 2), records
histories through Integrator.history() (--runin-rate Hz over the first
--runin-window seconds, --rate Hz after), and writes into --out: the
figures (*.png), the numbers plotted and tabulated (*.csv), every number
quoted (results.json), and the document (--doc, default OUT.md, i.e.
docs/trains.md for --out docs/trains) with image links relative to it.
--quick runs the same cases from 80 km/h (a check of the driver, not a
result).

The modules: cases.py (constants, configuration, the cases, one run),
analysis.py (closed forms and the numbers), figures.py (figures and CSVs),
doc.py (docs/trains.md from results.json), run.py (the command line).
"""
