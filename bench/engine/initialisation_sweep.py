#!/usr/bin/env python3
"""Accuracy against cost of the initialisations of a relaxation near the limit (docs/engine.md, "Quasi-static
answers near the limit"; docs/performance/engine/initialisation.png).

    bench/engine/initialisation_sweep.py TALUS CASE OUT

CASE is a block on an incline (cases/verification/incline_near_limit.toml: plate at 40 deg, block named "cube").
For each factor of safety FS = tan(phi) / tan(psi) below, each initialisation ("elastic_first", "gravity_ramp",
"none") and each body damping ("local", "combined") it runs `TALUS run CASE --set joint.friction_angle=PHI ...`
(one thread, at most 60,000 steps) and writes OUT/initialisation.csv (one row per run) and
OUT/initialisation.png (gnuplot): the block's displacement over its elastic displacement (the same relaxation
with friction 89 deg) against the steps the relaxation took. Runs that did not converge (FS < 1 fails, and
any that does not settle) are drawn apart.
"""
import csv
import json
import math
import os
import subprocess
import sys

PSI = 40.0
FS = [0.99, 0.999, 1.001, 1.003, 1.01, 1.03, 1.05, 1.1]
METHODS = ['elastic_first', 'gravity_ramp', 'none']
DAMPING = ['local', 'combined']
MAX_STEPS = 60000

talus, case, out = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(out, exist_ok=True)
env = dict(os.environ, OMP_NUM_THREADS='1')


def run(name, sets):
    run_dir = os.path.join(out, name)
    cmd = [talus, 'run', case, '--quiet', '--out', run_dir, '--set', f'mechanics.max_steps={MAX_STEPS}']
    for s in sets:
        cmd += ['--set', s]
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    s = json.load(open(os.path.join(run_dir, 'summary.json')))
    m = s['mechanics']
    cube = next(b for b in m['bodies'] if b['name'] == 'cube')
    return m, math.sqrt(sum(x * x for x in cube['displacement']))


rows = []
for damping in DAMPING:
    _, u_el = run(f'elastic_{damping}', ['joint.friction_angle=89', f'mechanics.damping="{damping}"'])
    for method in METHODS:
        for fs in FS:
            phi = math.degrees(math.atan(fs * math.tan(math.radians(PSI))))
            m, u = run(f'{method}_{damping}_{fs:g}', [f'joint.friction_angle={phi:.12g}', f'mechanics.damping="{damping}"',
                                                     f'mechanics.initialisation="{method}"'])
            rows.append({'damping': damping, 'initialisation': method, 'fs': fs, 'steps': m['steps'],
                         'converged': int(m['converged']), 'displacement_m': u, 'elastic_m': u_el,
                         'multiple': u / u_el})
            print(f"{damping:8s} {method:13s} FS {fs:6.3f} steps {m['steps']:6d} converged {m['converged']!s:5s} "
                  f"u {u:.3e} m = {u / u_el:10.2f} x elastic")
with open(os.path.join(out, 'initialisation.csv'), 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
dat = os.path.join(out, 'initialisation.dat')
series = [(d, mth, conv) for d in DAMPING for mth in METHODS for conv in (1, 0)]
with open(dat, 'w') as f:
    for d, mth, conv in series:
        f.write(f'# {d} {mth} converged {conv}\n')
        block = [r for r in rows if r['damping'] == d and r['initialisation'] == mth and r['converged'] == conv]
        for r in block:
            f.write(f"{r['steps']} {r['multiple']} {r['fs']:g}\n")
        if not block:
            f.write('NaN NaN -\n')
        f.write('\n\n')
gp = os.path.join(out, 'initialisation.gp')
colours = {'elastic_first': '#009e73', 'gravity_ramp': '#0072b2', 'none': '#d55e00'}
plots = []
for k, (d, mth, conv) in enumerate(series):
    pt = (7 if d == 'local' else 5) if conv else (6 if d == 'local' else 4)
    title = f"{mth}, {d}" + ('' if conv else ' (not converged: step limit)')
    plots.append(f"'{dat}' index {k} using 1:2 with points pt {pt} ps 1.4 lc rgb '{colours[mth]}' title '{title}'")
    if conv:
        plots.append(f"'{dat}' index {k} using 1:2:3 with labels offset 0,0.8 font ',7' textcolor rgb '{colours[mth]}' notitle")
joined = ', \\\n     '.join(plots)
with open(gp, 'w') as f:
    f.write(f"""set terminal pngcairo size 1100,650 noenhanced
set output '{os.path.join(out, 'initialisation.png')}'
set title 'Relaxation near the limit: block on a {PSI:g}-degree incline, labels FS ({os.path.basename(case)})'
set xlabel 'steps of the relaxation (cost)'
set ylabel 'final displacement / elastic displacement'
set logscale xy
set key outside right top font ',9'
plot {joined}
""")
subprocess.run(['gnuplot', gp], check=True)
print('wrote', os.path.join(out, 'initialisation.csv'), 'and', os.path.join(out, 'initialisation.png'))
