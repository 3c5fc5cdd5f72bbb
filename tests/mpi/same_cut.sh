#!/usr/bin/env bash
# same_cut.sh TALUS CASE OUT N MPIEXEC...: `talus cut CASE` serially and on N ranks; summary.json's blocks
# must be equal and results.h5's block datasets bitwise equal; summary.json comes from rank 0 alone.
set -euo pipefail
talus=$1 case=$2 out=$3 n=$4
shift 4
rm -rf "$out"
"$talus" cut "$case" --out "$out/serial" --quiet
"$@" -n "$n" "$talus" cut "$case" --out "$out/ranks" --quiet
/usr/bin/python3 - "$out" "$n" <<'PY'
import json, sys
out, n = sys.argv[1], int(sys.argv[2])
a = json.load(open(f"{out}/serial/summary.json"))
b = json.load(open(f"{out}/ranks/summary.json"))
assert a["status"] == b["status"] == "ok", (a["status"], b["status"])
assert a["blocks"] == b["blocks"], (a["blocks"], b["blocks"])
if n > 1:
    p = b["parallel"]
    assert p["ranks"] == n and len(p["cut"]["blocks_per_rank"]) == n, p
    assert all(k > 0 for k in p["cut"]["blocks_per_rank"]), p
else:
    assert "parallel" not in b
try:
    import h5py
except ImportError:
    print("same_cut: h5py missing, results.h5 not compared"); sys.exit(0)
def walk(f):
    d = {}
    f.visititems(lambda k, v: d.__setitem__(k, v[()].tobytes()) if isinstance(v, h5py.Dataset) else None)
    return d
x, y = walk(h5py.File(f"{out}/serial/results.h5")), walk(h5py.File(f"{out}/ranks/results.h5"))
assert x.keys() == y.keys(), (sorted(x), sorted(y))
diff = [k for k in x if x[k] != y[k]]
assert not diff, diff
print(f"same_cut: {b['blocks']['count']} blocks, {len(x)} datasets bitwise equal on {n} ranks")
PY
