#!/usr/bin/env bash
# run-paper-case.sh - build vtbrake-run and run the paper's braking case,
# the case file examples/cases/paper.json: 185 km/h, 7 kN m of brake torque
# per wheel, level track, dry rail.
#
#   scripts/run-paper-case.sh [vtbrake-run options...]
#
# Extra options are passed on and override the case file's values, e.g.
# `scripts/run-paper-case.sh --surface wet --out out/wet`.
set -euo pipefail

cd "$(dirname "$0")/.."
. scripts/common.sh

builddir=${VTB_BUILDDIR:-build}

# set-up and build talk on stderr, so stdout is the one JSON object
vtb_ensure_deps >&2
vtb_setup_build "$builddir" -Dwerror=true >&2
meson compile -C "$builddir" vtbrake-run >&2
exec "$builddir/tools/vtbrake-run" --case examples/cases/paper.json "$@"
