#!/usr/bin/env python3
"""A/B of builds by per-step minima (docs/performance/engine.md, "Commands").

    bench/engine/steps_ab.py ROUNDS N D_UM BIN_A BIN_B ...

Each BIN is an engine_state_check binary; every round runs `BIN --time N D_UM` for each binary in turn
(RockMass N^3, geometry update distance D_UM micrometres, 10 warm-up and 100 timed steps). The runs of
a scene are bitwise identical in every build that passes engine_state_check, so step k is the same work in
each run: the minimum of step k over the rounds is its undisturbed cost on a shared machine. Prints, per
binary, the sum of the per-step minima of the step and of each stage (ms per step).
"""
import collections
import os
import subprocess
import sys

rounds, n, d = int(sys.argv[1]), sys.argv[2], sys.argv[3]
bins = sys.argv[4:]
env = dict(os.environ, OMP_NUM_THREADS='1', TALUS_STEP_TIMES='1')
best = {b: {} for b in bins}
free = None
for _ in range(rounds):
    for b in bins:
        out = subprocess.run([b, '--time', n, d], env=env, capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith('RockMass'):
                free = int(line.split(',')[1].split()[0])
            if not line.startswith('step '):
                continue
            t = line.split()
            k, vals = int(t[1]), {'step': float(t[2])}
            for i in range(3, len(t), 2):
                vals[t[i]] = float(t[i + 1])
            for name, v in vals.items():
                best[b][(k, name)] = min(best[b].get((k, name), float('inf')), v)
for b in bins:
    total, steps = collections.defaultdict(float), set()
    for (k, name), v in best[b].items():
        total[name] += v
        steps.add(k)
    ns = len(steps)
    line = f"{os.path.basename(b):22s} step {1e3 * total['step'] / ns:7.2f} ms"
    if free:
        line += f" ({free * ns / total['step'] / 1e3:6.1f}k block-steps/s)"
    for name in sorted(total):
        if name not in ('step', 'contacts'):
            line += f"  {name.replace('contacts.', '')} {1e3 * total[name] / ns:6.2f}"
    print(line)
