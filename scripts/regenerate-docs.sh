#!/usr/bin/env bash
# regenerate-docs.sh - rewrite the generated pages of docs/ with the build's
# library, then check every marked figure of the docs (issue 29).
#
#   scripts/regenerate-docs.sh [--all] [--no-check]
#
# Builds build/ as scripts/studies.sh does, then runs, in this order:
#   1. the paper's studies: docs/results.md and docs/results/
#      (python3 -m studies; ~5 min of CPU, 10-30 min wall on a shared machine);
#   2. the trains study: docs/trains.md and docs/trains/ (~1-2 min of CPU);
#   3. the stop study's figure: docs/stop.png (its table in docs/bridge.md
#      is an <!-- out --> block: step 5 says if it moved);
#   with --all also
#   4. the downhill study (docs/downhill/: summary.csv and the figures),
#      the resistance study (docs/resistance/) and the Monte Carlo study
#      (docs/monte-carlo/, rerun.csv included: about 40 minutes on 2
#      cores), whose pages are written by hand around those CSVs (the
#      bridge-braking study, hours, is not rerun here: docs/track-bridge.md
#      says how);
#   5. scripts/check_docs.py --build build: every figure that carries a
#      marker in README.md, NEWS and docs/*.md against the command that
#      prints it (the hand-written pages: it prints file:line, documented and
#      measured for each one to update by hand).  --no-check skips it.
# The exit status is check_docs.py's (0: every marked figure as documented).
# VTB_BUILDDIR overrides the build directory (default: build).
set -euo pipefail

cd "$(dirname "$0")/.."
. scripts/common.sh

all=0
check=1
for arg in "$@"; do
    case $arg in
    --all) all=1 ;;
    --no-check) check=0 ;;
    *)
        echo "regenerate-docs.sh: unknown option $arg (--all, --no-check)" >&2
        exit 2
        ;;
    esac
done

builddir=${VTB_BUILDDIR:-build}
vtb_ensure_deps
vtb_setup_build "$builddir" -Dwerror=true
meson compile -C "$builddir"

py=$(vtb_plot_python regenerate-docs.sh)
export PYTHONPATH="$PWD/scripts${PYTHONPATH:+:$PYTHONPATH}"

echo "== 1. the paper's studies (docs/results.md)"
"$py" -m studies --build "$builddir" --out out/studies
echo "== 2. the trains study (docs/trains.md)"
"$py" -m studies trains --build "$builddir" --out docs/trains
echo "== 3. the stop study's figure (docs/stop.png)"
"$py" -m studies stop --build "$builddir" --figure docs/stop.png
if [ "$all" -eq 1 ]; then
    echo "== 4. the downhill, resistance and Monte Carlo studies (docs/downhill/, docs/resistance/, docs/monte-carlo/)"
    "$py" -m studies downhill --build "$builddir" --out docs/downhill
    "$py" -m studies resistance --build "$builddir" --out docs/resistance
    "$py" -m studies monte-carlo --build "$builddir" --out docs/monte-carlo
fi
if [ "$check" -eq 1 ]; then
    echo "== 5. the documented figures (scripts/check_docs.py)"
    exec "$py" scripts/check_docs.py --build "$builddir"
fi
