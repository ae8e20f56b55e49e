#!/usr/bin/env bash
# check-layers.sh BUILDDIR - fail when the library's files call each other
# in a circle, or a folder of lib/ calls into a folder above it.
#
# Runs nm on each object of the shared library (BUILDDIR/lib/
# libvtbrake.so.*.p/, folders included), joins each undefined symbol to the
# object that defines it, and looks for a cycle in that file graph: a file
# that calls into a file that (directly or through others) calls it back.
# A cycle is printed as "a.c -> b.c -> a.c" with the symbol of each edge,
# and the exit status is 1.  The folders of lib/ are layers too, bottom to
# top common, numerics, models, control, integrator (lib/meson.build): a
# call from a file into a folder above its own is printed and fails as
# well.  With neither it prints the files layer by
# layer (a file's layer is one more than the highest of the files it
# calls) and exits 0.  lib/ is organised so that each room uses only the
# rooms below it (README.md, "Source layout"); this keeps it that way.
set -euo pipefail
b=${1:?usage: check-layers.sh BUILDDIR}
shopt -s nullglob
dirs=("$b"/lib/libvtbrake.so.*.p)
if [ ${#dirs[@]} -eq 0 ]; then
    echo "check-layers: no $b/lib/libvtbrake.so.*.p/ (build the library first)" >&2
    exit 2
fi
lib=$(cd "$(dirname "$0")/../lib" && pwd)
nm_tool=${NM:-nm}
objects=()
while IFS= read -r o; do objects+=("$o"); done < <(find "${dirs[0]}" -name '*.o' | LC_ALL=C sort)
if [ ${#objects[@]} -eq 0 ]; then
    echo "check-layers: no objects in ${dirs[0]}" >&2
    exit 2
fi
# One line per symbol: "OBJECT D|U NAME" (D: defined there, U: undefined).
table=$(mktemp)
trap 'rm -f "$table"' EXIT
for o in "${objects[@]}"; do
    name=${o#"${dirs[0]}"/}
    name=${name%.o}
    # a stale object of a source that is gone would join in a graph that
    # is no longer there: meson's name is FOLDER_FILE.c.o
    src=${name/_//}
    if [ ! -f "$lib/$name" ] && [ ! -f "$lib/$src" ]; then
        echo "check-layers: skipping $o (no lib/$src: a stale object?)" >&2
        continue
    fi
    "$nm_tool" "$o" | awk -v f="$name" '
        NF == 2 && $1 == "U" { print f, "U", $2; next }
        NF == 3 && $2 ~ /^[TDBRVWGS]$/ { print f, "D", $3 }'
done >"$table"
python3 - "$table" "$lib" <<'PY'
import functools
import os
import sys
from collections import defaultdict

# meson names the object of lib/models/track.c "models_track.c": give the
# source's path below lib/ back where it exists
@functools.lru_cache(maxsize=None)
def source_name(obj, lib=sys.argv[2]):
    for i, ch in enumerate(obj):
        if ch == "_" and os.path.isfile(os.path.join(lib, obj[:i], obj[i + 1:])):
            return obj[:i] + "/" + obj[i + 1:]
    return obj

defined = {}
uses = defaultdict(list)  # file -> [(symbol)]
files = set()
with open(sys.argv[1]) as f:
    for line in f:
        obj, kind, sym = line.split()
        obj = source_name(obj)
        files.add(obj)
        if kind == "D":
            defined.setdefault(sym, obj)
        else:
            uses[obj].append(sym)

# Edges file -> file through the first symbol that joins them.
edges = defaultdict(dict)
for obj, syms in uses.items():
    for sym in sorted(syms):
        dst = defined.get(sym)
        if dst is not None and dst != obj and dst not in edges[obj]:
            edges[obj][dst] = sym

# Depth-first search with colours; the first back edge gives a cycle.
WHITE, GREY, BLACK = 0, 1, 2
colour = {f: WHITE for f in files}
stack = []
cycles = []

def visit(u):
    colour[u] = GREY
    stack.append(u)
    for v in sorted(edges[u]):
        if colour[v] == GREY:
            cyc = stack[stack.index(v):] + [v]
            cycles.append(cyc)
        elif colour[v] == WHITE:
            visit(v)
    stack.pop()
    colour[u] = BLACK

sys.setrecursionlimit(10000)
for f in sorted(files):
    if colour[f] == WHITE:
        visit(f)

# lib/'s folders, bottom to top (lib/meson.build, README.md)
FOLDERS = ["common", "numerics", "models", "control", "integrator"]
def rank(f):
    folder = f.split("/")[0] if "/" in f else None
    return FOLDERS.index(folder) if folder in FOLDERS else None
upward = []
for a in sorted(edges):
    for b, sym in sorted(edges[a].items()):
        ra, rb = rank(a), rank(b)
        if ra is not None and rb is not None and rb > ra:
            upward.append("%s -(%s)-> %s" % (a, sym, b))
for u in upward:
    print("check-layers: calls a folder above its own: " + u)
if upward:
    print("check-layers: the folders, bottom to top: " + " < ".join(FOLDERS))

if cycles:
    for cyc in cycles:
        parts = [cyc[0]]
        for a, b in zip(cyc, cyc[1:]):
            parts.append("-(%s)-> %s" % (edges[a][b], b))
        print("check-layers: cycle: " + " ".join(parts))
    print("check-layers: %d cycle(s) among %d files" % (len(cycles), len(files)))
if cycles or upward:
    sys.exit(1)

layer = {}
def depth(u):
    if u not in layer:
        layer[u] = 1 + max((depth(v) for v in edges[u]), default=-1)
    return layer[u]
for f in files:
    depth(f)
for n in range(max(layer.values()) + 1):
    print("layer %d: %s" % (n, " ".join(sorted(f for f in files if layer[f] == n))))
print("check-layers: no cycle among %d files, no folder calls one above it" % len(files))
PY
